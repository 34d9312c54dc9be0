"""One source of truth for the ranges of settings: constructors and the validator say the same thing."""

import dataclasses

import pytest

from selfteach.config import ranges
from selfteach.config.settings import ExperimentSettings
from selfteach.learner import METHODS, POOLS, SOURCES
from selfteach.nets.adaptation import OPTIMIZERS, Adaptation
from selfteach.nets.development import CRITERIA, Development
from selfteach.nets.network import OUTPUT_ACTIVATIONS, GrowingMLP
from selfteach.nets.scaling import INPUT_SCALINGS, INPUTS, TARGET_SCALINGS, Scaling
from selfteach.run.validation import settings_problems
from selfteach.search.committee import SCORES, Committee
from selfteach.search.creation import REPRODUCTIVITIES, SCHEDULES
from selfteach.search.reachability import REACHABILITY_METHODS, Reachability
from selfteach.search.selection import STRATEGIES, Selection


def test_the_options_are_the_ones_the_code_implements():
    assert ranges.RULES["adaptation.optimizer"].options == OPTIMIZERS
    assert ranges.RULES["development.criterion"].options == CRITERIA
    assert ranges.RULES["selection.strategy"].options == STRATEGIES
    assert ranges.RULES["network.output_activation"].options == OUTPUT_ACTIVATIONS
    assert ranges.RULES["creation.committee.score"].options == SCORES
    assert ranges.RULES["creation.reachability.method"].options == REACHABILITY_METHODS
    assert ranges.RULES["creation.reproductivity"].options == REPRODUCTIVITIES
    assert ranges.RULES["creation.schedule"].options == SCHEDULES
    assert ranges.RULES["creation.source"].options == SOURCES
    assert ranges.RULES["creation.pool"].options == POOLS
    assert ranges.RULES["method"].options == METHODS
    assert ranges.RULES["network.inputs"].options == INPUTS
    assert ranges.RULES["network.input_scaling"].options == INPUT_SCALINGS
    assert ranges.RULES["network.target_scaling"].options == TARGET_SCALINGS


def test_every_rule_names_a_setting_and_accepts_its_default():
    s = ExperimentSettings()
    for key in ranges.RULES:
        *parents, name = key.split(".")
        owner = ranges.value_of(s, ".".join(parents)) if parents else s
        assert name in {f.name for f in dataclasses.fields(owner)}, key
        assert ranges.problem(key, ranges.value_of(s, key)) is None, key


def _bad(rule):
    if rule.kind == "choice":
        return "nonsense"
    if rule.kind == "boolean":
        return "yes"
    if rule.kind == "device":
        return "cuda"
    if rule.low is not None:
        return rule.low - 1 if rule.kind == "integer" else (rule.low if rule.low_open else rule.low - 0.5)
    return float("nan")


def _task():
    from selfteach.build import build_task
    from selfteach.config.settings import CodeSettings

    s = ExperimentSettings()
    s.task.input_code = CodeSettings("thermometer", 2)
    s.task.offgrid_targets = 0
    return build_task(s)


BUILD = {
    "adaptation": lambda name, v: Adaptation(**{name: v}),
    "creation": lambda name, v: __import__("selfteach.search.creation", fromlist=["Creation"]).Creation(
        _task(), **{name: v}
    ),
    "creation.committee": lambda name, v: Committee(**{name: v}),
    "creation.reachability": lambda name, v: Reachability(**{name: v}),
    "device": lambda name, v: __import__("selfteach.build", fromlist=["build_learner"]).build_learner(
        ExperimentSettings(device=v)
    ),
    "development": lambda name, v: Development(**{name: v}),
    "selection": lambda name, v: Selection(**{name: v}),
    "network": lambda name, v: GrowingMLP(3, 2, [2], **{name: v}),
    "scaling": lambda name, v: Scaling(**{name: v}),
    "ensemble": lambda name, v: __import__("selfteach.build", fromlist=["build_learner"]).build_learner(
        _with(ExperimentSettings(), f"network.{name}", v)
    ),
}


# Settings of the loop itself: the learner trusts them, validation alone checks them (below).
LEARNER = ("learner", "method", "seed_examples", "stopping", "logging")


def _with(settings: ExperimentSettings, key: str, value):
    *parents, name = key.split(".")
    setattr(ranges.value_of(settings, ".".join(parents)), name, value)
    return settings


@pytest.mark.parametrize("key", sorted(ranges.RULES))
def test_a_constructor_and_the_validator_refuse_a_bad_value_with_the_same_message(key):
    *parents, name = key.split(".")
    section = ".".join(parents) if parents else name
    if key in ("creation.schedule", "creation.source", "creation.pool"):
        section = "learner"
    if key == "creation.committee.power":  # an argument of Creation (how estimates weigh against novelty)
        section = "creation"
    if key in ("network.inputs", "network.input_scaling", "network.target_scaling"):
        section = "scaling"  # what the net reads and emits: selfteach.nets.scaling.Scaling
    if key in ("network.members", "network.bootstrap"):
        section = "ensemble"  # the ensemble as the network: build_learner makes it (selfteach.nets.ensemble)
    value = _bad(ranges.RULES[key])
    message = ranges.problem(key, value)
    assert message is not None and message.startswith(f"{key}: must be")
    if section not in LEARNER:
        with pytest.raises(ValueError) as info:
            BUILD[section](name, value)
        assert str(info.value) == message
    s = ExperimentSettings()
    owner = ranges.value_of(s, ".".join(parents)) if parents else s
    setattr(owner, name, value)
    assert message in settings_problems(s)
