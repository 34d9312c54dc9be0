"""The RV-M1 URDF and the pytorch-kinematics teacher against closed-form kinematics worked out by hand."""

import math

import pytest
import torch
from helpers import ROOT

from selfteach.tasks.teacher import KinematicTeacher, TeacherError, load_serial_chain

URDF = ROOT / "urdf" / "rvm1.urdf"
JOINTS = ["waist", "shoulder", "elbow", "wrist_pitch"]
HOME = [0.0, 0.6, -1.2, -math.pi / 2 + 0.6, 0.0]
BASE, UPPER, FORE, HAND = 0.300, 0.250, 0.160, 0.072
LOW = torch.tensor([-150.0, -30.0, -110.0, -90.0], dtype=torch.float64) * math.pi / 180
HIGH = torch.tensor([150.0, 100.0, 0.0, 90.0], dtype=torch.float64) * math.pi / 180


def closed_form_fk(q: torch.Tensor) -> torch.Tensor:
    """Flange position of the RV-M1 geometry, by hand: a planar 3-link arm turned by the waist."""
    t1, t2, t3, t4 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r = UPPER * torch.cos(t2) + FORE * torch.cos(t2 + t3) + HAND * torch.cos(t2 + t3 + t4)
    z = BASE + UPPER * torch.sin(t2) + FORE * torch.sin(t2 + t3) + HAND * torch.sin(t2 + t3 + t4)
    return torch.stack([r * torch.cos(t1), r * torch.sin(t1), z], dim=1)


def closed_form_ik(p: torch.Tensor) -> torch.Tensor:
    """Hand-down, elbow-up inverse kinematics of the same geometry."""
    t1 = torch.atan2(p[:, 1], p[:, 0])
    wr = torch.hypot(p[:, 0], p[:, 1])
    wz = p[:, 2] + HAND - BASE
    c3 = (wr**2 + wz**2 - UPPER**2 - FORE**2) / (2 * UPPER * FORE)
    t3 = -torch.acos(c3.clamp(-1, 1))
    t2 = torch.atan2(wz, wr) + torch.atan2(FORE * torch.sin(-t3), UPPER + FORE * torch.cos(t3))
    t4 = -math.pi / 2 - t2 - t3
    return torch.stack([t1, t2, t3, t4], dim=1)


def sample_hand_down(n: int, seed: int = 0, margin: float = 0.0) -> torch.Tensor:
    """Random joint angles within the limits (shrunk by margin) with the hand pointing down."""
    g = torch.Generator().manual_seed(seed)
    lo, hi = LOW + margin, HIGH - margin
    q = torch.rand(20 * n, 4, generator=g, dtype=torch.float64) * (hi - lo) + lo
    q[:, 3] = -math.pi / 2 - q[:, 1] - q[:, 2]
    q = q[(q[:, 3] >= lo[3]) & (q[:, 3] <= hi[3])]
    return q[:n]


@pytest.fixture(scope="module")
def teacher():
    return KinematicTeacher.from_urdf(URDF, "tool0", joints=JOINTS, home=HOME)


def test_urdf_forward_kinematics_matches_closed_form():
    chain = load_serial_chain(URDF, "tool0").to(dtype=torch.float64)
    g = torch.Generator().manual_seed(3)
    lo = torch.tensor(chain.get_joint_limits()[0], dtype=torch.float64)
    hi = torch.tensor(chain.get_joint_limits()[1], dtype=torch.float64)
    q = torch.rand(500, 5, generator=g, dtype=torch.float64) * (hi - lo) + lo
    got = chain.forward_kinematics(q).get_matrix()[:, :3, 3]
    assert torch.allclose(got, closed_form_fk(q), atol=1e-6, rtol=0)
    assert chain.get_joint_parameter_names() == JOINTS + ["wrist_roll"]
    assert torch.allclose(lo[:4], LOW) and torch.allclose(hi[:4], HIGH)


def test_teacher_forward_matches_closed_form(teacher):
    q = sample_hand_down(200, seed=1)
    assert torch.allclose(teacher.forward(q), closed_form_fk(q), atol=1e-6, rtol=0)


def test_teacher_agrees_with_closed_form_ik(teacher):
    q = sample_hand_down(1000, seed=2, margin=1e-3)
    targets = closed_form_fk(q)
    assert torch.allclose(closed_form_ik(targets), q, atol=1e-9)  # the hand-made model is self-consistent
    angles, reachable = teacher.label(targets)
    assert reachable.float().mean() >= 0.99
    assert torch.allclose(angles[reachable], q[reachable], atol=1e-3, rtol=0)
    # every label, put through forward kinematics, lands on its target
    err = (closed_form_fk(angles[reachable]) - targets[reachable]).norm(dim=1)
    assert err.max() <= teacher.tolerance
    assert angles.dtype == targets.dtype and angles.shape == (1000, 4)


