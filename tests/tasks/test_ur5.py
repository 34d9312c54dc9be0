"""The six-joint arm (urdf/ur5.urdf, the UR5 from its published DH parameters): its forward kinematics is the
DH product, and within its joint limits the teacher's full-pose IK from home gives back the angles a pose came
from (one branch), for the share of configurations measured here."""

from __future__ import annotations

import math

import pytest
import torch

from selfteach.tasks.task import resolve_path
from selfteach.tasks.teacher import KinematicTeacher, rotation_angle

PI = math.pi
# Universal Robots, "DH parameters for calculations of kinematics and dynamics": (d, a, α) per joint, metres
UR5_DH = [(0.089159, 0.0, PI / 2), (0.0, -0.425, 0.0), (0.0, -0.39225, 0.0), (0.10915, 0.0, PI / 2)]
UR5_DH += [(0.09465, 0.0, -PI / 2), (0.0823, 0.0, 0.0)]
HOME = [0.0, -PI / 2, PI / 2, -PI / 2, -PI / 2, 0.0]


def dh_forward(q: torch.Tensor) -> torch.Tensor:
    """(N, 4, 4): the product of T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i), standard DH."""
    out = torch.eye(4, dtype=torch.float64).repeat(q.shape[0], 1, 1)
    for i, (d, a, alpha) in enumerate(UR5_DH):
        c, s = torch.cos(q[:, i]), torch.sin(q[:, i])
        ca, sa = math.cos(alpha), math.sin(alpha)
        t = torch.zeros(q.shape[0], 4, 4, dtype=torch.float64)
        t[:, 0, 0], t[:, 0, 1], t[:, 0, 2], t[:, 0, 3] = c, -s * ca, s * sa, a * c
        t[:, 1, 0], t[:, 1, 1], t[:, 1, 2], t[:, 1, 3] = s, c * ca, -c * sa, a * s
        t[:, 2, 1], t[:, 2, 2], t[:, 2, 3], t[:, 3, 3] = sa, ca, d, 1.0
        out = out @ t
    return out


@pytest.fixture(scope="module")
def teacher() -> KinematicTeacher:
    return KinematicTeacher.from_urdf(
        resolve_path("urdf/ur5.urdf"), "tool0", home=HOME, hand_down=False, max_iterations=100, patience=5
    )


def _random_configurations(teacher: KinematicTeacher, n: int, seed: int = 0) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    return teacher.low + (teacher.high - teacher.low) * torch.rand(n, 6, generator=g, dtype=torch.float64)


def test_the_urdf_is_the_ur5s_dh_table(teacher):
    assert teacher.joints == ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
    q = torch.cat([torch.zeros(1, 6), torch.tensor([HOME]), _random_configurations(teacher, 6, seed=4)])
    q = q.to(torch.float64)
    assert torch.allclose(teacher.forward_pose(q), dh_forward(q), atol=1e-6)
    # the zero pose: the arm stretched along -x, tool0 at (a2 + a3, -(d4 + d6), d1 - d5)
    assert teacher.forward_pose(q[:1])[0, :3, 3].tolist() == pytest.approx([-0.81725, -0.19145, -0.005491], abs=1e-6)
    # home: the tool points straight down
    assert teacher.forward_pose(q[1:2])[0, :3, 2].tolist() == pytest.approx(
        [0.0, 0.0, -1.0], abs=1e-6
    )  # pytorch-kinematics reads rpy in float32


def test_a_known_rotation_gives_its_angle():
    axis = torch.tensor([1.0, 2.0, 2.0], dtype=torch.float64) / 3.0
    k = torch.tensor([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]], dtype=torch.float64)
    for angle in (0.0, 0.3, 1.0, 3.0):
        r = torch.eye(3, dtype=torch.float64) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)  # Rodrigues
        base = torch.linalg.qr(torch.randn(3, 3, dtype=torch.float64, generator=torch.Generator().manual_seed(1)))[0]
        assert float(rotation_angle(base[None], (base @ r)[None])[0]) == pytest.approx(angle, abs=1e-7)


def test_within_the_limits_the_teachers_pose_ik_gives_back_the_angles(teacher):
    """Random configurations -> forward kinematics -> the teacher's IK from home: the same angles (measured: 96 %
    of 1,000; 0.8 % other angles that reach the pose too, all with the elbow folded near its limit, where
    many angles reach nearly one pose; the rest not solved from home)."""
    q = _random_configurations(teacher, 300)
    angles, reached = teacher.solve_poses(teacher.forward_pose(q))
    same = reached & ((angles - q).abs().max(dim=1).values < 1e-3)
    other = reached & ~same
    print(f"round trip: {float(same.double().mean()):.3f} the same angles, {int(other.sum())} of 300 other ones")
    assert float(same.double().mean()) > 0.93
    # one branch: almost every pose solved comes back as the angles it came from; the few that do not are
    # the folded elbow's near-singular poses, not another branch
    assert int(other.sum()) <= 6
    assert bool((q[other, 2] > teacher.high[2] - 0.3).all())
    # what it calls reached does reach the pose: within 1 mm and 0.01 rad
    m = teacher.forward_pose(torch.where(reached[:, None], angles, q))
    goal = teacher.forward_pose(q)
    assert float((m[:, :3, 3] - goal[:, :3, 3]).norm(dim=1).max()) <= 1e-3
    assert float(rotation_angle(m[:, :3, :3], goal[:, :3, :3]).max()) <= 1e-2
    assert bool(torch.isnan(angles[~reached]).all())
