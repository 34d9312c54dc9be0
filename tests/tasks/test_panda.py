"""The seven-joint arm (urdf/panda.urdf, the Franka Emika Panda from Franka's modified DH parameters): the file is
the DH table, its ready posture puts the flange where Franka's does, its limits are Franka's, and the pose tasks
on it (configs/task/panda_pose.yaml, panda_position.yaml) answer within their tolerances with 7 joints."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest
import torch

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.tasks.pose import PoseTask
from selfteach.tasks.task import resolve_path
from selfteach.tasks.teacher import KinematicTeacher, rotation_angle

PI = math.pi
URDF = resolve_path("urdf/panda.urdf")
JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
# Franka Emika, "Robot and interface specifications" (frankaemika.github.io/docs/control_parameters.html):
# modified DH (a_{i-1}, d_i, α_{i-1}) per joint, metres and radians; the last row is the flange (fixed)
PANDA_DH = [(0.0, 0.333, 0.0), (0.0, 0.0, -PI / 2), (0.0, 0.316, PI / 2), (0.0825, 0.0, PI / 2)]
PANDA_DH += [(-0.0825, 0.384, -PI / 2), (0.0, 0.0, PI / 2), (0.088, 0.0, PI / 2)]
FLANGE = (0.0, 0.107, 0.0)
LOWER = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
UPPER = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
VELOCITY = [2.175] * 4 + [2.61] * 3  # rad/s
EFFORT = [87.0] * 4 + [12.0] * 3  # N m
READY = [0.0, -PI / 4, 0.0, -3 * PI / 4, 0.0, PI / 2, PI / 4]
SMALL = ["task.offgrid_targets=20", "logging.console=false", "logging.tensorboard=false", "logging.figures=false"]


def _modified_dh(a: float, d: float, alpha: float, theta: torch.Tensor) -> torch.Tensor:
    """(N, 4, 4): Rx(α) Tx(a) Rz(θ) Tz(d), written out."""
    c, s, ca, sa = torch.cos(theta), torch.sin(theta), math.cos(alpha), math.sin(alpha)
    t = torch.zeros(theta.shape[0], 4, 4, dtype=torch.float64)
    t[:, 0, 0], t[:, 0, 1], t[:, 0, 3] = c, -s, a
    t[:, 1, 0], t[:, 1, 1], t[:, 1, 2], t[:, 1, 3] = s * ca, c * ca, -sa, -sa * d
    t[:, 2, 0], t[:, 2, 1], t[:, 2, 2], t[:, 2, 3] = s * sa, c * sa, ca, ca * d
    t[:, 3, 3] = 1.0
    return t


def dh_forward(q: torch.Tensor) -> torch.Tensor:
    """(N, 4, 4): the flange pose, the product of the modified-DH transforms of the joints and the flange."""
    out = torch.eye(4, dtype=torch.float64).repeat(q.shape[0], 1, 1)
    for i, (a, d, alpha) in enumerate(PANDA_DH):
        out = out @ _modified_dh(a, d, alpha, q[:, i])
    return out @ _modified_dh(*FLANGE, torch.zeros(q.shape[0], dtype=torch.float64))


def _joint_elements() -> list[ET.Element]:
    """The URDF's joints from panda_link0 to panda_link8, in chain order."""
    joints = ET.parse(URDF).getroot().findall("joint")
    by_parent = {j.find("parent").get("link"): j for j in joints}
    chain, link = [], "panda_link0"
    while link in by_parent:
        chain.append(by_parent[link])
        link = chain[-1].find("child").get("link")
    assert link == "panda_link8"
    return chain


def urdf_forward(q: torch.Tensor) -> torch.Tensor:
    """(N, 4, 4): the flange pose read from the file's numbers in float64 (origin xyz, rpy = Rz(y) Ry(p) Rx(r), then
    the turn about the joint's axis), not through a URDF parser."""
    out = torch.eye(4, dtype=torch.float64).repeat(q.shape[0], 1, 1)
    revolute = 0
    for joint in _joint_elements():
        origin = joint.find("origin")
        assert origin is not None
        x, y, z = (float(v) for v in str(origin.get("xyz")).split())
        roll, pitch, yaw = (float(v) for v in str(origin.get("rpy")).split())
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        cy, sy = math.cos(yaw), math.sin(yaw)
        rot = torch.tensor([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]], dtype=torch.float64)
        rot = rot @ torch.tensor([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]], dtype=torch.float64)
        rot = rot @ torch.tensor([[1, 0, 0], [0, cr, -sr], [0, sr, cr]], dtype=torch.float64)
        fixed = torch.eye(4, dtype=torch.float64)
        fixed[:3, :3], fixed[:3, 3] = rot, torch.tensor([x, y, z], dtype=torch.float64)
        out = out @ fixed
        if joint.get("type") == "revolute":
            axis = joint.find("axis")
            assert axis is not None and [float(v) for v in str(axis.get("xyz")).split()] == [0.0, 0.0, 1.0]
            out = out @ _modified_dh(0.0, 0.0, 0.0, q[:, revolute])  # Rz(θ)
            revolute += 1
    assert revolute == 7
    return out


