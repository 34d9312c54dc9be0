"""An arm's pose as a task: the hand's position, and with six inputs its orientation too.

``task.kind: pose`` on an arm of any number of joints: six (the UR5, ``urdf/ur5.urdf``: ``task=pose6``)
or seven (the Franka Emika Panda, ``urdf/panda.urdf``: ``task=panda_pose``, redundant). The box's
coordinates say what is asked of the arm:

- three (``task=pose6_position``): the flange's position (x, y, z); its orientation held at the
  nominal one, that of the arm's home pose (the UR5's: the tool pointing straight down);
- six (``task=pose6``): the position and a rotation vector (r_x, r_y, r_z) of the orientation's
  deviation from the nominal one, R = exp([r]×) R_nominal (in the base frame); a rotation vector
  longer than ``task.params.max_rotation_deg`` lies outside the task's domain (a ball of rotation
  vectors inside the box, :meth:`PoseTask.inside`): creation and the box pools never propose it, and
  the teacher leaves it unanswered, as an unreachable target.

The teacher solves the whole pose (``KinematicTeacher.solve_poses``: pytorch-kinematics' damped
pseudo-inverse from home, steps clamped to the joint limits) and accepts it within
``task.teacher.tolerance`` metres and ``rotation_tolerance`` radians by forward kinematics. The
metrics judge a model's decoded angles by where they put the hand: the mean and median position
error (mm) and orientation error (degrees) against the asked pose, besides G, the joint-angle error
and the unit error; the reference set is random answered points drawn uniformly in the box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import torch
from torch import Tensor

from ..config.constraints import Interval, setting
from ..config.settings import TaskSettings
from .capabilities import Covering, Differentiable, central_jacobian
from .domain import Ball, Domain, plain_coordinates
from .metrics import grid_scores
from .task import ArmTask, Examples, axis_names
from .teacher import KinematicTeacher, rotation_angle

__all__ = ["PoseTask", "PoseParams", "PoseTeacher", "rotation_matrix", "rotation_vector"]

# The names of a pose's coordinates: the flange position, then the rotation vector.
POSE_AXES = ("x", "y", "z", "r_x", "r_y", "r_z")


@dataclass
class PoseParams:
    """``task.params`` of the pose task."""

    # degrees: the radius of the ball of rotation vectors that is the task's domain (six coordinates)
    max_rotation_deg: float = setting(30.0, Interval(Real, 0, 180, closed="right"))


def rotation_matrix(rotvec: Tensor) -> Tensor:
    """(N, 3, 3) rotations exp([r]×) of rotation vectors r (N, 3), radians (Rodrigues' formula)."""
    r = rotvec.to(torch.float64)
    angle = r.norm(dim=1, keepdim=True)
    k = r / angle.clamp_min(1e-300)
    kx = torch.zeros(r.shape[0], 3, 3, dtype=r.dtype)
    kx[:, 0, 1], kx[:, 0, 2], kx[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    kx = kx - kx.transpose(1, 2)
    s, c = torch.sin(angle)[:, :, None], torch.cos(angle)[:, :, None]
    return torch.eye(3, dtype=r.dtype) + s * kx + (1 - c) * (kx @ kx)


def rotation_vector(rotation: Tensor) -> Tensor:
    """(N, 3) rotation vectors r of rotations (N, 3, 3), radians: the inverse of :func:`rotation_matrix` for
    angles below π (a half turn's axis is ill-defined: its rows come out inaccurate)."""
    m = rotation.to(torch.float64)
    cos = ((m.diagonal(dim1=1, dim2=2).sum(dim=1) - 1.0) / 2.0).clamp(-1.0, 1.0)
    angle = torch.acos(cos)
    twice_sin_axis = torch.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], dim=1)
    sin = torch.sin(angle)
    scale = torch.where(sin > 1e-8, angle / (2.0 * sin.clamp_min(1e-300)), 0.5 + angle**2 / 12.0)
    return twice_sin_axis * scale.unsqueeze(1)


