"""A task's input domain from its settings alone: the box, and the part of it the task states (a ball of rotations).

What a trained model checks its inputs against (``selfteach.run.model_io.TrainedModel``) without building the
task (its teacher, its grid): ``GridTask.domain_of(settings)``. Each coordinate has a name and a unit, so an
error can say which coordinate of which row is out, and by how much, in the unit a user reads (a rotation
in degrees, though it is given in radians).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import torch
from torch import Tensor

__all__ = ["Coordinate", "Ball", "Domain", "plain_coordinates"]

# How far past the box a coordinate may lie and still count as inside (rounding of a value written to a file).
BOX_SLACK = 1e-9


@dataclass(frozen=True)
class Coordinate:
    """One coordinate of a task's positions: its name (``x``, ``r_x``) and the unit it is given in.

    ``unit`` is ``"m"`` (metres), ``"rad"`` (radians: shown in degrees) or ``""`` (a plain number).
    """

    name: str
    unit: str = ""

    def show(self, value: float) -> str:
        """The value as a user reads it: ``0.36 m``, ``28.9°`` (from radians), ``6.5``."""
        if self.unit == "rad":
            return f"{math.degrees(value):.4g}°"
        return f"{value:.4g} {self.unit}" if self.unit else f"{value:.4g}"

    @property
    def given_in(self) -> str:
        return {"m": "metres", "rad": "radians"}.get(self.unit, "")


def plain_coordinates(names: Sequence[str], unit: str = "") -> tuple[Coordinate, ...]:
    return tuple(Coordinate(n, unit) for n in names)


@dataclass(frozen=True)
class Ball:
    """The points whose coordinates ``axes`` lie within ``radius`` (Euclidean norm) of the origin: a
    pose task's rotation vectors no longer than its largest rotation."""

    axes: tuple[int, ...]
    radius: float

    def holds(self, positions: Tensor) -> Tensor:
        """(N,) bool, in float64 (as the task itself decides it)."""
        return positions[:, list(self.axes)].to(torch.float64).norm(dim=1) <= self.radius


class Domain:
    """A task's input domain: the workspace box ``low``..``high`` and, within it, every ``ball``."""

    def __init__(
        self,
        low: Sequence[float],
        high: Sequence[float],
        coordinates: Sequence[Coordinate],
        balls: Sequence[Ball] = (),
    ) -> None:
        if not len(low) == len(high) == len(coordinates):
            raise ValueError(
                f"a domain needs one low, high and coordinate per axis, got {len(low)}, {len(high)}, {len(coordinates)}"
            )
        self.low = torch.tensor([float(v) for v in low], dtype=torch.float64)
        self.high = torch.tensor([float(v) for v in high], dtype=torch.float64)
        self.coordinates = tuple(coordinates)
        self.balls = tuple(balls)

    @property
    def dims(self) -> int:
        return len(self.coordinates)

    def layout(self) -> str:
        """The columns a position holds, with their units: ``x, y, z in metres, r_x, r_y, r_z in radians``."""
        parts: list[tuple[list[str], str]] = []
        for c in self.coordinates:
            if parts and parts[-1][1] == c.given_in:
                parts[-1][0].append(c.name)
            else:
                parts.append(([c.name], c.given_in))
        return ", ".join(", ".join(names) + (f" in {unit}" if unit else "") for names, unit in parts)

    def in_box(self, positions: Tensor) -> Tensor:
        """(N,) bool, compared in float32 (a box written as 0.36 holds the float32 0.36 a user passes)."""
        p, low, high = positions.to(torch.float32), self.low.to(torch.float32), self.high.to(torch.float32)
        return ((p >= low - BOX_SLACK) & (p <= high + BOX_SLACK)).all(dim=1)

    def inside(self, positions: Tensor) -> Tensor:
        """(N,) bool: in the box and in every ball; a row holding NaN or an infinity is not inside."""
        out = self.in_box(positions)
        for ball in self.balls:
            out &= ball.holds(positions)
        return out

    def clamp(self, positions: Tensor) -> Tensor:
        """The nearest point of the box, each ball's coordinates then shortened to its radius where longer."""
        p = torch.minimum(torch.maximum(positions, self.low.to(positions.dtype)), self.high.to(positions.dtype))
        for ball in self.balls:
            axes = list(ball.axes)
            norm = p[:, axes].to(torch.float64).norm(dim=1, keepdim=True)
            shrink = torch.where(norm > ball.radius, ball.radius / norm.clamp_min(1e-300), torch.ones_like(norm))
            p[:, axes] = (p[:, axes].to(torch.float64) * shrink).to(p.dtype)
        return p

    def describe(self) -> str:
        """The domain in words: ``the workspace box and |(r_x, r_y, r_z)| <= 30°``."""
        return "the workspace box" + "".join(f" and {self._norm_name(b)} <= {self._show_radius(b)}" for b in self.balls)

    def why_outside(self, position: Tensor) -> str:
        """What puts one position (D,) outside: each coordinate out of the box and each ball it leaves."""
        p = position.to(torch.float64)
        out = []
        p32, low32, high32 = position.to(torch.float32), self.low.to(torch.float32), self.high.to(torch.float32)
        for i, (c, v, lo, hi) in enumerate(zip(self.coordinates, p.tolist(), self.low.tolist(), self.high.tolist())):
            if bool(p32[i] < low32[i] - BOX_SLACK):
                out.append(f"{c.name} = {c.show(v)} is below the box's {c.show(lo)}")
            elif bool(p32[i] > high32[i] + BOX_SLACK):
                out.append(f"{c.name} = {c.show(v)} is above the box's {c.show(hi)}")
        for ball in self.balls:
            if not bool(ball.holds(p.unsqueeze(0))[0]):
                coords = [self.coordinates[i] for i in ball.axes]
                norm = float(p[list(ball.axes)].norm())
                parts = ", ".join(f"{c.name} = {c.show(float(p[i]))}" for c, i in zip(coords, ball.axes))
                out.append(
                    f"{self._norm_name(ball)} = {coords[0].show(norm)} is longer than {self._show_radius(ball)} ({parts})"
                )
        bad = [c.name for c, v in zip(self.coordinates, p.tolist()) if not math.isfinite(v)]
        if bad:
            out = [f"{', '.join(bad)} not finite"]
        return ", ".join(out) or "inside"

    def _norm_name(self, ball: Ball) -> str:
        return "|(" + ", ".join(self.coordinates[i].name for i in ball.axes) + ")|"

    def _show_radius(self, ball: Ball) -> str:
        return self.coordinates[ball.axes[0]].show(ball.radius)
