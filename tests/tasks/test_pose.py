"""The UR5's pose tasks (selfteach/tasks/pose.py): rotation vectors, the pose metrics against closed-form cases,
the teacher's answers, and budgets that a pose6 run never exceeds."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from helpers import run_without_ik, slow_except

from selfteach.analysis.methods import task_comparison
from selfteach.analysis.pool import Pool
from selfteach.build import build_learner, build_task
from selfteach.cli import compose_settings
from selfteach.search.counts import CreationCounts
from selfteach.tasks.pose import rotation_matrix, rotation_vector
from selfteach.tasks.teacher import rotation_angle

SMALL = ["task.offgrid_targets=20", "logging.console=false", "logging.tensorboard=false", "logging.figures=false"]


@pytest.fixture(scope="module")
def pose6():
    return build_task(compose_settings(["+experiment=pose6", *SMALL]))


def test_a_rotation_vector_is_the_rotation_about_its_axis_by_its_length():
    r = torch.tensor([[0.0, 0.0, math.pi / 2], [0.3, -0.2, 0.1], [0.0, 0.0, 0.0]], dtype=torch.float64)
    m = rotation_matrix(r)
    assert torch.allclose(m[0], torch.tensor([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).double(), atol=1e-12)
    assert torch.allclose(m[2], torch.eye(3, dtype=torch.float64))
    assert rotation_angle(torch.eye(3, dtype=torch.float64).expand(3, 3, 3), m).tolist() == pytest.approx(
        [math.pi / 2, float(r[1].norm()), 0.0], abs=1e-9
    )
    assert torch.allclose(m[1] @ r[1], r[1])  # the axis stays put


def test_the_pose_metrics_read_a_known_rotation_as_its_angle(pose6):
    """Angles that reach the nominal pose at a position, judged against that position asked with a rotation of
    20° about some axis: position error 0, orientation error 20° (mean and median)."""
    teacher = pose6.teacher
    nominal = torch.tensor([[-0.45, 0.1, 0.25, 0.0, 0.0, 0.0]], dtype=torch.float64)
    angles, reached = teacher.label(nominal)
    assert reached.tolist() == [True]
    axis = torch.tensor([0.6, 0.0, 0.8], dtype=torch.float64)
    tilted = nominal.clone()
    tilted[0, 3:] = axis * math.radians(20.0)
    position, orientation = teacher.pose_errors(angles, tilted)
    assert float(position[0]) < 1e-3 and math.degrees(float(orientation[0])) == pytest.approx(20.0, abs=0.06)
    examples = pose6.label(nominal)[0].take(torch.tensor([0, 0]))  # twice: a mean and a median of two
    examples.positions = tilted.to(examples.positions.dtype).repeat(2, 1)
    out = pose6.metrics(pose6.encode_angles(angles.repeat(2, 1)), examples)
    assert out["orientation_error_deg"] == pytest.approx(20.0, abs=0.06) and out["position_error_mm"] < 1.0
    assert out["orientation_error_median_deg"] == pytest.approx(out["orientation_error_deg"])


def test_the_teacher_answers_within_its_tolerances_and_not_beyond_the_ball_of_rotations(pose6):
    g = torch.Generator().manual_seed(2)
    points = pose6.low + (pose6.high - pose6.low) * torch.rand(60, 6, generator=g, dtype=torch.float64)
    angles, reached = pose6.teacher.label(points)
    beyond = points[:, 3:].norm(dim=1) > math.radians(30.0)
    assert beyond.any() and not bool(reached[beyond].any())
    assert reached.any()
    position, orientation = pose6.teacher.pose_errors(angles[reached], points[reached])
    assert float(position.max()) <= 1e-3 and float(orientation.max()) <= math.radians(1.0)
    assert bool(torch.isnan(angles[~reached]).all())
    assert pose6.dims == 6 and not pose6.gridded and pose6.num_inputs == 6


@pytest.mark.parametrize(
    "experiment",
    slow_except(
        ["pose6", "pose6_5000", "pose6_position", "pose6_random_box", "pose6_random", "pose6_position_random_box"]
        + ["panda_pose", "panda_position", "panda_pose_random_box", "panda_pose_random"],
        "pose6",
        "pose6_5000",
        "pose6_position",
    ),
)
def test_a_pose_run_never_exceeds_its_budgets(experiment):
    s = compose_settings([f"+experiment={experiment}", *SMALL, "stopping.max_queries=45", "stopping.max_labels=30"])
    learner = build_learner(s)
    learner.run()
    c = learner.counts
    assert learner.stop_reason in ("max_queries", "max_labels")
    assert c.queries <= 45 and c.labelled <= 30  # a round asks no more than the fewer of the queries and labels left
    assert c.queries == c.labelled + c.unreachable
    for r in learner.history:
        assert r["search/queries"] <= 45


@pytest.mark.parametrize("method", slow_except(task_comparison("pose6").default, "pose6_random_box"))
def test_a_quick_pose6_comparison_run_asks_no_more_than_its_budget_and_counts_its_waste(pose6, method):
    """Each default method of ``selfteach-compare task=pose6 --quick``, under that quick budget: its queries never
    exceed the budget, and every query is a label or a wasted (unreachable) one; random picks from the box waste
    some, the oracle's none."""
    spec = task_comparison("pose6")
    s = compose_settings([f"+experiment={method}", *SMALL, *spec.quick])
    budget = s.stopping.max_queries
    learner = build_learner(s, pose6)
    records = []
    learner.run(records.append)
    c = learner.counts
    assert c.queries <= budget and max(r["search/queries"] for r in records) <= budget
    assert c.queries == c.labelled + c.unreachable and records[-1]["search/unreachable"] == c.unreachable
    assert learner.rejected.shape[0] == c.unreachable
    if method.endswith("_random_box"):
        assert c.unreachable > 0  # about 70 % of the pose box is out of reach
    if method.endswith("_random"):
        assert c.unreachable == 0


