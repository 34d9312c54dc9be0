"""Lessons from the arm's own movements (METHOD.md §12): examples on the arm, no IK call, budgets in movements,
goal babbling's weights, resume."""

from __future__ import annotations

import json
import math
from functools import partial
from pathlib import Path

import pytest
import torch
from helpers import LBFGS, SCALED, tiny

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.search.lessons import GoalPaths, direction_efficiency_weights
from selfteach.tasks.task import Examples


def tiny_movement(steps: int = 4, **changes) -> ExperimentSettings:
    """The tiny RV-M1 run moving by its own answers: real inputs on a 5-level grid, real outputs, L-BFGS."""
    s = tiny(steps, **LBFGS, **SCALED, lessons="movement", exploration__noise=0.3, creation__genes="real")
    s.task.input_code = CodeSettings("real", 1, 5)
    s.task.output_code = CodeSettings("real", 1, 7)
    s.adaptation.max_iterations = 200
    for key, value in changes.items():
        obj = s
        *parents, last = key.split("__")
        for p in parents:
            obj = getattr(obj, p)
        setattr(obj, last, value)
    return s


def forbid_ik(monkeypatch, task) -> None:
    """Any call of the teacher's IK (``label`` or its solver) fails the test."""

    def refuse(*args, **kwargs):
        raise AssertionError("the IK teacher was asked")

    monkeypatch.setattr(task.teacher, "label", refuse)
    monkeypatch.setattr(task.teacher, "_label", refuse)
    monkeypatch.setattr(task.teacher._ik, "solve", refuse)


def run_steps(s: ExperimentSettings, task=None, steps: int | None = None):
    learner = build_learner(s, task or build_task(s), seed_everything(s.seed, 1))
    for _ in range(steps or s.stopping.max_steps):
        if learner.stop_reason is not None:
            break
        learner.run_step()
    return learner


# ------------------------------------------------------------------------- a movement's example
def test_a_movement_example_lies_on_the_arm_with_the_hand_down(monkeypatch):
    s = tiny_movement(4)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    for examples in (learner.training_set, learner.candidates):
        angles = examples.angles.to(torch.float64)
        assert torch.allclose(task.teacher.forward(angles), examples.positions.to(torch.float64), atol=1e-12)
        # θ2 + θ3 + θ4 = -90°: the hand points down (METHOD.md 5.7), and every joint within its limits
        assert torch.allclose(
            angles[:, 1:].sum(dim=1), torch.full((len(examples),), -math.pi / 2, dtype=torch.float64), atol=1e-12
        )
        assert bool(task.teacher.meets_orientation(task.teacher._full_config(angles)).all())
        assert bool(((angles >= task.joint_low - 1e-9) & (angles <= task.joint_high + 1e-9)).all())
        inside = (examples.positions >= task.low - 1e-9) & (examples.positions <= task.high + 1e-9)
        assert bool(inside.all())
    assert len(learner.training_set) > 10  # it moved and learned from it
    assert learner.counts.unreachable > 0  # some hands left the box: wasted movements, no example


def test_a_planar_movement_matches_the_closed_form_arm():
    """planar3: links 0.30, 0.25, 0.10 m; the end yaw rule sets θ3 = -π/2 - θ1 - θ2."""
    s = compose_settings(["task=planar3", "task.offgrid_targets=5"])
    task = build_task(s)
    angles = torch.tensor(
        [[0.9, -1.6, 0.0], [0.3, -0.5, 2.0], [-0.2, -1.0, 0.0], [2.5, -2.5, 0.0]], dtype=torch.float64
    )
    examples, kept = task.move(angles)
    t1, t2 = angles[:, 0], angles[:, 1]
    t3 = -math.pi / 2 - t1 - t2
    x = 0.30 * torch.cos(t1) + 0.25 * torch.cos(t1 + t2) + 0.10 * torch.cos(t1 + t2 + t3)
    y = 0.30 * torch.sin(t1) + 0.25 * torch.sin(t1 + t2) + 0.10 * torch.sin(t1 + t2 + t3)
    inside = (x >= 0.0) & (x <= 0.5) & (y >= -0.35) & (y <= 0.35)
    assert kept.tolist() == inside.tolist() and kept.any() and not kept.all()
    closed = torch.stack([x, y, torch.zeros_like(x)], dim=1)[kept]
    assert torch.allclose(examples.positions.to(torch.float64), closed, atol=1e-12)
    assert torch.allclose(examples.angles[:, 2].to(torch.float64), t3[kept], atol=1e-12)