class PoseTeacher:
    """Labels points (position, and a rotation vector about the nominal orientation) with an arm's joint angles."""

    def __init__(self, arm: KinematicTeacher, dims: int, max_rotation: float) -> None:
        if dims not in (3, 6):
            raise ValueError(
                f"a pose task has 3 coordinates (a position) or 6 (a position and a rotation vector), got {dims}"
            )
        self.arm = arm
        self.dims = dims
        self.max_rotation = float(max_rotation)
        self.joints = arm.joints
        self.chain = arm.chain  # the run's figures draw the arm's joint space
        self.home = arm.home
        # the nominal orientation: the flange's at home
        self.nominal = arm.forward_pose(arm.home[arm.index].unsqueeze(0))[0, :3, :3].to(torch.float64)

    @property
    def angle_low(self) -> Tensor:
        return self.arm.angle_low

    @property
    def angle_high(self) -> Tensor:
        return self.arm.angle_high

    def goals(self, points: Tensor) -> Tensor:
        """(N, 4, 4) flange poses asked by points (N, dims)."""
        points = points.to(torch.float64)
        goal = torch.eye(4, dtype=torch.float64).repeat(points.shape[0], 1, 1)
        goal[:, :3, 3] = points[:, :3]
        goal[:, :3, :3] = self.nominal
        if self.dims == 6:
            goal[:, :3, :3] = rotation_matrix(points[:, 3:]) @ self.nominal
        return goal

    def label(self, points: Tensor) -> tuple[Tensor, Tensor]:
        """Joint angles (N, joints), radians, and the (N,) answered mask of points (N, dims)."""
        points = torch.as_tensor(points).to(torch.float64)
        if points.ndim != 2 or points.shape[1] != self.dims:
            raise ValueError(f"points must have shape (N, {self.dims}), got {tuple(points.shape)}")
        n = points.shape[0]
        if n == 0:
            return torch.empty(0, len(self.joints), dtype=torch.float64), torch.empty(0, dtype=torch.bool)
        asked = torch.ones(n, dtype=torch.bool)
        if self.dims == 6:
            asked = points[:, 3:].norm(dim=1) <= self.max_rotation
        angles = torch.full((n, len(self.joints)), math.nan, dtype=torch.float64)
        reached = torch.zeros(n, dtype=torch.bool)
        if asked.any():
            got, ok = self.arm.solve_poses(self.goals(points[asked]))
            angles[asked], reached[asked] = got.to(torch.float64), ok
        return angles, reached

    def points_of(self, angles: Tensor) -> Tensor:
        """(N, dims) points of the poses that joint angles (N, joints) put the flange in: the position, and with six
        coordinates the rotation vector of the orientation's deviation from the nominal one."""
        pose = self.arm.forward_pose(angles.to(torch.float64)).to(torch.float64)
        if self.dims == 3:
            return pose[:, :3, 3]
        return torch.cat([pose[:, :3, 3], rotation_vector(pose[:, :3, :3] @ self.nominal.T)], dim=1)

    def pose_errors(self, angles: Tensor, points: Tensor) -> tuple[Tensor, Tensor]:
        """(N,) position error (metres) and (N,) orientation error (radians) of angles against the asked poses."""
        reached = self.arm.forward_pose(angles.to(torch.float64)).to(torch.float64)
        goal = self.goals(points)
        return (reached[:, :3, 3] - goal[:, :3, 3]).norm(dim=1), rotation_angle(reached[:, :3, :3], goal[:, :3, :3])


