"""Every combination of the parts runs or is refused up front by name (STYLE: "Strategies as parts").

The matrix: every built-in task × lesson source × candidate source × coverage on and off. Each cell either
validates and runs three selection steps (its records hold what the parts promise), or validation refuses it
with a ConfigError whose problems each name a setting; a refused cell writes no run folder. Nothing else may
happen: any other exception (an AttributeError three steps in) fails its cell.
"""

from __future__ import annotations

import dataclasses
import itertools
import re

import pytest
from helpers import composed

from selfteach.build import build_learner, build_task, network_dtype, seed_everything
from selfteach.config.errors import ConfigError
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import validate_settings
from selfteach.tasks.capabilities import Covering, Differentiable, Movable, Searchable

pytestmark = pytest.mark.slow

# Each task as its main experiment composes it, made small: few reference targets, short phases.
TASKS = {
    "rvm1": ["+experiment=rvm1", "task.input_code.units=4"],
    "planar3": ["+experiment=planar3"],
    "planar3_free": ["+experiment=planar3_free_movement", "lessons=teacher", "exploration.noise=0.1"],
    "spirals": ["+experiment=spirals", "task.params.reference_levels=5"],
    "ball5": ["task=ball5"],
    "pose6": ["+experiment=pose6"],
    "pose6_position": ["+experiment=pose6_position"],
    "panda_pose": ["+experiment=panda_pose"],
    "panda_position": ["+experiment=panda_position"],
}
# A lesson source with the companions it needs (real genes: movements land between the grid's levels).
LESSONS = {
    "teacher": [],
    "movement": ["lessons=movement", "creation.genes=real", "creation.reachability.enabled=false"],
    "critic": ["lessons=critic", "creation.genes=real", "creation.reachability.enabled=false", "exploration.trials=8"],
}
SOURCES = {
    "genetic": ["creation.source=genetic"],
    "pool_reachable": ["creation.source=pool", "creation.pool=reachable", "selection.strategy=random"],
    "pool_box": ["creation.source=pool", "creation.pool=box", "selection.strategy=random"],
    "passive": ["method=passive"],
}
COVERAGE = {"off": [], "on": ["logging.coverage_mm=20"]}
SMALL = [
    "task.offgrid_targets=12",
    "adaptation.max_iterations=30",
    "stopping.max_steps=3",
    "stopping.max_seconds=600",
    "logging.console=false",
    "logging.figures=false",
    "logging.tensorboard=false",
    "logging.checkpoint=false",
]
CELLS = list(itertools.product(TASKS, LESSONS, SOURCES, COVERAGE))
# A problem line names its setting first: "lessons: ...", "stopping.max_labels=401 is below ..."
NAMED = re.compile(r"^[a-z_]+(\.[a-z_0-9]+)*(: |=)\S")


_TASKS: dict[str, object] = {}


def task_of(settings):
    """The task of ``settings``, built once per task settings and dtype (a pose's reference set takes IK solves)."""
    key = repr((dataclasses.asdict(settings.task), network_dtype(settings)))
    if key not in _TASKS:
        _TASKS[key] = build_task(settings)
    return _TASKS[key]


def settings_of(task: str, lessons: str, source: str, coverage: str):
    return composed(*TASKS[task], *LESSONS[lessons], *SOURCES[source], *COVERAGE[coverage], *SMALL)


@pytest.mark.parametrize("task,lessons,source,coverage", CELLS, ids=["-".join(c) for c in CELLS])
def test_every_cell_runs_three_steps_or_is_refused_by_name(task, lessons, source, coverage, tmp_path):
    settings = settings_of(task, lessons, source, coverage)
    try:
        validate_settings(settings)
        # what a budget cannot keep is known once the task's grid is (a method that labels it up front)
        learner = build_learner(settings, task_of(settings), seed_everything(settings.seed, 1))
    except ConfigError as err:
        assert err.problems and all(NAMED.match(p) for p in err.problems), err.problems
        run_dir = tmp_path / "run"
        with pytest.raises(ConfigError):
            run_experiment(settings, run_dir)
        assert not run_dir.exists() or not any(run_dir.iterdir())  # refused before anything was written
        return
    learner.run()
    assert learner.stop_reason is not None
    last = learner.history[-1]
    if learner.stop_reason == "max_steps":  # stopping.final_fit may add one step
        assert learner.step in (3, 4)
    if coverage == "on":
        assert 0.0 <= last["offgrid/coverage"] <= 1.0
    if lessons != "teacher":
        assert last["search/movements"] >= 1


def test_the_matrix_holds_what_each_capability_promises():
    """The cells that must run do, and those whose part a task lacks are refused naming that setting."""

    def refused(*cell) -> list[str]:
        try:
            validate_settings(settings_of(*cell))
        except ConfigError as err:
            return err.problems
        return []

    for task in TASKS:
        cls = type(task_of(settings_of(task, "teacher", "genetic", "off")))
        assert refused(task, "teacher", "genetic", "off") == []  # every task runs the paper's loop
        coverage = refused(task, "teacher", "genetic", "on")
        assert (coverage == []) == issubclass(cls, Covering), coverage
        if not issubclass(cls, Covering):
            assert coverage[0].startswith("logging.coverage_mm:")
        moving = refused(task, "movement", "genetic", "off")
        if not issubclass(cls, Movable):
            assert any(p.startswith("lessons:") and "cannot move" in p for p in moving), moving
        critic = refused(task, "critic", "genetic", "off")
        if issubclass(cls, Movable) and not issubclass(cls, Searchable):
            assert any(p.startswith("lessons:") and "'critic'" in p for p in critic), critic
    # the arms that move learn from their movements; the pose too
    assert refused("rvm1", "movement", "genetic", "off") == []
    assert refused("pose6", "movement", "genetic", "off") == []
    assert refused("rvm1", "critic", "genetic", "off") == []


@pytest.mark.parametrize("task", list(TASKS))
def test_the_home_posture_rule_runs_on_every_task_with_a_jacobian_and_is_refused_by_name_elsewhere(task):
    """exploration.posture=home on each task's movements: a task whose coordinates have a Jacobian in its angles
    (Differentiable) that moves runs three steps; another is refused naming the setting (or the movements)."""
    settings = settings_of(task, "movement", "genetic", "off")
    settings.exploration.posture = "home"
    try:
        validate_settings(settings)
    except ConfigError as err:
        assert task not in ("pose6", "panda_pose"), err.problems  # the six-coordinate poses move and have one
        assert all(NAMED.match(p) for p in err.problems), err.problems
        cls = type(task_of(settings))
        if issubclass(cls, Movable) and not issubclass(cls, Differentiable):
            assert any(p.startswith("exploration.posture:") and "Differentiable" in p for p in err.problems)
        else:
            assert any(p.startswith("lessons:") for p in err.problems), err.problems  # its movements refused
        return
    assert issubclass(type(task_of(settings)), Differentiable)
    learner = build_learner(settings, task_of(settings), seed_everything(settings.seed, 1))
    learner.run()
    assert learner.step in (3, 4) and learner.history[-1]["search/movements"] >= 1