def test_unreachable_targets_get_no_label(teacher):
    targets = torch.tensor(
        [
            [0.60, 0.00, 0.20],  # beyond reach (radius 410 mm at most)
            [0.00, 0.00, 0.10],  # inside the base column
            [0.02, 0.01, 0.30],  # on the waist axis, closer than the 97 mm minimum radius
            [-0.30, 0.02, 0.20],  # behind: the waist would need about 176 degrees, beyond +-150
            [0.20, 0.00, 0.70],  # above: the hand cannot point down there
        ],
        dtype=torch.float64,
    )
    angles, reachable = teacher.label(targets)
    assert not reachable.any()
    assert torch.isnan(angles).all()


def test_reachable_in_front_and_float32(teacher):
    targets = torch.tensor([[0.25, 0.05, 0.15], [0.30, -0.10, 0.05]], dtype=torch.float32)
    angles, reachable = teacher.label(targets)
    assert reachable.all() and angles.dtype == torch.float32
    assert torch.allclose(teacher.forward(angles), targets, atol=1e-3)


def test_bad_inputs_name_what_is_wrong(teacher, tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.urdf"):
        KinematicTeacher.from_urdf(tmp_path / "nope.urdf", "tool0")
    with pytest.raises(TeacherError, match="end link 'hand_flange'.*tool0"):
        KinematicTeacher.from_urdf(URDF, "hand_flange")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(TeacherError, match="malformed URDF.*broken.urdf"):
        KinematicTeacher.from_urdf(broken, "a")
    with pytest.raises(TeacherError, match=r"joints: \['wrist_yaw'\] are not joints of the chain"):
        KinematicTeacher.from_urdf(URDF, "tool0", joints=["waist", "wrist_yaw"])
    with pytest.raises(TeacherError, match=r"home: must have one angle per joint of the chain \(5"):
        KinematicTeacher.from_urdf(URDF, "tool0", home=[0, 0, 0])
    with pytest.raises(TeacherError, match=r"home: puts joints beyond their limits \(radians\): elbow="):
        KinematicTeacher.from_urdf(URDF, "tool0", home=[0, 0.6, 0.5, 0, 0])
    with pytest.raises(TeacherError, match="tolerance: must be a finite number > 0, got 0.0"):
        KinematicTeacher.from_urdf(URDF, "tool0", tolerance=0.0)
    with pytest.raises(ValueError, match="shape \\(N, 3\\)"):
        teacher.label(torch.zeros(4, 2))
    with pytest.raises(ValueError, match="non-finite"):
        teacher.label(torch.tensor([[0.2, 0.0, float("nan")]]))
    with pytest.raises(ValueError, match="shape \\(N, 4\\)"):
        teacher.forward(torch.zeros(3, 5))


@pytest.mark.parametrize(
    "key, value",
    [
        ("home", [0.0, 0.6, 0.5, 0.0, 0.0]),
        ("home", [0.0, 0.6]),
        ("joints", ["waist", "wrist_yaw"]),
        ("joints", ["waist", "waist"]),
        ("patience", 0),
        ("step_size", math.inf),
        ("end_yaw", 0.5),  # with hand_down: two orientation rules
    ],
)
def test_a_teacher_built_without_settings_is_told_what_validation_says(key, value):
    # The constructor asks the functions validation asks (the field rules, the chain's fit, the
    # orientation rule): the same text, under the argument's name instead of the setting's key.
    from helpers import tiny

    from selfteach.run.validation import settings_problems

    s = tiny()
    setattr(s.task.teacher, key, value)
    (problem,) = settings_problems(s)
    with pytest.raises(TeacherError) as err:
        KinematicTeacher.from_urdf(URDF, "tool0", **{"joints": JOINTS, "home": HOME, key: value})
    assert problem.replace(" 'rvm1.urdf' to 'tool0'", "") == f"task.teacher.{err.value}"  # validation names the file


def test_cached_forward_equals_the_chain_for_every_joint(teacher):
    # teacher.forward walks a cached list of the chain's offsets and axes (evaluation runs it every
    # step); it must equal pytorch-kinematics' own product of transforms, wrist roll and float32 too.
    assert teacher._path is not None  # the RV-M1 chain takes the cached path
    g = torch.Generator().manual_seed(7)
    lo, hi = teacher.angle_low, teacher.angle_high
    q = torch.rand(300, 4, generator=g, dtype=torch.float64) * (hi - lo) + lo
    want = teacher.chain.forward_kinematics(teacher._full_config(q)).get_matrix()[:, :3, 3]
    assert torch.allclose(teacher.forward(q), want, atol=1e-12, rtol=0)
    assert teacher.forward(q.float()).dtype == torch.float32
    other = KinematicTeacher.from_urdf(URDF, "tool0", joints=JOINTS + ["wrist_roll"], home=HOME)
    q5 = torch.cat([q, torch.rand(300, 1, generator=g, dtype=torch.float64) * 2 - 1], dim=1)
    want5 = other.chain.forward_kinematics(other._full_config(q5)).get_matrix()[:, :3, 3]
    assert torch.allclose(other.forward(q5), want5, atol=1e-12, rtol=0)