def tiny_critic(steps: int = 3, **changes) -> ExperimentSettings:
    """The tiny run told only distances: a search of at most 40 movements per goal, kept within 5 mm."""
    critic = dict(
        lessons="critic",
        exploration__noise=0.1,
        exploration__population=4,
        exploration__trials=40,
        exploration__tolerance=5e-3,
        creation__offspring=4,
    )
    return tiny_movement(steps, **{**critic, **changes})


def test_a_critic_lesson_keeps_the_goal_with_angles_that_reach_it(monkeypatch):
    s = tiny_critic(3)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    examples = learner.training_set.take(torch.arange(1, len(learner.training_set)))  # past the home posture
    assert len(examples) >= 2
    reached = task.teacher.forward(examples.angles.to(torch.float64))
    assert float((reached - examples.positions.to(torch.float64)).norm(dim=1).max()) <= 5e-3
    angles = examples.angles.to(torch.float64)
    assert torch.allclose(angles[:, 1:].sum(dim=1), torch.full((len(examples),), -math.pi / 2, dtype=torch.float64))
    c = learner.counts
    assert c.movements > c.queries >= c.labelled  # several movements per goal; some goals given up
    assert c.unreachable == c.queries - c.labelled
    # a goal given up (here: not reached within 4 movements) is rejected, so creation never breeds it again
    hasty = run_steps(tiny_critic(4, exploration__trials=4))
    assert hasty.rejected.shape[0] == hasty.counts.unreachable > 0
    known = torch.cat([hasty.training_set.inputs, hasty.candidates.inputs])
    assert not (hasty.rejected[:, None, :] == known[None]).all(dim=2).any()
    again = run_steps(tiny_critic(4, exploration__trials=4, exploration__give_up="retry"))
    assert again.rejected.shape[0] == 0 < again.counts.unreachable


def test_a_critic_also_learns_the_hands_it_located_without_the_ik(monkeypatch):
    """exploration.estimates=checked: besides each kept goal, D and C hold trials whose hands the directed search
    located from the distances alone; the test (never the learner) checks them by forward kinematics."""
    # the tiny net's Jacobian is rough, so its located hands are trusted within 10 mm (its goals within 5 mm)
    s = tiny_critic(5, exploration__estimates="checked", exploration__estimate_tolerance=1e-2)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    c = learner.counts
    goals = c.queries - c.unreachable  # the goals kept (the home posture's movement is one)
    assert c.labelled >= goals + 5  # the located hands joined C
    examples = Examples.cat([learner.training_set, learner.candidates])
    assert len(examples) == c.labelled
    angles = examples.angles.to(torch.float64)
    miss = (task.teacher.forward(angles) - examples.positions.to(torch.float64)).norm(dim=1)
    assert float(miss.median()) <= 5e-3 and float(miss.max()) <= 2e-2
    assert torch.allclose(angles[:, 1:].sum(dim=1), torch.full((len(examples),), -math.pi / 2, dtype=torch.float64))
    inside = (examples.positions >= task.low - 1e-9) & (examples.positions <= task.high + 1e-9)
    assert bool(inside.all())


def test_motor_babbling_draws_angles_within_the_limits_and_ignores_the_goal(monkeypatch):
    s = tiny_movement(3, exploration__policy="random")
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    assert learner.counts.unreachable > learner.counts.labelled  # most random postures leave the box
    angles = learner.training_set.angles.to(torch.float64)
    assert torch.allclose(task.teacher.forward(angles), learner.training_set.positions.to(torch.float64), atol=1e-12)


# ------------------------------------------------------------------------------- no IK, budgets
@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"exploration__goals": "uniform"},
        {"exploration__goals": "frontier"},
        {"exploration__weighting": "direction_efficiency"},
    ],
)
def test_no_ik_call_in_a_movement_run(monkeypatch, changes):
    s = tiny_movement(3, **changes)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    assert learner.counts.movements == learner.counts.queries > 20
    if "exploration__weighting" not in changes:
        for search in ("directed", "genetic"):
            critic = tiny_critic(2, exploration__search=search, **changes)
            task = build_task(critic)
            forbid_ik(monkeypatch, task)
            assert run_steps(critic, task).counts.movements > 20


