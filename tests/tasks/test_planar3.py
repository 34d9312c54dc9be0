"""The second arm, by config alone: the planar three-link arm's teacher against its closed-form inverse
kinematics, its flat work space (z fixed, no input), and `+experiment=planar3` running two steps."""

from __future__ import annotations

import json
import math

import pytest
import torch

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.figures import workspace_figure
from selfteach.run.experiment import run_experiment
from selfteach.run.model_io import load_model
from selfteach.tasks.task import IKTask

L1, L2, L3 = 0.300, 0.250, 0.100  # urdf/planar3.urdf
YAW = -math.pi / 2  # configs/task/planar3.yaml: the end effector along -y


def closed_form_fk(q: torch.Tensor) -> torch.Tensor:
    a = q[:, 0]
    b = a + q[:, 1]
    c = b + q[:, 2]
    x = L1 * torch.cos(a) + L2 * torch.cos(b) + L3 * torch.cos(c)
    y = L1 * torch.sin(a) + L2 * torch.sin(b) + L3 * torch.sin(c)
    return torch.stack([x, y, torch.zeros_like(x)], dim=1)


def closed_form_ik(p: torch.Tensor) -> torch.Tensor:
    """Fixed yaw, elbow θ2 <= 0: the wrist is the target less the last link, then a two-link arm."""
    wx, wy = p[:, 0] - L3 * math.cos(YAW), p[:, 1] - L3 * math.sin(YAW)
    c2 = (wx**2 + wy**2 - L1**2 - L2**2) / (2 * L1 * L2)
    t2 = -torch.acos(c2.clamp(-1, 1))
    t1 = torch.atan2(wy, wx) - torch.atan2(L2 * torch.sin(t2), L1 + L2 * torch.cos(t2))
    t1 = torch.atan2(torch.sin(t1), torch.cos(t1))
    t3 = YAW - t1 - t2
    return torch.stack([t1, t2, torch.atan2(torch.sin(t3), torch.cos(t3))], dim=1)


@pytest.fixture(scope="module")
def task() -> IKTask:
    return build_task(compose_settings(["+experiment=planar3", "task.offgrid_targets=50"]))


def test_planar_teacher_agrees_with_closed_form_ik(task):
    teacher = task.teacher
    assert teacher.joints == ["shoulder", "elbow", "wrist"]
    g = torch.Generator().manual_seed(5)
    lo, hi = teacher.angle_low + 1e-3, teacher.angle_high.clone()
    hi[1] = -0.1  # away from the stretched elbow, where a millimetre of slack is a large angle
    q = torch.rand(20_000, 3, generator=g, dtype=torch.float64) * (hi - lo) + lo
    q[:, 2] = YAW - q[:, 0] - q[:, 1]
    q = q[(q[:, 2] >= lo[2]) & (q[:, 2] <= hi[2])]
    targets = closed_form_fk(q)
    inside = ((targets >= task.low - 1e-12) & (targets <= task.high + 1e-12)).all(dim=1)
    q, targets = q[inside][:500], targets[inside][:500]
    assert len(q) == 500  # random reachable targets in the task's box
    assert torch.allclose(closed_form_ik(targets), q, atol=1e-9)  # the hand-made model is self-consistent
    assert torch.allclose(teacher.forward(q), targets, atol=1e-6)  # the URDF is that arm
    angles, reachable = teacher.label(targets)
    assert reachable.all()
    assert torch.allclose(angles, q, atol=1e-3, rtol=0)
    # the yaw rule: θ1 + θ2 + θ3 is the fixed end angle
    assert torch.allclose(angles.sum(dim=1), torch.full((500,), YAW, dtype=torch.float64), atol=1e-2)


def test_planar_teacher_rejects_what_the_yaw_rule_cannot_reach(task):
    # Beyond the reach of the arm, and the base itself (the wrist would sit 0.1 m above it, the elbow
    # cannot fold the 0.3 and 0.25 m links onto one point).
    angles, reachable = task.teacher.label(torch.tensor([[0.7, 0.0, 0.0], [0.0, 0.0, 0.0]], dtype=torch.float64))
    assert not reachable.any() and torch.isnan(angles).all()


def test_the_flat_box_codes_x_and_y_only(task):
    assert task.axes == [0, 1] and task.input_code.names == ["x", "y"]
    assert task.num_inputs == 20 and task.num_outputs == 3
    assert task.space.num_points == 121 and 0.7 < task.space.num_reachable / 121 < 1
    positions = task.space.examples.positions
    assert positions.shape[1] == 3 and bool((positions[:, 2] == 0).all())
    assert bool((task.offgrid.positions[:, 2] == 0).all())
    # a genome decodes to a position in the plane, and the position codes back to that genome
    genomes = task.space.examples.inputs[:7]
    decoded, valid = task.genomes_to_positions(genomes)
    assert valid.all() and torch.equal(task.encode_positions(decoded), genomes)
    assert torch.allclose(decoded, positions[:7])


def test_a_planar_work_space_is_drawn_from_above_alone(task):
    grid = task.grid_positions().numpy()
    fig = workspace_figure(
        grid[:4],
        [0, 1, 1, 2],
        grid,
        task.space.reachable.numpy(),
        [[0, 0, 0], [0.3, 0, 0], [0.55, 0, 0], [0.55, -0.1, 0]],
    )
    panels = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert len(panels) == 1 and panels[0].get_title() == "work space (the arm's plane)"


@pytest.mark.slow
def test_planar3_experiment_runs_two_steps(tmp_path):
    s = compose_settings(
        [
            "+experiment=planar3",
            "task.offgrid_targets=20",
            "stopping.max_steps=2",
            "logging.console=false",
            "logging.tensorboard=false",
            "logging.checkpoint=false",
        ]
    )
    assert (s.name, s.task.name, s.task.teacher.urdf) == ("planar3", "planar3", "urdf/planar3.urdf")
    summary = run_experiment(s, tmp_path)
    assert (summary["stop_reason"], summary["steps"]) == ("max_steps", 2)
    records = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert len(records) == 2 and all(math.isfinite(r["grid/G"]) for r in records)
    for name in ("fig8_growth", "fig9_workspace", "fig10_joint_space"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    positions = torch.tensor(json.loads((tmp_path / "training_set.json").read_text())["train_positions"])
    assert positions.shape[1] == 3 and bool((positions[:, 2] == 0).all())
    # the saved model answers (x, y, z) positions of the plane like the RV-M1's
    model = load_model(tmp_path / "model.pt")
    angles = model.predict(torch.tensor([[0.3, -0.1, 0.0], [0.2, 0.1, 0.0]]))
    assert angles.shape == (2, 3) and bool(torch.isfinite(angles).all())
