"""The redundant planar arm, by config alone (task=planar3_free): three joints for (x, y), the end yaw free.

How the task completes and bounds a movement without an orientation rule, its movements' examples
against the closed-form arm, and why averaging postures fails: two postures that reach one position
average to one that does not."""

from __future__ import annotations

import math

import pytest
import torch

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.config.settings import ExplorationSettings
from selfteach.search.counts import CreationCounts
from selfteach.search.lessons import MovementLessons

L1, L2, L3 = 0.300, 0.250, 0.100  # urdf/planar3.urdf
LOW = torch.tensor([-150.0, -160.0, -170.0], dtype=torch.float64) * math.pi / 180  # its joint limits
HIGH = torch.tensor([150.0, 0.0, 170.0], dtype=torch.float64) * math.pi / 180


def closed_form_fk(q: torch.Tensor) -> torch.Tensor:
    a = q[:, 0]
    b = a + q[:, 1]
    c = b + q[:, 2]
    x = L1 * torch.cos(a) + L2 * torch.cos(b) + L3 * torch.cos(c)
    y = L1 * torch.sin(a) + L2 * torch.sin(b) + L3 * torch.sin(c)
    return torch.stack([x, y, torch.zeros_like(x)], dim=1)


def closed_form_ik(p: torch.Tensor, yaw: float) -> torch.Tensor:
    """The one posture (elbow θ2 <= 0) that reaches positions ``p`` (N, 3) with the end link at ``yaw``."""
    wx, wy = p[:, 0] - L3 * math.cos(yaw), p[:, 1] - L3 * math.sin(yaw)
    t2 = -torch.acos(((wx**2 + wy**2 - L1**2 - L2**2) / (2 * L1 * L2)).clamp(-1, 1))
    t1 = torch.atan2(wy, wx) - torch.atan2(L2 * torch.sin(t2), L1 + L2 * torch.cos(t2))
    t3 = yaw - t1 - t2
    return torch.stack([t1, t2, torch.atan2(torch.sin(t3), torch.cos(t3))], dim=1)


def inside_box(p: torch.Tensor) -> torch.Tensor:
    return (p[:, 0] >= 0.0) & (p[:, 0] <= 0.5) & (p[:, 1] >= -0.35) & (p[:, 1] <= 0.35)


@pytest.fixture(scope="module")
def task():
    return build_task(compose_settings(["task=planar3_free", "task.offgrid_targets=40"]))


def test_the_free_task_codes_x_and_y_into_three_angles(task):
    assert task.name == "planar3_free" and task.teacher.end_yaw is None and not task.teacher.hand_down
    assert task.axes == [0, 1] and task.teacher.joints == ["shoulder", "elbow", "wrist"]
    assert torch.allclose(task.joint_low, LOW) and torch.allclose(task.joint_high, HIGH)
    # the free yaw reaches more of the box than planar3's fixed one (105 of its 121 grid points)
    assert task.space.num_reachable > 112


def test_a_free_movement_clamps_every_joint_and_sets_none_by_rule(task):
    angles = torch.tensor(
        [
            [0.9, -1.6, -0.87],  # home: inside the box
            [0.3, -0.5, 2.0],  # θ3 kept as given (planar3's yaw rule would set it to -π/2 - θ1 - θ2)
            [3.0, 0.5, -3.2],  # every joint past a limit: clamped to 150°, 0°, -170°
            [-0.2, -1.0, 0.0],
            [2.5, -0.2, 0.0],  # the hand behind the base (x < 0): outside the box
        ],
        dtype=torch.float64,
    )
    completed, holds = task.teacher.complete(angles)
    clamped = torch.minimum(torch.maximum(angles, LOW), HIGH)
    assert holds.all()  # no closing joint: every clamped posture can be held
    assert torch.equal(completed, clamped)
    assert completed[2].tolist() == pytest.approx([150 * math.pi / 180, 0.0, -170 * math.pi / 180])
    examples, kept = task.move(angles)
    fk = closed_form_fk(clamped)
    assert kept.tolist() == inside_box(fk).tolist() and kept.any() and not kept.all()
    assert torch.allclose(examples.positions.to(torch.float64), fk[kept], atol=1e-6)
    assert torch.allclose(examples.angles.to(torch.float64), clamped[kept], atol=1e-6)


@pytest.mark.parametrize("policy", ["prediction", "random"])
def test_a_free_movement_example_lies_on_the_arm(task, policy, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the IK teacher was asked")

    monkeypatch.setattr(task.teacher, "label", refuse)
    lessons = MovementLessons(task, ExplorationSettings(noise=0.3, policy=policy).motion())
    g = torch.Generator().manual_seed(3)
    goals = task.positions_of(torch.rand(200, 2, generator=g, dtype=torch.float64) * 0.3 + 0.05)
    counts = CreationCounts()
    examples, kept = lessons.motion.move(lessons.motion.angles_for(goals, None, g, around=task.home_angles), counts)
    assert counts.movements == counts.queries == 200 and counts.unreachable == int((~kept).sum()) > 0
    assert len(examples) == int(kept.sum()) > 50
    angles = examples.angles.to(torch.float64)
    assert torch.allclose(closed_form_fk(angles), examples.positions.to(torch.float64), atol=1e-6)
    assert bool(((angles >= LOW - 1e-6) & (angles <= HIGH + 1e-6)).all())
    # the end yaw follows the movement, not a rule
    assert float(angles.sum(dim=1).std()) > 0.2


def test_the_teacher_answers_one_posture_of_many(task):
    targets = task.offgrid.positions.to(torch.float64)
    angles, reachable = task.teacher.label(targets)
    assert reachable.all()  # the reference targets are answered ones
    assert float((closed_form_fk(angles) - targets).norm(dim=1).max()) <= 1e-3
    yaws = angles.sum(dim=1)
    assert float(yaws.max() - yaws.min()) > 0.5  # no yaw rule: the answer's end angle varies with the target
    # and another yaw reaches the same targets just as well: the answer is one of a family
    other = closed_form_ik(targets, -math.pi / 2)
    ok = ((other >= LOW) & (other <= HIGH)).all(dim=1) & ((yaws + math.pi / 2).abs() > 0.3)
    assert int(ok.sum()) > 5
    assert torch.allclose(closed_form_fk(other[ok]), targets[ok], atol=1e-9)


def test_the_mean_of_two_postures_of_one_position_misses_it():
    """Why direct inverse modelling on random movements fails here (Jordan & Rumelhart 1992): fitted to
    postures that reach one position, a net answers their mean, which reaches another."""
    p = torch.tensor([[0.35, 0.05, 0.0]], dtype=torch.float64)
    a, b = closed_form_ik(p, -math.pi / 2), closed_form_ik(p, math.pi / 6)
    assert torch.allclose(closed_form_fk(a), p, atol=1e-12) and torch.allclose(closed_form_fk(b), p, atol=1e-12)
    assert bool(((a >= LOW) & (a <= HIGH)).all() and ((b >= LOW) & (b <= HIGH)).all())
    miss = float((closed_form_fk((a + b) / 2) - p).norm()) * 1000
    assert miss > 20.0  # mm