def test_the_forbidden_ik_bites_in_a_teacher_run(monkeypatch):
    s = tiny(2)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    with pytest.raises(AssertionError, match="IK teacher"):
        run_steps(s, task)


@pytest.mark.parametrize("budget", [1, 7, 23, 41])
@pytest.mark.parametrize(
    "make",
    [
        tiny_movement,
        tiny_critic,
        partial(tiny_critic, exploration__search="genetic", exploration__neighbours=2),
        partial(tiny_critic, exploration__goals="frontier", exploration__frontier_step=0.02),
        partial(tiny_critic, exploration__estimates="checked", exploration__estimate_tolerance=1e-2),
    ],
)
def test_a_movement_budget_is_never_exceeded(budget, make):
    s = make(30, stopping__max_movements=budget, stopping__final_fit=True)
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    records = []
    while learner.stop_reason is None:
        records.append(learner.run_step())
        assert learner.counts.movements <= budget
    assert learner.stop_reason == "max_movements"
    assert records[-1]["search/movements"] == learner.counts.movements == budget
    assert learner.summary()["movements"] == budget


# ------------------------------------------------------------------------- goal babbling's weights
def test_direction_efficiency_weights_of_fabricated_movements():
    start = (torch.zeros(3), torch.zeros(3), torch.zeros(2))
    goals = torch.tensor([[1.0, 0, 0], [1, 1, 0], [1, 2, 0], [1, 2, 0]])
    reached = torch.tensor([[0.5, 0, 0], [0.5, 0, 0.4], [0.5, -0.3, 0.4], [0.5, -0.3, 0.4]])
    angles = torch.tensor([[0.25, 0], [0.25, 0.2], [0.25, 0.5], [0.25, 0.5]])
    w = direction_efficiency_weights(goals, reached, angles, start)
    # along the goals' way, 0.5 m for 0.25 rad | across it, 0.4 for 0.2 | against it | nothing moved
    assert torch.allclose(w, torch.tensor([2.0, 1.0, 0.0, 0.0], dtype=torch.float64))


def test_goal_babbling_weights_reach_adaptation():
    s = tiny_movement(3, exploration__weighting="direction_efficiency")
    learner = run_steps(s)
    assert learner.training_set.weight.shape == (len(learner.training_set),)
    assert learner.candidates.weight.shape == (len(learner.candidates),)
    assert float(learner.training_set.weight.std()) > 0  # the weights differ between movements
    plain = run_steps(tiny_movement(3))
    assert learner.history[-1]["offgrid/position_error_mm"] != plain.history[-1]["offgrid/position_error_mm"]


# ------------------------------------------------------------------------- goal babbling's paths
def tiny_paths(steps: int = 4, **changes) -> ExperimentSettings:
    """Published goal babbling on the tiny arm: goals along paths from home, weighted movements."""
    base = {
        "exploration__goals": "paths",
        "exploration__weighting": "direction_efficiency",
        "creation__brood": 0,
        "creation__offspring": 5,
        "selection__strategy": "random",
    }
    return tiny_movement(steps, **{**base, **changes})


def test_goal_paths_walk_straight_lines_in_equal_steps_between_targets_in_the_box():
    low, high = torch.tensor([0.0, -1.0, 2.0]), torch.tensor([1.0, 1.0, 3.0])
    paths = GoalPaths(low, high, steps=4, home_return=0.0)
    home = torch.tensor([0.5, 0.0, 2.5])
    paths.start(home)
    goals = paths.next(12, torch.Generator().manual_seed(0))
    assert ((goals >= low) & (goals <= high)).all()
    starts = torch.cat([home.unsqueeze(0).double(), goals[3:-1:4]])  # each path starts where the last ended
    for p in range(3):
        step = goals[4 * p : 4 * p + 4] - torch.cat([starts[p : p + 1], goals[4 * p : 4 * p + 3]])
        assert torch.allclose(step, step[0].expand_as(step), atol=1e-12)  # one direction, equal steps
    assert not torch.allclose(goals[3], goals[7])  # a new target each path


