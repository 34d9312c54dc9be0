"""What a task may offer beyond the ``Task`` protocol: capabilities, each a type the task inherits.

A capability is a part of the task's type, not a flag or an attribute the run looks for: validation asks
``issubclass(task_class, Movable)`` before anything runs and refuses a combination by name
(``selfteach.config.rules``), and the type checker proves that the parts that need one (a movement source,
the coverage metric, eq. 11's class balance) receive a task that has it.

- :class:`Movable`: the arm can be moved to joint angles and says where its hand went, by forward
  kinematics alone (the movement and critic lesson sources, METHOD.md §12).
- :class:`Searchable`: a movement's hand position can be read as a distance to a goal of the task's
  coordinates (the critic's search: its trials are positions, so the task's coordinates are a position).
- :class:`Differentiable`: a movable arm whose task coordinates have a Jacobian in its joint angles (the
  null-space pull of ``exploration.posture: home``, METHOD.md §14).
- :class:`Covering`: the distance (mm) from a target to where a model's answer puts the hand
  (``logging.coverage_mm``: the share of reference targets reached within it).
- :class:`Categorized`: every labelled example has a class (eq. 11's class-balanced reproductivity).

The built-in tasks: an arm (``IKTask``) offers all but categories; the pose (``PoseTask``) is movable,
differentiable and covering; the spirals are categorized; the ball offers none.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

import torch
from torch import Tensor

from .examples import Examples

__all__ = [
    "Movable",
    "Searchable",
    "Differentiable",
    "central_jacobian",
    "Covering",
    "Categorized",
    "CAPABILITIES",
    "capabilities_of",
]


class Movable(ABC):
    """An arm that moves: its home posture, joint limits and the movement to given angles."""

    dtype: torch.dtype

    @classmethod
    def movement_problem(cls, settings: Any) -> str | None:
        """What of the task's settings (``TaskSettings``) keeps its movements from teaching it, or None; validation
        names it before anything runs."""
        return None

    @property
    @abstractmethod
    def home_angles(self) -> Tensor:
        """The home posture's angles (labelled joints,), radians: where movements start."""

    @property
    @abstractmethod
    def joint_low(self) -> Tensor:
        """Lower limits (labelled joints,) of the joints a movement sets, radians."""

    @property
    @abstractmethod
    def joint_high(self) -> Tensor:
        """Upper limits (labelled joints,) of the joints a movement sets, radians."""

    @abstractmethod
    def move(self, angles: Tensor) -> tuple[Examples, Tensor]:
        """Move the arm to ``angles`` (N, labelled joints): the kept movements as Examples (the reached position
        in the task's coordinates, the angles that reached it) and the (N,) kept mask."""

    @abstractmethod
    def encode_positions(self, positions: Tensor) -> Tensor: ...

    @abstractmethod
    def encode_angles(self, angles: Tensor) -> Tensor: ...

    @abstractmethod
    def decode_angles(self, outputs: Tensor) -> Tensor: ...


class Searchable(Movable):
    """A movable arm whose task coordinates are the hand's position, so a trial's distance to a goal is read."""

    low: Tensor
    high: Tensor

    @abstractmethod
    def complete(self, angles: Tensor) -> tuple[Tensor, Tensor]:
        """A movement's angles (N, joints), float64: ``angles`` within the limits and the orientation rule
        applied, and (N,) whether the arm can hold them."""

    @abstractmethod
    def reach(self, angles: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        """The completed angles (N, joints), the reached positions (N, D), both float64, and (N,) whether the
        arm can hold them."""


class Differentiable(Movable):
    """A movable arm whose task coordinates have a Jacobian in its joint angles: which joint movements leave the
    hand's coordinates where they are (the null space a posture rule moves in, METHOD.md §14)."""

    @abstractmethod
    def coordinate_jacobian(self, angles: Tensor) -> Tensor:
        """(N, D, joints) float64: the derivative of the task coordinates that ``angles`` (N, joints) put the hand
        at, in those angles (the joint limits ignored)."""


def central_jacobian(coordinates: Callable[[Tensor], Tensor], angles: Tensor, step: float = 1e-6) -> Tensor:
    """(N, D, joints) float64: d coordinates(angles) / d angles at ``angles`` (N, joints), by central differences
    (all 2 x joints shifts in one batch); ``coordinates`` maps (M, joints) angles to (M, D) coordinates."""
    angles = torch.as_tensor(angles).to(torch.float64)
    n, joints = angles.shape
    shift = step * torch.eye(joints, dtype=torch.float64)
    shifted = torch.cat([angles.unsqueeze(1) + shift, angles.unsqueeze(1) - shift], dim=1).reshape(-1, joints)
    points = coordinates(shifted).to(torch.float64).reshape(n, 2, joints, -1)
    return ((points[:, 0] - points[:, 1]) / (2.0 * step)).transpose(1, 2)


class Covering(ABC):
    """A task that measures how far a model's answer puts the hand from each target."""

    @abstractmethod
    def reach_errors_mm(self, outputs: Tensor, examples: Examples) -> Tensor:
        """(N,) distance, mm, from each example's position to where the decoded ``outputs`` put the hand."""


class Categorized(ABC):
    """A task whose labelled examples each have a class (eq. 11)."""

    has_categories = True

    @abstractmethod
    def categories(self, examples: Examples) -> Tensor:
        """(N,) integer class of each labelled example."""


# Each capability's name in messages, and what it offers.
CAPABILITIES: dict[type, str] = {
    Movable: "movements (the arm moves to joint angles and reports where its hand went)",
    Searchable: "a critic's search (movements whose hand position is the task's coordinates)",
    Differentiable: "the Jacobian of the task coordinates in the joint angles (a posture rule's null space)",
    Covering: "coverage (the distance from a target to where a model's answer puts the hand)",
    Categorized: "categories (a class for every labelled example)",
}


def capabilities_of(task_cls: type) -> list[str]:
    """The names of the capabilities the task class offers."""
    return [cap.__name__ for cap in CAPABILITIES if issubclass(task_cls, cap)]