@pytest.fixture(scope="module")
def teacher() -> KinematicTeacher:
    return KinematicTeacher.from_urdf(URDF, "panda_link8", home=READY, hand_down=False, max_iterations=100, patience=5)


def _random_configurations(teacher: KinematicTeacher, n: int, seed: int = 0) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    return teacher.low + (teacher.high - teacher.low) * torch.rand(n, 7, generator=g, dtype=torch.float64)


def test_the_urdf_is_the_pandas_modified_dh_table(teacher):
    assert teacher.joints == JOINTS
    q = torch.cat([torch.zeros(1, 7, dtype=torch.float64), torch.tensor([READY]), _random_configurations(teacher, 50)])
    # the file's own numbers are the DH table, to rounding
    assert torch.allclose(urdf_forward(q), dh_forward(q), rtol=0.0, atol=1e-9)
    # and the teacher's forward kinematics (pytorch-kinematics) is it too: that parser reads rpy in float32, so
    # the turns of π/2 are off by about 4e-8 rad (measured: 2.4e-8 at most over 1,000 random configurations)
    assert torch.allclose(teacher.forward_pose(q), dh_forward(q), rtol=0.0, atol=1e-7)
    # the zero pose: the arm upright, the flange at (a4 + a5 + a7, 0, d1 + d3 + d5 - d_flange) pointing down
    zero = urdf_forward(q[:1])[0]
    assert zero[:3, 3].tolist() == pytest.approx([0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107], abs=1e-12)
    assert zero[:3, 2].tolist() == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)


def test_the_ready_posture_puts_the_flange_in_front_pointing_straight_down(teacher):
    """Ready [0, -π/4, 0, -3π/4, 0, π/2, π/4]: the flange at (0.30689, 0, 0.59028) m (computed here), its z axis
    along -z (the tool straight down) and its x axis at -45° about z (joint 7 at π/4)."""
    pose = teacher.forward_pose(torch.tensor([READY], dtype=torch.float64))[0]
    assert pose[:3, 3].tolist() == pytest.approx([0.306891, 0.0, 0.590282], abs=1e-6)
    assert pose[:3, 2].tolist() == pytest.approx([0.0, 0.0, -1.0], abs=1e-7)
    assert pose[:3, 0].tolist() == pytest.approx([math.sqrt(0.5), -math.sqrt(0.5), 0.0], abs=1e-7)


def test_the_joint_limits_are_frankas(teacher):
    assert teacher.low.tolist() == LOWER and teacher.high.tolist() == UPPER
    limits = [j.find("limit") for j in _joint_elements() if j.get("type") == "revolute"]
    assert [float(el.get("velocity")) for el in limits] == VELOCITY
    assert [float(el.get("effort")) for el in limits] == EFFORT
    assert bool(((teacher.home >= teacher.low) & (teacher.home <= teacher.high)).all())


@pytest.fixture(scope="module")
def pose_teacher():
    """The teacher of configs/task/panda_pose.yaml (its tolerances, iterations and home), as a run builds it."""
    return PoseTask.teacher_of(compose_settings(["task=panda_pose", "logging.console=false"]).task)


def test_the_teacher_answers_a_reachable_pose_within_its_tolerances(pose_teacher):
    """Poses by forward kinematics of random angles within ±0.4 rad of the ready posture (inside the limits): the
    teacher answers every one, within 1 mm and 1°, with angles inside the limits; hardly ever the angles the
    pose came from (measured: 3 of 1,000), since seven joints leave a family of postures per pose."""
    arm = pose_teacher.arm
    g = torch.Generator().manual_seed(3)
    q = arm.home + 0.4 * (2 * torch.rand(200, 7, generator=g, dtype=torch.float64) - 1)
    q = torch.minimum(torch.maximum(q, arm.low), arm.high)
    points = pose_teacher.points_of(q)
    assert float(points[:, 3:].norm(dim=1).max()) < PI  # rotation vectors read back unambiguously
    asked = points[:, 3:].norm(dim=1) <= pose_teacher.max_rotation  # the task asks no more than 30°
    assert int(asked.sum()) > 50
    angles, reached = pose_teacher.label(points[asked])
    assert bool(reached.all())
    position, orientation = pose_teacher.pose_errors(angles, points[asked])
    assert float(position.max()) <= 1e-3 and float(orientation.max()) <= math.radians(1.0)
    assert bool(((angles >= arm.low) & (angles <= arm.high)).all())
    assert float((angles - q[asked]).abs().max()) > 0.05  # another posture of the same pose