def test_pose6s_domain_is_the_ball_of_rotations_and_nothing_proposes_beyond_it(pose6):
    """pose6's stated domain is the box's positions and the 30° ball of rotation vectors: ``inside`` says so, and
    creation's immigrants and children, the box pool's samples and the comparison's pool all lie in it (half the
    box's cube of rotation vectors does not), while pose6_position's domain is its whole box."""
    g = torch.Generator().manual_seed(4)
    cube = pose6.low + (pose6.high - pose6.low) * torch.rand(400, 6, generator=g, dtype=torch.float64)
    inside = pose6.inside(cube)
    assert inside.tolist() == (cube[:, 3:].norm(dim=1) <= math.radians(30.0)).tolist()
    assert 0.3 < float(inside.double().mean()) < 0.7
    learner = build_learner(compose_settings(["+experiment=pose6", *SMALL]), pose6)
    drawn = learner.creation.random_positions(500, torch.Generator().manual_seed(0))
    assert bool(pose6.inside(drawn).all()) and float(drawn[:, 3:].norm(dim=1).max()) > math.radians(25.0)
    train = learner.training_set
    # the whole box from the start (no start region), so that half the immigrants' cube lies outside the ball
    whole = build_learner(
        compose_settings(["+experiment=pose6", *SMALL, "creation.start=1.0", "creation.widen=0"]), pose6
    )
    counts = CreationCounts()
    positions, _ = whole.creation.fresh_children(train, torch.ones(len(train)), train.inputs, whole.generator, counts)
    # the immigrants are drawn in the ball; the bred children beyond it are dropped unasked, counted as invalid
    assert counts.invalid > 0 and positions.shape[0] > 0.5 * counts.bred
    assert positions.shape[0] > 0 and bool(pose6.inside(positions).all())
    position_task = build_task(compose_settings(["+experiment=pose6_position", *SMALL]))
    assert bool(position_task.inside(position_task.low.expand(3, 3)).all())


def test_the_comparisons_box_pool_samples_pose6s_domain(pose6):
    """The pool of the box that ``selfteach-compare``'s peers and the GP draw from: its samples lie in the ball."""
    pool = Pool(pose6, True, 2, np.random.RandomState(0), samples=300)
    assert pool.positions.shape == (302, 6) and bool(pose6.inside(pool.positions).all())


def test_a_rotation_vector_is_read_back_from_its_rotation():
    g = torch.Generator().manual_seed(0)
    axes = torch.randn(200, 3, generator=g, dtype=torch.float64)
    r = axes / axes.norm(dim=1, keepdim=True) * torch.rand(200, 1, generator=g, dtype=torch.float64) * 3.0
    r = torch.cat([r, 1e-7 * axes[:5]])  # and rotations too small for the sine's division
    assert torch.allclose(rotation_vector(rotation_matrix(r)), r, atol=1e-10)


def test_a_pose6_movement_teaches_the_pose_its_angles_reach_without_the_ik_solver(pose6, monkeypatch):
    """lessons=movement on the pose: each example is the flange pose its angles put it in, by forward kinematics
    alone (the solver is forbidden); a movement whose rotation leaves the 30° ball is wasted."""

    def refuse(*args, **kwargs):
        raise AssertionError("the IK solver was asked")

    monkeypatch.setattr(pose6.teacher.arm, "solve_poses", refuse)
    monkeypatch.setattr(pose6.teacher, "label", refuse)
    g = torch.Generator().manual_seed(1)
    angles = pose6.home_angles.to(torch.float64) + 0.4 * torch.randn(300, 6, generator=g, dtype=torch.float64)
    examples, kept = pose6.move(angles)
    assert 30 < int(kept.sum()) < 300  # some leave the ball or the box
    position, orientation = pose6.teacher.pose_errors(examples.angles, examples.positions)
    assert float(position.max()) < 1e-5 and float(orientation.max()) < 1e-5  # each example's pose is its angles'
    assert bool(pose6.inside(examples.positions).all())
    completed, _ = pose6.teacher.arm.complete(angles)  # within the joint limits
    dropped = pose6.teacher.points_of(completed[~kept])
    assert not bool((pose6.inside(dropped) & ((dropped >= pose6.low) & (dropped <= pose6.high)).all(dim=1)).any())


def test_a_pose6_run_learns_from_its_movements_without_the_ik_solver(monkeypatch):
    settings = compose_settings(
        ["+experiment=pose6", "lessons=movement", "creation.reachability.enabled=false", "stopping.max_steps=4", *SMALL]
    )
    task, learner = run_without_ik(settings, monkeypatch)
    assert learner.step == 4 and learner.counts.movements == learner.counts.queries > len(learner.training_set) > 4
    position, _ = task.teacher.pose_errors(learner.training_set.angles, learner.training_set.positions)
    assert float(position.max()) < 1e-5