class PoseTask(ArmTask, Differentiable, Covering):
    """An arm's flange pose (3 coordinates: position; 6: position and orientation) to its joint angles.

    It moves (:class:`Movable`): a movement's example is the pose its angles put the flange in, by forward
    kinematics alone (with three coordinates the orientation is not the nominal one, so validation refuses
    movements there); its coordinates have a Jacobian in the angles (:class:`Differentiable`: a redundant arm's
    posture rule); it measures coverage by the position error (:class:`Covering`). A critic cannot search
    it: its trials' distances would mix metres and radians."""

    metric_names: tuple[str, ...] = (
        "G",
        "angle_error_deg",
        "position_error_mm",
        "position_error_median_mm",
        "orientation_error_deg",
        "orientation_error_median_deg",
        "error",
    )
    objective = "position_error_mm"
    Params = PoseParams

    @classmethod
    def teacher_of(cls, s: TaskSettings) -> PoseTeacher:
        arm = cls.arm_of(s)
        degrees = float(PoseParams(**s.params).max_rotation_deg)
        return PoseTeacher(arm, len(s.workspace_low), math.radians(degrees))

    def inside(self, positions: Tensor) -> Tensor:
        """(N,) bool: with six coordinates, the rotation vectors within ``task.params.max_rotation_deg``; with
        three, every position (the orientation is the nominal one)."""
        if self.teacher.dims != 6:
            return super().inside(positions)
        return Ball((3, 4, 5), self.teacher.max_rotation).holds(positions)

    @classmethod
    def domain_of(cls, s: TaskSettings) -> Domain:
        """The box, x, y, z in metres and r_x, r_y, r_z in radians, and with six coordinates the ball of
        rotation vectors no longer than ``task.params.max_rotation_deg`` (what ``inside`` states)."""
        dims = len(s.workspace_low)
        names = POSE_AXES if dims in (3, 6) else axis_names(dims)
        coordinates = plain_coordinates(names[:3], "m") + plain_coordinates(names[3:dims], "rad")
        degrees = float(PoseParams(**s.params).max_rotation_deg)
        balls = (Ball((3, 4, 5), math.radians(degrees)),) if dims == 6 else ()
        return Domain(s.workspace_low, s.workspace_high, coordinates, balls)

    @property
    def axis_names(self) -> tuple[str, ...]:
        """x, y, z and with six coordinates r_x, r_y, r_z (the rotation vector), as the figures label them."""
        return POSE_AXES[: self.dims] if self.dims in (3, 6) else super().axis_names

    @classmethod
    def movement_problem(cls, settings: TaskSettings) -> str | None:
        """With three coordinates the task holds the orientation at the nominal one, which a movement leaves free."""
        if len(settings.workspace_low) == 3:
            return (
                "a pose of three coordinates holds the hand at the nominal orientation, and a movement's orientation "
                "is free: its lessons would teach other poses; give the task six coordinates (task=pose6)"
            )
        return None

    @property
    def home_angles(self) -> Tensor:
        """The home posture's angles (joints,), radians: where movements start."""
        arm = self.teacher.arm
        return arm.home[arm.index]

    def move(self, angles: Tensor) -> tuple[Examples, Tensor]:
        """Move the arm to ``angles`` (N, joints), clamped to the joint limits, and read the flange's pose: the kept
        movements (those whose pose lies in the task's domain: the box and, with six coordinates, the ball of
        rotation vectors) as Examples and the (N,) kept mask. Forward kinematics only: no IK is solved."""
        completed, holds = self.teacher.arm.complete(angles.to(torch.float64))
        points = self.teacher.points_of(completed)
        eps = 1e-9
        inside = ((points >= self.low - eps) & (points <= self.high + eps)).all(dim=1) & self.inside(points)
        kept = holds & inside & torch.isfinite(points).all(dim=1)
        pos = points[kept].to(self.dtype)
        ang = completed[kept].to(self.dtype)
        return Examples(pos, ang, self.encode_positions(pos), self.encode_angles(ang)), kept

    def coordinate_jacobian(self, angles: Tensor) -> Tensor:
        """(N, dims, joints) float64: d(points)/d(angles) at ``angles`` (N, joints), by central differences of the
        forward kinematics (``PoseTeacher.points_of``; no limits applied)."""
        return central_jacobian(self.teacher.points_of, angles)

    def reach_errors_mm(self, outputs: Tensor, examples: Examples) -> Tensor:
        """(N,) distance, mm, from each example's position to where the decoded ``outputs`` put the flange."""
        position, _ = self.teacher.pose_errors(self.decode_angles(outputs), examples.positions)
        return position * 1000.0

    def metrics(self, outputs: Tensor, examples: Examples) -> dict[str, float]:
        """G, the joint-angle error (degrees), the mean and median position (mm) and orientation (degrees)
        errors of the decoded angles' pose against the asked one, and the unit error."""
        angles = self.decode_angles(outputs)
        out = grid_scores(self.output_code, outputs, angles, examples)
        out["angle_error_deg"] = float((angles - examples.angles).abs().mean() * 180.0 / math.pi)
        position, orientation = self.teacher.pose_errors(angles, examples.positions)
        out["position_error_mm"] = float(position.mean() * 1000.0)
        out["position_error_median_mm"] = float(position.median() * 1000.0)
        out["orientation_error_deg"] = float(orientation.mean() * 180.0 / math.pi)
        out["orientation_error_median_deg"] = float(orientation.median() * 180.0 / math.pi)
        return out