def test_the_answer_depends_on_where_the_solver_starts(teacher):
    """Redundancy: the same poses solved from another start are reached as well, by other angles."""
    g = torch.Generator().manual_seed(5)
    q = teacher.home + 0.3 * (2 * torch.rand(20, 7, generator=g, dtype=torch.float64) - 1)
    goals = teacher.forward_pose(q)
    other_home = (teacher.home + torch.tensor([0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 0.0], dtype=torch.float64)).tolist()
    other = KinematicTeacher.from_urdf(
        URDF, "panda_link8", home=other_home, hand_down=False, max_iterations=100, patience=5
    )
    a, reached_a = teacher.solve_poses(goals)
    b, reached_b = other.solve_poses(goals)
    both = reached_a & reached_b
    assert int(both.sum()) >= 15
    assert float((a[both] - b[both]).abs().max(dim=1).values.min()) > 0.05  # every pose: two postures
    for angles in (a[both], b[both]):
        m = teacher.forward_pose(angles)
        assert float((m[:, :3, 3] - goals[both, :3, 3]).norm(dim=1).max()) <= 1e-3
        assert float(rotation_angle(m[:, :3, :3], goals[both, :3, :3]).max()) <= math.radians(1.0)


@pytest.mark.parametrize("experiment, dims", [("panda_pose", 6), ("panda_position", 3)])
def test_a_panda_pose_task_builds_with_seven_joints_and_its_metrics_run(experiment, dims):
    task = build_task(compose_settings([f"+experiment={experiment}", *SMALL]))
    assert isinstance(task, PoseTask) and task.dims == dims and task.num_inputs == dims and not task.gridded
    assert task.teacher.joints == JOINTS and task.home_angles.tolist() == pytest.approx(READY)
    reference = task.offgrid
    assert reference.positions.shape == (20, dims) and reference.angles.shape == (20, 7)
    out = task.metrics(task.encode_angles(reference.angles), reference)  # the teacher's own answers
    assert set(out) == set(PoseTask.metric_names) and all(math.isfinite(v) for v in out.values())
    assert out["position_error_mm"] < 1.0 and out["orientation_error_deg"] < 1.0 and out["G"] == 1.0
    wrong = task.metrics(task.encode_angles(reference.angles + 0.1), reference)  # every joint 0.1 rad off
    assert wrong["position_error_mm"] > 10.0 and wrong["angle_error_deg"] == pytest.approx(math.degrees(0.1), 1e-3)


def test_the_teachers_posture_is_one_smooth_branch(pose_teacher):
    """One posture per pose: the solver from the ready posture answers neighbouring poses (5 mm and 2° apart) with
    neighbouring postures (median 2.4°, measured), so a net can fit its answers. A solver that started each pose
    from a random posture would answer them with postures tens of degrees apart."""
    g = torch.Generator().manual_seed(1)
    arm = pose_teacher.arm
    q = torch.tensor(READY, dtype=torch.float64) + 0.4 * (2 * torch.rand(300, 7, generator=g, dtype=torch.float64) - 1)
    q = torch.minimum(torch.maximum(q, arm.angle_low), arm.angle_high)
    poses = pose_teacher.points_of(q)
    poses = poses[poses[:, 3:].norm(dim=1) <= pose_teacher.max_rotation - math.radians(5)]  # asked, and near too
    assert poses.shape[0] > 50
    near = poses.clone()
    near[:, :3] += 0.005 / math.sqrt(3) * torch.randn(poses.shape[0], 3, generator=g, dtype=torch.float64)
    near[:, 3:] += math.radians(2) / math.sqrt(3) * torch.randn(poses.shape[0], 3, generator=g, dtype=torch.float64)
    a, ok_a = pose_teacher.label(poses)
    b, ok_b = pose_teacher.label(near)
    both = ok_a & ok_b
    assert both.float().mean() > 0.9
    distance = (a[both] - b[both]).norm(dim=1) * 180 / PI
    assert float(distance.median()) < 5.0 and float((distance > 20).float().mean()) < 0.02


def _panda_task():
    return build_task(compose_settings(["+experiment=panda_pose_movement", *SMALL]))


def _near_ready(n: int, spread: float, seed: int) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    return torch.tensor(READY, dtype=torch.float64) + spread * torch.randn(n, 7, generator=g, dtype=torch.float64)


def test_the_pose_tasks_jacobian_is_the_derivative_of_its_coordinates():
    """PoseTask.coordinate_jacobian (N, 6, 7): a small joint movement moves the pose by J times it, to second order."""
    task = _panda_task()
    q = _near_ready(20, 0.3, 2)
    step = 1e-4 * torch.randn(20, 7, generator=torch.Generator().manual_seed(3), dtype=torch.float64)
    moved = task.teacher.points_of(q + step) - task.teacher.points_of(q)
    jacobian = task.coordinate_jacobian(q)
    assert jacobian.shape == (20, 6, 7)
    predicted = (jacobian @ step.unsqueeze(-1)).squeeze(-1)
    assert float((moved - predicted).norm(dim=1).max()) < 1e-3 * float(moved.norm(dim=1).min())


