"""A smooth function on a ball of D coordinates: a task of any number of inputs with a closed-form teacher.

The teacher answers a point x of the box only inside the ball |x| <= ``radius`` (a reachability rule
as an arm's work space is one; outside it the query is unanswered, as an unreachable target is) with
two values, both smooth and both known in closed form:

    wave = mean_i sin(π x_i / 2)            in [-1, 1]
    bowl = |x|² / radius²                   in [0, 1]

The box's coordinates are ``task.workspace_low/high``, as many as they list (``task=ball5``: five
in [-1, 1]). With five or more coordinates no grid of all inputs can be listed at useful resolution
(32 levels each: 32⁵ = 33 million points), so ``task.grid: false`` reads G on the reference set.
It is the small task on which the D-dimensional paths of the loop are tested (``tests/tasks/test_dims.py``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Real
from typing import Any

import torch
from torch import Tensor

from ..config.constraints import Interval, setting
from .task import FunctionTeacher, GridTask

__all__ = ["BallTask", "BallParams", "ball_values"]


@dataclass
class BallParams:
    """``task.params`` of the ball task."""

    radius: float = setting(1.2, Interval(Real, 0, None, closed="neither"))  # of the ball the teacher answers in


def ball_values(points: Tensor, radius: float) -> Tensor:
    """(N, 2) float64: wave and bowl of points (N, D), NaN in the rows outside the ball |x| <= radius."""
    x = points.to(torch.float64)
    wave = torch.sin(x * (math.pi / 2.0)).mean(dim=1)
    bowl = (x**2).sum(dim=1) / radius**2
    values = torch.stack([wave, bowl], dim=1)
    return torch.where((bowl <= 1.0).unsqueeze(1), values, torch.full_like(values, math.nan))


class BallTask(GridTask):
    """A smooth function of D inputs on a ball: ``task.kind: ball``."""

    Params = BallParams

    @classmethod
    def make_teacher(cls, params: Mapping[str, Any]) -> FunctionTeacher:
        radius = float(BallParams(**params).radius)
        return FunctionTeacher(lambda x: ball_values(x, radius), ["wave", "bowl"], [-1.0, 0.0], [1.0, 1.0])