def test_goal_paths_return_home_and_resume_from_their_state():
    low, high = torch.zeros(2), torch.ones(2)
    home = torch.tensor([0.2, 0.3])
    always = GoalPaths(low, high, steps=3, home_return=1.0)
    always.start(home)
    goals = always.next(12, torch.Generator().manual_seed(1))
    # out to a target, back home, out again: every second path ends at home
    assert torch.allclose(goals[5], home.double()) and torch.allclose(goals[11], home.double())
    assert not torch.allclose(goals[2], home.double())
    one = GoalPaths(low, high, steps=3, home_return=0.5)
    one.start(home)
    g = torch.Generator().manual_seed(2)
    first = one.next(5, g)
    saved, gstate = one.state(), g.get_state()
    rest = one.next(7, g)
    again = GoalPaths(low, high, steps=3, home_return=0.5)
    again.load_state(saved)
    g.set_state(gstate)
    assert torch.equal(again.next(7, g), rest) and first.shape == (5, 2)


def test_a_goal_babbling_run_moves_along_its_paths_without_the_teacher(monkeypatch):
    s = tiny_paths(3, exploration__path_steps=5)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    learner = run_steps(s, task)
    assert learner.counts.movements > 5 and float(learner.training_set.weight.std()) > 0
    assert learner.creation.paths.left in range(5)


# ------------------------------------------------------------------------------------ the rules
def test_the_rules_of_the_lessons():
    with pytest.raises(ConfigError, match="exploration: .*needs lessons=movement, not critic"):
        validate_settings(tiny_critic(1, exploration__weighting="direction_efficiency"))
    with pytest.raises(ConfigError, match="population <= trials"):
        validate_settings(tiny_critic(1, exploration__population=50))
    for change in (
        {"exploration__search": "genetic"},
        {"exploration__neighbours": 2},
        {"exploration__give_up": "retry"},
    ):
        with pytest.raises(ConfigError, match="exploration: .*they need lessons=critic"):
            validate_settings(tiny_movement(1, **change))
    validate_settings(tiny_critic(1, exploration__search="genetic", exploration__neighbours=2))
    reach = tiny_critic(1, exploration__give_up="retry")
    reach.creation.reachability.enabled = True
    with pytest.raises(ConfigError, match="lessons: .*exploration.give_up=reject"):
        validate_settings(reach)
    reach.exploration.give_up = "reject"
    validate_settings(reach)  # a critic's given-up goals are what the rule learns from
    with pytest.raises(ConfigError, match="exploration.frontier_step: .*needs exploration.goals=frontier"):
        validate_settings(tiny_critic(1, exploration__frontier_step=0.05))
    validate_settings(tiny_critic(1, exploration__frontier_step=0.05, exploration__goals="frontier"))
    # located hands come from the directed search's trilateration, and their tolerance needs them on
    with pytest.raises(ConfigError, match="exploration.estimates: .*needs lessons=critic and exploration.search"):
        validate_settings(tiny_critic(1, exploration__estimates="checked", exploration__search="genetic"))
    with pytest.raises(
        ConfigError, match="exploration.estimate_tolerance: estimate_tolerance .*needs exploration.estimates"
    ):
        validate_settings(tiny_critic(1, exploration__estimate_tolerance=3e-3))
    validate_settings(tiny_critic(1, exploration__estimates="checked", exploration__estimate_tolerance=3e-3))
    s = tiny_movement(1, exploration__weighting="direction_efficiency", adaptation__optimizer="sgd")
    with pytest.raises(ConfigError, match="exploration.weighting"):
        validate_settings(s)
    s = tiny(1, exploration__policy="random")
    with pytest.raises(ConfigError, match="exploration: .*need lessons=movement"):
        validate_settings(s)
    s = tiny_movement(1, creation__source="pool")
    with pytest.raises(ConfigError, match="lessons: .*creation.source=genetic"):
        validate_settings(s)
    s = tiny_movement(1, creation__genes="code")
    s.task.input_code = CodeSettings("thermometer", 4)
    with pytest.raises(ConfigError, match="lessons: .*bit genes"):
        validate_settings(s)
    s = compose_settings(["task=spirals", "lessons=movement", "creation.genes=real"])
    with pytest.raises(ConfigError, match="lessons: .*cannot move"):
        validate_settings(s)
    s = tiny_movement(1, exploration__goals="uniform", creation__genes="code")
    s.task.input_code = CodeSettings("thermometer", 4)
    with pytest.raises(ConfigError, match="lessons: .*bit genes"):  # uniform goals need real genes too
        validate_settings(s)
    validate_settings(tiny_movement(1))