def test_the_home_posture_rule_moves_the_posture_home_and_leaves_the_pose():
    """exploration.posture=home on the seven-joint arm: the answer's offset from the ready posture along the pose's
    self-motion is taken back (the posture comes closer to home) while the pose stays (to first order), and the noise
    moves only the hand: none of it lies in the null space."""
    from selfteach.search.lessons import HomePosture

    task = _panda_task()
    rule = HomePosture(task, pull=1.0)
    answers = _near_ready(50, 0.4, 4)
    home = task.home_angles.to(torch.float64)
    shaped = rule.shape(answers, None)
    assert bool(((shaped - home).norm(dim=1) < (answers - home).norm(dim=1)).all())
    moved = (shaped - answers).norm(dim=1)
    pose_moved = (task.teacher.points_of(shaped) - task.teacher.points_of(answers))[:, :3].norm(dim=1)
    g = torch.Generator().manual_seed(7)
    random = torch.randn(50, 7, generator=g, dtype=torch.float64)
    random = random / random.norm(dim=1, keepdim=True) * moved.unsqueeze(1)  # a movement of each one's size
    random_moved = (task.teacher.points_of(answers + random) - task.teacher.points_of(answers))[:, :3].norm(dim=1)
    assert float(moved.median()) > 0.1  # radians: the posture moves (0.27, measured) ...
    assert float(pose_moved.median()) < 0.1 * float(random_moved.median())  # ... the hand 2 mm, not 70 (measured)
    noise = 0.05 * torch.randn(50, 7, generator=torch.Generator().manual_seed(5), dtype=torch.float64)
    explored = rule.shape(answers, noise) - shaped
    jacobian = task.coordinate_jacobian(answers)
    still = torch.eye(7, dtype=torch.float64) - torch.linalg.pinv(jacobian) @ jacobian
    assert float((still @ explored.unsqueeze(-1)).norm(dim=1).max()) < 1e-9  # no noise in the null space
    assert float(explored.norm(dim=1).median()) > 0.5 * float(noise.norm(dim=1).median())  # the rest kept


def test_the_home_posture_rule_changes_nothing_on_an_arm_without_redundancy():
    """On the UR5's six joints and six coordinates the null space is empty: the angles are the answer plus the noise."""
    from selfteach.search.lessons import HomePosture

    task = build_task(compose_settings(["+experiment=pose6", *SMALL]))
    rule = HomePosture(task, pull=1.0)
    g = torch.Generator().manual_seed(6)
    answers = task.home_angles.to(torch.float64) + 0.3 * torch.randn(30, 6, generator=g, dtype=torch.float64)
    noise = 0.05 * torch.randn(30, 6, generator=g, dtype=torch.float64)
    assert torch.allclose(rule.shape(answers, noise), answers + noise, atol=1e-8)


def test_a_panda_run_with_the_home_posture_rule_learns_from_its_movements_without_the_ik_solver(monkeypatch):
    """panda_pose_movement with exploration.posture=home: every example is the pose its angles reach (forward
    kinematics only), and D's postures lie nearer the ready posture than the free rule's at equal movements."""
    from helpers import run_without_ik

    runs = {}
    for posture in ("free", "home"):
        settings = compose_settings(
            ["+experiment=panda_pose_movement", f"exploration.posture={posture}", "stopping.max_steps=6", *SMALL]
        )
        task, learner = run_without_ik(settings, monkeypatch)
        assert learner.counts.movements == learner.counts.queries > len(learner.training_set) > 20
        d = learner.training_set
        position, _ = task.teacher.pose_errors(d.angles, d.positions)
        assert float(position.max()) < 1e-5
        runs[posture] = float((d.angles.to(torch.float64) - task.home_angles.to(torch.float64)).norm(dim=1).mean())
    assert runs["home"] < runs["free"], runs


def test_the_home_posture_rule_leaves_a_diverged_answer_to_be_wasted():
    """A row of NaN answers (a diverged net) moves as the free rule's, NaN, and the other rows keep the rule."""
    from selfteach.search.lessons import HomePosture

    task = _panda_task()
    rule = HomePosture(task, pull=1.0)
    answers = _near_ready(4, 0.3, 8)
    whole = rule.shape(answers, None)
    answers[1] = float("nan")
    shaped = rule.shape(answers, None)
    assert bool(torch.isnan(shaped[1]).all()) and torch.equal(shaped[[0, 2, 3]], whole[[0, 2, 3]])
    _, kept = task.move(shaped)
    assert kept.tolist()[1] is False
