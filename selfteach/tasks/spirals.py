"""The two-spirals problem (Lang & Witbrock 1988) as a self-teaching task with two categories.

Two interleaved spirals in the plane, one per class. Lang and Witbrock's 194 training points are
point i = 0..96 of each spiral: angle φ_i = iπ/16, radius r_i = 6.5 (104 − i)/104, the point
(r_i sin φ_i, r_i cos φ_i) of class 1 and its mirror image through the origin of class 0. The
teacher here answers for any point of the plane, not only those 194: its class is the class of the
nearer of the two continuous spiral curves (φ from 0 to 6π, r(φ) = 6.5 (104 − 16φ/π)/104), so the
plane is cut into two interleaved bands about one unit wide. Every query is answered (no target is
"unreachable"), and the labelled value is the class, 0 or 1, coded by one output unit.

The task is a :class:`~selfteach.tasks.task.GridTask`: inputs coded as for an arm (``task.input_code``
over the box's x and y, z fixed), the grid of all inputs, and as reference set a dense grid of
``reference_levels`` × ``reference_levels`` cell centres over the box (the ``offgrid/`` metrics).
Its categories are the classes, so ``creation.reproductivity: class_balanced`` (eq. 11) applies, and
its metrics add ``accuracy`` (the fraction classified right) to G (which for one 0/1 output is the
same fraction) and the unit error.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Integral, Real
from typing import Any

import torch
from torch import Tensor

from ..config.constraints import Interval, setting
from .capabilities import Categorized
from .metrics import grid_scores
from .task import Examples, FunctionTeacher, GridTask

__all__ = ["SpiralsTask", "SpiralsParams", "spiral_points", "spiral_class", "spirals_figure"]


@dataclass
class SpiralsParams:
    """``task.params`` of the two-spirals task."""

    radius: float = setting(6.5, Interval(Real, 0, None, closed="neither"))  # of the spirals' outer ends
    turns: float = setting(3.0, Interval(Real, 0, None, closed="neither"))  # of each spiral
    curve_points: int = setting(2000, Interval(Integral, 2, None))  # per spiral curve the teacher measures to
    reference_levels: int = setting(100, Interval(Integral, 1, None))  # cells per axis of the reference grid


def spiral_points(n: int = 97, radius: float = 6.5, turns: float = 3.0) -> tuple[Tensor, Tensor]:
    """Lang & Witbrock's training set generalised: n points per spiral, (2n, 2) float64 and (2n,) classes.

    With the defaults: their 194 points (φ_i = iπ/16, r_i = 6.5 (104 − i)/104, i = 0..96). Other
    ``turns`` keep the radii from ``radius`` down to 8/104 of it.
    """
    t = torch.arange(n, dtype=torch.float64) / max(n - 1, 1)  # 0 at the outer end, 1 at the inner one
    phi = t * (turns * 2.0 * math.pi)
    # The radius falls linearly from ``radius`` to 8/104 of it over the turns: 6.5 (104 - i)/104 for three.
    r = radius * (1.0 - t * 96.0 / 104.0)
    one = torch.stack([r * torch.sin(phi), r * torch.cos(phi)], dim=1)
    return torch.cat([one, -one]), torch.cat([torch.ones(n), torch.zeros(n)]).to(torch.long)


def spiral_class(
    points: Tensor,
    radius: float = 6.5,
    turns: float = 3.0,
    curve_points: int = 2000,
    curve: tuple[Tensor, Tensor] | None = None,
) -> Tensor:
    """(N,) class, 0 or 1, of points (N, 2+) in the plane: that of the nearer spiral curve.

    ``curve``: the curves' points and classes (``spiral_points(curve_points, radius, turns)``), when
    already at hand. Distances go in chunks of rows, so a large reference grid needs no N × 2·curve_points
    matrix at once."""
    points_of_curve, classes = curve if curve is not None else spiral_points(curve_points, radius, turns)
    xy = points[:, :2].to(torch.float64)
    nearest = [torch.cdist(part, points_of_curve).argmin(dim=1) for part in xy.split(4096)]
    return classes[torch.cat(nearest)] if nearest else classes[:0]


class SpiralsTask(GridTask, Categorized):
    """Two spirals: points (x, y) in a box to their class, 0 or 1; ``task.kind: spirals``."""

    metric_names = ("G", "accuracy", "error_rate", "error")
    objective = "error_rate"  # summary ``offgrid_error_rate``: 1 − accuracy on the dense reference grid
    has_categories = True
    num_categories = 2
    Params = SpiralsParams

    @classmethod
    def make_teacher(cls, params: Mapping[str, Any]) -> FunctionTeacher:
        p = SpiralsParams(**params)
        curve = spiral_points(int(p.curve_points), float(p.radius), float(p.turns))  # once per teacher

        def label(positions: Tensor) -> Tensor:
            return spiral_class(positions, curve=curve).to(torch.float64).unsqueeze(1)

        return FunctionTeacher(label, ["class"], [0.0], [1.0])

    def categories(self, examples: Examples) -> Tensor:
        return examples.values[:, 0].round().long()

    def metrics(self, outputs: Tensor, examples: Examples) -> dict[str, float]:
        """G, accuracy (decoded class == the teacher's) and the unit error."""
        values = self.decode_angles(outputs)
        out = grid_scores(self.output_code, outputs, values, examples)
        predicted = values[:, 0].to(torch.float64).clamp(0.0, 1.0).round()
        out["accuracy"] = float((predicted == examples.values[:, 0].to(torch.float64)).to(torch.float64).mean())
        out["error_rate"] = 1.0 - out["accuracy"]
        return out

    def reference_set(self, n: int, seed: int) -> Examples:
        """A dense grid: the centres of ``reference_levels``² equal cells of the box (``n`` is not used)."""
        k = int(SpiralsParams(**self.params).reference_levels)
        axes = [torch.linspace(float(self.low[a]), float(self.high[a]), k + 1, dtype=torch.float64) for a in self.axes]
        centres = [(e[1:] + e[:-1]) / 2 for e in axes]
        mesh = torch.stack(torch.meshgrid(*centres, indexing="ij"), dim=-1).reshape(-1, len(self.axes))
        examples, _ = self.label(self.positions_of(mesh))
        return examples

    def figures(self, network, train_positions: Tensor, train_generation: Tensor, title: str = "") -> dict:
        return {"fig_spirals": spirals_figure(self, network, train_positions, train_generation, title)}


@torch.no_grad()
def spirals_figure(task: SpiralsTask, network, train_positions, train_generation, title: str = ""):
    """Three panels: the teacher's classes, the network's classes on the reference grid, and the
    training examples by class and by the selection step that added them."""
    import numpy as np

    from ..figures import GENERATION_CMAP, new_figure

    ref = task.offgrid
    k = int(round(math.sqrt(len(ref)))) if len(ref) else 0
    fig = new_figure(15, 5)
    axes = fig.subplots(1, 3)
    extent = [float(task.low[0]), float(task.high[0]), float(task.low[1]), float(task.high[1])]
    truth = ref.values[:, 0].numpy()
    guess = (
        task.decode_angles(network(ref.inputs))[:, 0].clamp(0, 1).round().numpy()
        if network is not None
        else np.full_like(truth, np.nan)
    )
    accuracy = float(np.mean(guess == truth)) if len(truth) else math.nan
    for ax, values, name in (
        (axes[0], truth, "teacher: class of the nearer spiral"),
        (axes[1], guess, f"network: accuracy {accuracy:.3f} on {len(truth)} cells"),
    ):
        if k * k == len(values) and k:
            ax.imshow(
                values.reshape(k, k).T,
                origin="lower",
                extent=extent,
                cmap="coolwarm",
                vmin=0,
                vmax=1,
                alpha=0.8,
                interpolation="nearest",
            )
        ax.set_title(name, fontsize=10)
    pos = np.asarray(train_positions, dtype=float).reshape(-1, 3)
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    p = SpiralsParams(**task.params)
    cls = spiral_class(torch.as_tensor(pos), p.radius, p.turns, p.curve_points).numpy() if len(pos) else np.zeros(0)
    a = axes[2]
    if k * k == len(truth) and k:
        a.imshow(truth.reshape(k, k).T, origin="lower", extent=extent, cmap="coolwarm", vmin=0, vmax=1, alpha=0.15)
    for c, marker in ((1, "o"), (0, "s")):
        m = cls == c
        sc = a.scatter(
            pos[m, 0],
            pos[m, 1],
            c=gen[m],
            cmap=GENERATION_CMAP,
            s=22,
            marker=marker,
            vmin=float(gen.min()) if len(gen) else 0,
            vmax=float(gen.max()) if len(gen) else 1,
            edgecolors="black",
            linewidths=0.3,
            label=f"class {c}",
        )
    if len(pos):
        fig.colorbar(sc, ax=a, label="selection step that added it")
        a.legend(loc="upper right", fontsize=8)
    a.set_title(f"{len(pos)} training examples (circle: class 1, square: class 0)", fontsize=10)
    for ax in axes:
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    fig.suptitle(f"{title + ': ' if title else ''}two spirals")
    return fig