# ------------------------------------------------------------------------------------------ resume
def metrics(run: Path) -> list[dict]:
    lines = (run / "metrics.jsonl").read_text().splitlines()
    return [{k: v for k, v in json.loads(line).items() if k not in WALL_CLOCK_KEYS} for line in lines]


@pytest.mark.parametrize(
    "make",
    [
        tiny_movement,
        partial(tiny_movement, exploration__weighting="direction_efficiency"),
        tiny_critic,
        partial(tiny_critic, exploration__search="genetic", exploration__neighbours=2),
        partial(tiny_critic, exploration__goals="frontier", exploration__frontier_step=0.02, creation__brood=0),
        partial(tiny_critic, exploration__estimates="checked", exploration__estimate_tolerance=1e-2),
        partial(tiny_paths, exploration__path_steps=4),  # the checkpoint holds where the current path is
        partial(  # the shrinking step and noise are read off |D|: nothing to checkpoint
            tiny_movement,
            exploration__goals="frontier",
            exploration__frontier_step=0.2,
            exploration__frontier_end=0.02,
            exploration__frontier_shrink=20,
            exploration__noise_end=0.05,
            exploration__noise_shrink=20,
        ),
    ],
)
def test_a_movement_run_resumed_is_bit_identical_to_one_run_through(tmp_path, make):
    through = run_experiment(make(6), tmp_path / "through")
    run = tmp_path / "halves"
    run_experiment(make(3), run)
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    summary = run_experiment(again, run)
    assert metrics(run) == metrics(tmp_path / "through")
    assert {k: v for k, v in summary.items() if k not in WALL_CLOCK_KEYS} == {
        k: v for k, v in through.items() if k not in WALL_CLOCK_KEYS
    }
    assert summary["movements"] > 30 and summary["lessons"] in ("movement", "critic")
    a = torch.load(run / "model.pt", weights_only=True)["network"]["state_dict"]
    b = torch.load(tmp_path / "through" / "model.pt", weights_only=True)["network"]["state_dict"]
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


# ------------------------------------------------------------------------- the pose tasks move
POSE_QUICK = ["task.offgrid_targets=20", "adaptation.max_iterations=200", "logging.console=false"]


@pytest.mark.parametrize("experiment", ["pose6_movement", "panda_pose_movement", "pose6_goal_babbling"])
def test_no_ik_call_in_a_pose_movement_run(monkeypatch, experiment):
    """The pose tasks learn from movements by forward kinematics alone: the teacher's solver is never asked."""
    s = compose_settings([f"+experiment={experiment}", *POSE_QUICK])
    task = build_task(s)

    def refuse(*args, **kwargs):
        raise AssertionError("the IK teacher was asked")

    monkeypatch.setattr(task.teacher, "label", refuse)
    monkeypatch.setattr(task.teacher.arm, "solve_poses", refuse)
    learner = run_steps(s, task, steps=4)
    assert learner.counts.movements == learner.counts.queries > 20
    assert len(learner.training_set) > 10
    positions, orientations = task.teacher.pose_errors(learner.training_set.angles, learner.training_set.positions)
    assert float(positions.max()) < 1e-9 and float(orientations.max()) < 1e-7  # each example is its movement's pose


def test_wasted_movements_reject_their_goals_only_when_asked():
    """exploration.wasted=reject: the goal of a movement whose pose left the domain is rejected (never bred again;
    creation.reachability learns from it), as a teacher's unreachable target (pose6_movement); keep rejects none."""
    keep = ["exploration.wasted=keep", "creation.reachability.enabled=false"]
    kept = run_steps(compose_settings(["+experiment=pose6_movement", *keep, *POSE_QUICK]), steps=4)
    assert kept.counts.unreachable > 0 and len(kept.rejected) == 0
    rejecting = run_steps(compose_settings(["+experiment=pose6_movement", *POSE_QUICK]), steps=4)
    assert rejecting.counts.unreachable > 0
    assert 0 < len(rejecting.rejected) <= rejecting.counts.unreachable  # the seed's wasted movements had no goal
