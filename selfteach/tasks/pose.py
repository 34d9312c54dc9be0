"""A six-joint arm's pose as a task: the hand's position, and with six inputs its orientation too.

``task.kind: pose`` on an arm of six joints (``urdf/ur5.urdf``). The box's coordinates say what is
asked of the arm:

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
from .metrics import grid_scores
from .task import Examples, IKTask
from .teacher import KinematicTeacher, rotation_angle

__all__ = ["PoseTask", "PoseParams", "PoseTeacher", "rotation_matrix"]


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
        """Joint angles (N, 6), radians, and the (N,) answered mask of points (N, dims)."""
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

    def pose_errors(self, angles: Tensor, points: Tensor) -> tuple[Tensor, Tensor]:
        """(N,) position error (metres) and (N,) orientation error (radians) of angles against the asked poses."""
        reached = self.arm.forward_pose(angles.to(torch.float64)).to(torch.float64)
        goal = self.goals(points)
        return (reached[:, :3, 3] - goal[:, :3, 3]).norm(dim=1), rotation_angle(reached[:, :3, :3], goal[:, :3, :3])


class PoseTask(IKTask):
    """A six-joint arm's flange pose (3 coordinates: position; 6: position and orientation) to its angles."""

    metric_names = (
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
        arm = super().teacher_of(s)
        degrees = float(PoseParams(**s.params).max_rotation_deg)
        return PoseTeacher(arm, len(s.workspace_low), math.radians(degrees))

    def inside(self, positions: Tensor) -> Tensor:
        """(N,) bool: with six coordinates, the rotation vectors within ``task.params.max_rotation_deg``; with
        three, every position (the orientation is the nominal one)."""
        if self.teacher.dims != 6:
            return super().inside(positions)
        return positions[:, 3:].to(torch.float64).norm(dim=1) <= self.teacher.max_rotation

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
