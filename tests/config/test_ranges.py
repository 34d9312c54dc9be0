"""Settings are checked once: every field's rule, and every rule between fields, breaks alone with one error naming its key."""

from __future__ import annotations

import dataclasses
import math
import typing
from numbers import Integral

import pytest

from selfteach.config import settings as settings_module
from selfteach.config.constraints import (
    RULE,
    Boolean,
    Device,
    Interval,
    Mapping,
    Names,
    Options,
    OrNone,
    Sizes,
    Text,
    Vector,
)
from selfteach.config.ranges import field_problems, field_rules, problem
from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.run.validation import settings_problems
from selfteach.tasks.rules import RULES as CROSS_RULES
from selfteach.tasks.task import TASK_KINDS, task_class

SETTINGS_CLASSES = [getattr(settings_module, name) for name in settings_module.__all__ if name.endswith("Settings")]
# Fields without a rule of their own, and why.
FREE = {
    "name": "a run's name: any text",
    "task.name": "a task's name: any text",
    "task.kind": "checked by loading the task class it names (run/validation.py)",
}


def _leaves(cls: type, prefix: str = ""):
    """(dotted key, field) of every field of ``cls`` that is not a section, recursively."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if dataclasses.is_dataclass(hints[f.name]):
            yield from _leaves(hints[f.name], f"{prefix}{f.name}.")
        else:
            yield prefix + f.name, f


def _put(settings: ExperimentSettings, key: str, value) -> ExperimentSettings:
    *parents, name = key.split(".")
    owner = settings
    for part in parents:
        owner = getattr(owner, part)
    setattr(owner, name, value)
    return settings


def _bad(rule):
    """A value ``rule`` refuses."""
    if isinstance(rule, OrNone):
        return _bad(rule.rule)
    if isinstance(rule, Interval):
        if rule.excluded:
            return rule.excluded[0]
        if rule.low is not None:
            if rule.kind is Integral:
                return rule.low - 1
            return rule.low if rule.low_open else rule.low - 0.5
        if rule.high is not None:
            return rule.high + 1
        return math.nan
    bad = {
        Options: "nonsense",
        Boolean: "yes",
        Sizes: [],
        Names: [],
        Mapping: "a string",
        Device: "cuda",
    }
    if type(rule) in bad:
        return bad[type(rule)]
    if isinstance(rule, Vector):
        return [0.1] if rule.length else "abc"
    if isinstance(rule, Text):
        return 5 if rule.empty else ""
    raise AssertionError(f"no bad value for {rule!r}")


def test_the_defaults_pass_every_rule():
    assert settings_problems(ExperimentSettings()) == []


def test_every_settings_dataclass_carries_rules_on_its_fields():
    for cls in SETTINGS_CLASSES:
        assert any(RULE in f.metadata for f in dataclasses.fields(cls)), cls.__name__


def test_every_field_has_a_rule_or_says_why_not():
    keys = {key for key, f in _leaves(ExperimentSettings) if RULE not in f.metadata}
    assert keys == set(FREE)
    assert set(field_rules()) == {key for key, _ in _leaves(ExperimentSettings)} - set(FREE)


@pytest.mark.parametrize("key", sorted(field_rules()))
def test_breaking_one_field_rule_gives_one_error_naming_its_key(key):
    value = _bad(field_rules()[key])
    problems = settings_problems(_put(ExperimentSettings(), key, value))
    assert len(problems) == 1, problems
    assert problems[0].startswith(f"{key}: must "), problems
    assert repr(value) in problems[0], problems
    assert problems[0] == problem(key, value)  # the walk and the one-key lookup say the same


# One way to break each rule between settings (each row of the table); everything else stays at its default.
MOVING = {"lessons": "movement", "creation.genes": "real"}  # movements that pass the rows of `lessons`
POSE6 = {  # a task with six coordinates that moves and has a Jacobian
    "task.kind": "pose",
    "task.workspace_low": [0.1, -0.1, 0.2, -0.3, -0.3, -0.3],
    "task.workspace_high": [0.3, 0.1, 0.4, 0.3, 0.3, 0.3],
    "task.grid": False,
}
CROSS_CASES = {
    "workspace low <= high": {"task.workspace_low": [0.4, -0.24, 0.0]},
    "passive training needs a grid": {"task.grid": False, "method": "passive"},
    "eq. 10 from a pool needs a grid": {"task.grid": False, "creation.source": "pool"},
    "a task without a grid needs a reference set": {"task.grid": False, "task.offgrid_targets": 0},
    "movements need an arm": {"lessons": "movement", "task.kind": "spirals"},
    "the task's own word on its movements": {"lessons": "movement", "task.kind": "pose", "creation.genes": "real"},
    "a critic needs a task it can search": {"lessons": "critic", "task.kind": "pose", "creation.genes": "real"},
    "growth in depth": {"development.max_layers": 2},
    "coverage needs a task that measures it": {"logging.coverage_mm": 5.0, "task.kind": "spirals"},
    "movements need the genetic loop": {"lessons": "movement", "method": "passive"},
    "movements reject no goal to learn reachability from": {**MOVING, "creation.reachability.enabled": True},
    "movements need real genes or a real input code": {"lessons": "movement"},
    "exploration needs movements": {"exploration.policy": "random"},
    "a critic's search needs the critic": {"exploration.neighbours": 2},
    "a critic rejects by its own rule": {
        **MOVING,
        "lessons": "critic",
        "exploration.wasted": "reject",
        "adaptation.optimizer": "lbfgs",
    },
    "a critic weighs no movements": {
        **MOVING,
        "lessons": "critic",
        "exploration.weighting": "direction_efficiency",
        "adaptation.optimizer": "lbfgs",
    },
    "a critic's generation fits its trials": {"exploration.population": 300},
    "a posture rule needs the task's Jacobian": {
        **MOVING,
        "task.kind": "helpers:NoJacobianArm",
        "exploration.posture": "home",
    },
    "motor babbling has no answer to shape": {
        **MOVING,
        **POSE6,
        "exploration.policy": "random",
        "exploration.posture": "home",
    },
    "a pull needs the home posture rule": {**MOVING, "exploration.posture_pull": 0.5},
    "a frontier step needs frontier goals": {"exploration.frontier_step": 0.05},
    "a frontier end needs frontier goals and a shrinking": {"exploration.frontier_end": 0.03},
    "a frontier shrinking needs its end": {"exploration.frontier_shrink": 100},
    "a noise end needs movements and a shrinking": {"exploration.noise_end": 0.1},
    "a noise shrinking needs its end": {"exploration.noise_shrink": 100},
    "located hands need the directed critic": {"exploration.estimates": "checked"},
    "an estimate tolerance needs located hands": {"exploration.estimate_tolerance": 1.0},
    "movement weights need lbfgs or lm": {**MOVING, "exploration.weighting": "direction_efficiency"},
    "movement weights are not bootstrap weights": {
        **MOVING,
        "exploration.weighting": "direction_efficiency",
        "adaptation.optimizer": "lbfgs",
        "network.members": 2,
        "network.bootstrap": True,
    },
    "one orientation rule": {"task.teacher.end_yaw": 0.5},
    "max_hidden >= hidden": {"network.hidden": [5], "network.max_hidden": 3},
    "target scaling needs identity outputs": {"network.target_scaling": "standard"},
    "lbfgs and lm are full batch": {"adaptation.optimizer": "lbfgs", "adaptation.batch_size": 5},
    "an ensemble needs lbfgs or lm": {"network.members": 2},
    "bootstrap needs members >= 2": {"network.bootstrap": True},
    "weight decay only with lbfgs or lm": {"adaptation.weight_decay": 0.1},
    "layer indexes a hidden layer": {"development.layer": 1},
    "full fits need lbfgs or lm": {"adaptation.full_fit_every": 25},
    "final rounds need lbfgs or lm": {"adaptation.final_rounds": 3},
    "full fits need capped phases": {"adaptation.full_fit_every": 25, "adaptation.optimizer": "lbfgs"},
    "class_balanced needs categories": {"creation.reproductivity": "class_balanced"},
    "a committee needs brood > offspring": {"creation.committee.size": 2},
    "a start region needs real genes and a widening": {"creation.start": 0.5, "creation.widen": 300},
    "real genes need a thermometer or real input code": {
        "creation.genes": "real",
        "task.input_code": CodeSettings("binary", 4),
    },
}


def test_every_rule_between_settings_has_a_case_and_a_name_of_its_own():
    names = [rule.name for rule in CROSS_RULES]
    assert len(set(names)) == len(names)
    assert set(names) == set(CROSS_CASES)


@pytest.mark.parametrize("rule", CROSS_RULES, ids=lambda r: r.name)
def test_breaking_one_rule_between_settings_gives_one_error_naming_its_key(rule):
    s = ExperimentSettings()
    task = task_class(s.task.kind)
    assert not rule.fails(s, task)  # the defaults go together ...
    for key, value in CROSS_CASES[rule.name].items():
        _put(s, key, value)
    task = task_class(s.task.kind)
    assert field_problems(s).problems == []  # ... each value is fine on its own ...
    assert rule.fails(s, task)
    problems = settings_problems(s)
    assert len(problems) == 1 and problems[0].startswith(f"{rule.key}: "), problems  # ... together they are not
    assert problems[0] == f"{rule.key}: {rule.text(s, task)}"


def test_of_the_rows_under_one_key_the_first_that_fails_is_named():
    # movements on a task that cannot move, by passive training: both rows of `lessons` fail; one is named
    s = ExperimentSettings()
    for key, value in {"lessons": "movement", "task.kind": "spirals", "method": "passive"}.items():
        _put(s, key, value)
    rows = [rule for rule in CROSS_RULES if rule.key == "lessons" and rule.fails(s, task_class("spirals"))]
    assert [rule.name for rule in rows][:2] == ["movements need an arm", "movements need the genetic loop"]
    assert [p for p in settings_problems(s) if p.startswith("lessons:")] == [
        f"lessons: {rows[0].text(s, task_class('spirals'))}"
    ]


def test_a_rule_between_settings_is_not_asked_when_a_setting_it_reads_is_broken():
    # development.layer 1 indexes no layer of [1], but network.hidden is broken itself: one error, its own
    s = _put(_put(ExperimentSettings(), "network.hidden", []), "development.layer", 1)
    assert [p.split(":")[0] for p in settings_problems(s)] == ["network.hidden"]
    s = _put(_put(ExperimentSettings(), "adaptation.optimizer", "rmsprop"), "network.members", 3)
    assert [p.split(":")[0] for p in settings_problems(s)] == ["adaptation.optimizer"]


def test_every_problem_is_listed_at_once():
    s = ExperimentSettings()
    for key in ("selection.lam", "creation.mu", "task.teacher.patience"):
        _put(s, key, _bad(field_rules()[key]))
    _put(s, "development.layer", 2)
    assert [p.split(":")[0] for p in settings_problems(s)] == [
        "task.teacher.patience",
        "selection.lam",
        "creation.mu",
        "development.layer",
    ]


def test_an_aid_that_is_off_is_not_checked_and_a_section_that_is_not_one_is_named():
    s = ExperimentSettings()
    s.creation.committee = None  # programmatic settings: the committee off
    assert settings_problems(s) == []
    s = ExperimentSettings()
    s.network = "wide"
    assert settings_problems(s) == ["network: must be a section of NetworkSettings, got 'wide'"]


def test_a_teacher_is_checked_only_for_an_arm():
    s = _put(ExperimentSettings(), "task.teacher.patience", 0)
    s.task.kind = "spirals"
    s.task.input_code = CodeSettings("thermometer", 4)
    s.task.output_code = CodeSettings("real", 1, 2)
    s.task.workspace_low, s.task.workspace_high = [-1.0, -1.0, 0.0], [1.0, 1.0, 0.0]
    assert settings_problems(s) == []


# Every task class that declares its task.params: the kinds whose class has a ``Params`` dataclass.
PARAM_KINDS = [kind for kind in sorted(TASK_KINDS) if task_class(kind).Params is not None]


def test_the_built_in_tasks_declare_their_params():
    assert PARAM_KINDS == ["ball", "pose", "spirals"]


@pytest.mark.parametrize(
    "kind, key",
    [(kind, f.name) for kind in PARAM_KINDS for f in dataclasses.fields(task_class(kind).Params)],
)
def test_breaking_one_task_param_gives_one_error_naming_its_key(kind, key):
    s = ExperimentSettings()
    s.task.kind = kind
    assert settings_problems(s) == []  # the defaults of every param pass
    rule = {f.name: f.metadata[RULE] for f in dataclasses.fields(task_class(kind).Params)}[key]
    value = _bad(rule)
    s.task.params = {key: value}
    assert settings_problems(s) == [f"task.params.{key}: {rule.check(value)}"]
    assert repr(value) in settings_problems(s)[0]


def test_a_param_a_task_does_not_declare_is_named_with_those_it_does():
    s = ExperimentSettings()
    s.task.kind = "ball"
    s.task.params = {"colour": "red", "radius": 2.0, "size": 3}
    assert settings_problems(s) == [
        "task.params.colour: is not a setting of the ball task (known: radius)",
        "task.params.size: is not a setting of the ball task (known: radius)",
    ]
    s.task.kind = "ik"  # an arm declares no params: they pass as given
    assert settings_problems(s) == []


@pytest.mark.parametrize("name, value", [("policy", "random"), ("neighbours", 2), ("frontier_step", 0.05)])
def test_a_rule_reads_a_default_from_its_dataclass_field(monkeypatch, name, value):
    # "changed from its default" is the field's declared default, not a copy of it in the rules
    s = _put(ExperimentSettings(), f"exploration.{name}", value)
    assert [p.split(":")[0] for p in settings_problems(s)] == [
        "exploration.frontier_step" if name == "frontier_step" else "exploration"
    ]
    declared = {f.name: f for f in dataclasses.fields(settings_module.ExplorationSettings)}[name]
    monkeypatch.setattr(declared, "default", value)
    assert settings_problems(s) == []
