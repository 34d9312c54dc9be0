"""The paper's figures 8-10 and a method comparison, drawn from a run's own records (matplotlib, Agg).

Every function returns a ``matplotlib.figure.Figure`` built on an Agg canvas (no pyplot, no global
backend switch), from plain arrays or metric histories, so a figure can be made from a finished run
directory as well as from a live learner:

- :func:`growth_figure` (Figure 8): h, T and G against the selection step s and against |D|.
- :func:`workspace_figure` (Figure 9): the training points in the work space, shaded by the
  selection step that added them, over the reachable and unreachable grid, with the robot's base.
- :func:`joint_space_figure` (Figure 10): the six pairwise projections of the four joint angles.
- :func:`comparison_figure`: G and position error against examples labelled and against T, per
  method, mean and spread over seeds; :func:`learning_curve_figure`: the task's off-grid metric
  against examples labelled and against teacher queries. Both draw each method in the style
  :func:`method_styles` gives it: a colour per family, a line style per learner, a marker for the
  box pool. :func:`error_time_figure`: the off-grid metric against the run's wall seconds (speed
  at equal accuracy), a panel per group of methods.
"""

from __future__ import annotations

import io
import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle
from matplotlib.ticker import FuncFormatter

__all__ = [
    "new_figure",
    "GENERATION_CMAP",
    "growth_figure",
    "workspace_figure",
    "projection_figure",
    "axis_pairs",
    "joint_space_figure",
    "comparison_figure",
    "learning_curve_figure",
    "error_time_figure",
    "method_styles",
    "FAMILY_COLOURS",
    "LEARNER_LINES",
    "POOL_MARKERS",
    "curve_on_grid",
    "run_figures",
    "save_figures",
    "figure_png",
    "figure_to_rgb",
    "COMPARISON_AXES",
]

GENERATION_CMAP = "viridis"
# (x key, x label, log x) of the comparison figure's columns and (y key, y label, log y) of its rows.
COMPARISON_AXES = {
    "x": [
        ("search/labelled", "examples labelled by the teacher", False),
        ("net/weight_updates", "weight modifications T", True),
    ],
    "y": [
        ("grid/G", "generalization G (grid)", False),
        ("grid/position_error_mm", "mean position error on the grid (mm)", True),
        # drawn where the histories have it (selfteach.analysis.runs.add_coverage)
        ("train/coverage", "reachable grid within one step of D", False),
    ],
}


def new_figure(width: float, height: float) -> Figure:
    """An empty figure of ``width`` x ``height`` inches on the Agg canvas (no display needed)."""
    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def figure_png(fig: Figure) -> bytes:
    """The figure as a PNG file's bytes (for writing atomically)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def figure_to_rgb(fig: Figure, redraw: bool = True) -> np.ndarray:
    """The figure as an (H, W, 3) uint8 array, for TensorBoard.

    ``redraw=False`` reads what the Agg canvas drew last (after ``fig.savefig``: the PNG's pixels)
    instead of drawing the figure again; a figure not drawn yet on an Agg canvas is drawn.
    """
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    drawn = getattr(canvas, "renderer", None)
    width, height = (int(round(v)) for v in fig.bbox.size)
    if redraw or drawn is None or (drawn.width, drawn.height) != (width, height):
        canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def _column(history: Sequence[Mapping], key: str) -> np.ndarray:
    return np.array([np.nan if r.get(key) is None else float(r[key]) for r in history], dtype=float)


# --------------------------------------------------------------------------------------- Figure 8
def growth_figure(history: Sequence[Mapping], title: str = "") -> Figure:
    """Figure 8: hidden units h, weight modifications T and generalization G against s and |D|.

    ``history`` is a run's metrics, one record per selection step (metrics.jsonl). |D| is the
    training-set size the step trained on; vertical ticks mark the development stages (steps in
    which h grew).
    """
    if not history:
        raise ValueError("growth_figure needs at least one step of history")
    s = _column(history, "step")
    size = _column(history, "train/size")
    h = _column(history, "net/hidden")
    T = _column(history, "net/weight_updates")
    G = _column(history, "grid/G")
    G_off = _column(history, "offgrid/G")
    grew = np.flatnonzero(np.diff(h, prepend=h[0]) > 0)
    fig = new_figure(13, 7)
    axes = fig.subplots(2, 3, sharex="row")
    for row, (x, xlabel) in enumerate(((s, "selection step s"), (size, "training-set size |D|"))):
        a_h, a_t, a_g = axes[row]
        # |D| never changes in passive learning: its column of points needs markers to be seen.
        mark = {"marker": "o", "ms": 3} if np.nanmax(x) == np.nanmin(x) else {}
        a_h.step(x, h, where="post", color="tab:blue", lw=2, **mark)
        a_h.plot(x[grew], h[grew], "o", color="tab:blue", ms=4, label=f"{len(grew)} development stages")
        a_h.set_ylabel("hidden units h")
        a_h.legend(loc="upper left", fontsize=9)
        a_t.plot(x, T, color="tab:red", lw=2, **mark)
        if np.nanmax(T) > 0:
            a_t.set_yscale("log")
        a_t.set_ylabel("weight modifications T")
        a_g.plot(x, G, color="tab:green", lw=2, label="grid", **mark)
        a_g.plot(x, G_off, color="tab:green", lw=1, ls="--", label="off-grid targets")
        a_g.set_ylim(0, 1)
        a_g.set_ylabel("generalization G")
        a_g.legend(loc="lower right", fontsize=9)
        for a in (a_h, a_t, a_g):
            a.set_xlabel(xlabel)
            a.grid(alpha=0.3)
    last = history[-1]
    fig.suptitle(
        f"{title + ': ' if title else ''}growth, cost and generalization "
        f"(final h={int(h[-1])}, |D|={int(size[-1] + last.get('train/added', 0))}, "
        f"T={T[-1]:.3g}, G={G[-1]:.3f})"
    )
    return fig


# --------------------------------------------------------------------------------------- Figure 9
def _generation_scatter(ax, x: np.ndarray, y: np.ndarray, generation: np.ndarray, norm: Normalize):
    # Earliest on top: where a projection hides several points, the colour says when the region was
    # first reached.
    order = np.argsort(-generation, kind="stable")
    return ax.scatter(
        x[order],
        y[order],
        c=generation[order],
        cmap=GENERATION_CMAP,
        norm=norm,
        s=28,
        edgecolors="black",
        linewidths=0.3,
        zorder=3,
    )


def workspace_figure(
    train_positions, train_generation, grid_positions, grid_reachable, arm_points=None, title: str = ""
) -> Figure:
    """Figure 9: the training points in the work space, shaded by the selection step that added them.

    Two views: the xy-plane from above and the vertical radius-height plane (r = √(x² + y²)).
    Grid points the teacher can reach are grey dots, unreachable ones red crosses (in the top view a
    column of the grid is red when no height in it is reachable). The robot's base sits at the origin;
    ``arm_points`` (K, 3), the arm's joint positions in some pose, draw the arm in the side view.
    A planar work space (every grid point and arm point at one height: a planar arm) has no side
    view: the top view alone, with the arm drawn in it.
    """
    pos = np.asarray(train_positions, dtype=float).reshape(-1, 3)
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    grid = np.asarray(grid_positions, dtype=float).reshape(-1, 3)
    ok = np.asarray(grid_reachable, dtype=bool).reshape(-1)
    if pos.shape[0] != gen.shape[0]:
        raise ValueError(f"{pos.shape[0]} training positions but {gen.shape[0]} generations")
    if grid.shape[0] != ok.shape[0]:
        raise ValueError(f"{grid.shape[0]} grid points but {ok.shape[0]} reachable flags")
    norm = Normalize(vmin=0, vmax=max(float(gen.max()) if gen.size else 1.0, 1.0))
    arm = None if arm_points is None else np.asarray(arm_points, dtype=float).reshape(-1, 3)
    heights = np.concatenate([grid[:, 2], pos[:, 2]] + ([] if arm is None else [arm[:, 2]]))
    planar = bool(np.ptp(heights) < 1e-9) if heights.size else False
    if planar:
        fig = new_figure(7.5, 6.2)
        top = fig.subplots(1, 1)
    else:
        fig = new_figure(13, 5.8)
        top, side = fig.subplots(1, 2, width_ratios=[1, 1.15])

    # Top view: a grid column (x, y) is reachable if some height in it is.
    xy = np.round(grid[:, :2], 9)
    columns, inverse = np.unique(xy, axis=0, return_inverse=True)
    col_ok = np.zeros(len(columns), dtype=bool)
    np.logical_or.at(col_ok, inverse.reshape(-1), ok)
    top.scatter(
        columns[col_ok, 0],
        columns[col_ok, 1],
        s=10,
        c="0.75",
        marker="o",
        zorder=1,
        label="grid, reachable" if planar else "grid, reachable at some height",
    )
    top.scatter(
        columns[~col_ok, 0],
        columns[~col_ok, 1],
        s=18,
        c="tab:red",
        marker="x",
        alpha=0.5,
        zorder=1,
        label="grid, unreachable",
    )
    top.add_patch(Circle((0, 0), 0.045, color="0.3", zorder=2))
    top.annotate("base", (0, 0), xytext=(0.0, -0.075), ha="center", fontsize=9)
    sc = _generation_scatter(top, pos[:, 0], pos[:, 1], gen, norm)
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_title("work space from above (xy-plane)")
    top.set_aspect("equal")
    top.set_xlim(min(-0.08, grid[:, 0].min() - 0.03), grid[:, 0].max() + 0.03)
    if planar:
        if arm is not None:
            top.plot(arm[:, 0], arm[:, 1], "-o", color="0.3", lw=3, ms=5, zorder=2, label="arm (home pose)")
        top.set_title("work space (the arm's plane)")
        top.legend(loc="upper left", fontsize=8, framealpha=0.9)
        cbar = fig.colorbar(sc, ax=[top], shrink=0.85, pad=0.01)
        cbar.set_label("selection step s that added the example")
        fig.suptitle(f"{title + ': ' if title else ''}{pos.shape[0]} training examples in the work space")
        return fig

    # Side view: radius against height.
    r_grid = np.hypot(grid[:, 0], grid[:, 1])
    side.scatter(r_grid[ok], grid[ok, 2], s=8, c="0.75", zorder=1, label="grid, reachable")
    side.scatter(
        r_grid[~ok], grid[~ok, 2], s=14, c="tab:red", marker="x", alpha=0.5, zorder=1, label="grid, unreachable"
    )
    if arm_points is not None:
        arm = np.asarray(arm_points, dtype=float).reshape(-1, 3)
        r_arm = np.hypot(arm[:, 0], arm[:, 1])
        # The base column reaches up to the last joint on the vertical axis (the shoulder).
        on_axis = np.flatnonzero(r_arm < 1e-6)
        base_top = max(float(arm[on_axis[-1], 2]) if on_axis.size else 0.0, 0.02)
        side.add_patch(Rectangle((-0.025, 0.0), 0.05, base_top, color="0.55", zorder=2))
        side.plot(r_arm, arm[:, 2], "-o", color="0.3", lw=3, ms=5, zorder=2, label="arm (home pose)")
    else:
        side.add_patch(Rectangle((-0.025, 0.0), 0.05, 0.02, color="0.55", zorder=2))
    side.annotate("base", (0, 0), xytext=(0.0, -0.04), ha="center", va="top", fontsize=9)
    _generation_scatter(side, np.hypot(pos[:, 0], pos[:, 1]), pos[:, 2], gen, norm)
    side.set_xlabel("radius r = √(x² + y²) (m)")
    side.set_ylabel("height z (m)")
    side.set_title("vertical plane (radius-height)")
    side.set_aspect("equal")
    side.set_xlim(-0.08, max(r_grid.max(), 0.1) + 0.03)
    z_top = float(grid[:, 2].max())
    if arm_points is not None:
        z_top = max(z_top, float(np.asarray(arm_points, dtype=float).reshape(-1, 3)[:, 2].max()))
    side.set_ylim(min(float(grid[:, 2].min()), 0.0) - 0.08, z_top + 0.1)  # room for the legend on top
    side.legend(loc="upper right", fontsize=8, framealpha=0.9, ncol=3)
    cbar = fig.colorbar(sc, ax=[top, side], shrink=0.85, pad=0.01)
    cbar.set_label("selection step s that added the example")
    fig.suptitle(f"{title + ': ' if title else ''}{pos.shape[0]} training examples in the work space")
    return fig


# -------------------------------------------------------------------------------------- Figure 10
def joint_space_figure(
    train_angles,
    train_generation,
    joint_names: Sequence[str],
    angle_low=None,
    angle_high=None,
    background_angles=None,
    title: str = "",
) -> Figure:
    """Figure 10: the pairwise projections of the joint angles of the training set, by generation.

    Angles are radians and drawn in degrees; with four joints there are six panels. Where given,
    ``background_angles`` (the labels of every reachable grid point) are drawn in grey, to show
    which angle combinations exist at all; ``angle_low``/``angle_high`` set the axes to the limits.
    """
    ang = np.degrees(np.asarray(train_angles, dtype=float))
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    if ang.ndim != 2 or ang.shape[1] != len(joint_names):
        raise ValueError(f"angles of shape {ang.shape} for {len(joint_names)} joints {list(joint_names)}")
    if ang.shape[0] != gen.shape[0]:
        raise ValueError(f"{ang.shape[0]} training angles but {gen.shape[0]} generations")
    pairs = list(itertools.combinations(range(len(joint_names)), 2))
    if not pairs:
        raise ValueError("joint_space_figure needs at least two joints")
    cols = min(3, len(pairs))
    rows = math.ceil(len(pairs) / cols)
    norm = Normalize(vmin=0, vmax=max(float(gen.max()) if gen.size else 1.0, 1.0))
    fig = new_figure(4.3 * cols + 1.2, 3.9 * rows)
    axes = np.atleast_1d(fig.subplots(rows, cols)).reshape(-1)
    back = None if background_angles is None else np.degrees(np.asarray(background_angles, dtype=float))
    low = None if angle_low is None else np.degrees(np.asarray(angle_low, dtype=float))
    high = None if angle_high is None else np.degrees(np.asarray(angle_high, dtype=float))
    sc = None
    for ax, (i, j) in zip(axes, pairs):
        if back is not None:
            ax.scatter(back[:, i], back[:, j], s=6, c="0.8", zorder=1)
        sc = _generation_scatter(ax, ang[:, i], ang[:, j], gen, norm)
        ax.set_xlabel(f"θ{i + 1} {joint_names[i]} (°)")
        ax.set_ylabel(f"θ{j + 1} {joint_names[j]} (°)")
        if low is not None and high is not None:
            pad_i, pad_j = 0.03 * (high[i] - low[i]), 0.03 * (high[j] - low[j])
            ax.set_xlim(low[i] - pad_i, high[i] + pad_i)
            ax.set_ylim(low[j] - pad_j, high[j] + pad_j)
        ax.grid(alpha=0.3)
    for ax in axes[len(pairs) :]:
        ax.set_visible(False)
    if sc is None:  # (pairs is not empty: checked above)
        raise ValueError("joint_space_figure needs at least two joints")
    cbar = fig.colorbar(sc, ax=list(axes[: len(pairs)]), shrink=0.85, pad=0.01)
    cbar.set_label("selection step s that added the example")
    what = "grey: the labels of every reachable grid point" if back is not None else ""
    fig.suptitle(
        f"{title + ': ' if title else ''}joint angles of the {ang.shape[0]} training examples"
        f"{' (' + what + ')' if what else ''}"
    )
    return fig


# ------------------------------------------------------------------------------------- comparison
def curve_on_grid(x: np.ndarray, y: np.ndarray, grid: np.ndarray, hold_last: bool = False) -> np.ndarray:
    """The value a run had at each budget in ``grid``: y of its last record with x <= budget (NaN before
    its first record and, unless ``hold_last``, past its last one, so a run cut off by its budget does not
    stretch to budgets it never spent; a run that stopped because it reached its target holds its value)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    out = np.full(len(grid), np.nan)
    if x.size == 0:
        return out
    order = np.argsort(x, kind="stable")
    x, y = x[order], y[order]
    idx = np.searchsorted(x, grid, side="right") - 1
    inside = (idx >= 0) & ((grid <= x[-1]) | hold_last)
    out[inside] = y[idx[inside]]
    return out


def _budget_grid(xs: list[np.ndarray], log: bool, points: int = 200) -> np.ndarray:
    lo = min(float(np.nanmin(x[x > 0] if log else x)) for x in xs)
    hi = max(float(np.nanmax(x)) for x in xs)
    if log:
        return np.geomspace(max(lo, 1.0), max(hi, lo * 1.0001, 1.0001), points)
    return np.linspace(lo, max(hi, lo + 1.0), points)


# Every method tellable apart: a colour per family (its shades for the methods of one family that share
# a learner and a pool), a line style per learner, a marker on the line of a method that picks from the
# box's whole grid (an unreachable pick costs a query).
FAMILY_COLOURS = {
    "self-teaching": "Blues",
    "pool": "Oranges",
    "peers": "Greens",
    "gp": "Purples",
    "passive": "Greys",
    "movement": "RdPu",  # lessons from the arm's own movements, no teacher (METHOD.md §12)
    "other": "Reds",
}
LEARNER_LINES = {"single": "-", "ensemble": "--", "sgd": "-."}
POOL_MARKERS = {"reachable": "", "box": "x"}


def method_styles(kinds: Mapping[str, Mapping[str, str]]) -> dict[str, dict]:
    """Per method, the keyword arguments of its line (``color``, ``linestyle``, ``marker``), from its kind:
    ``family`` (a key of :data:`FAMILY_COLOURS`), ``learner`` (:data:`LEARNER_LINES`) and ``pool``
    (:data:`POOL_MARKERS`). Methods of one family with the same learner and pool get shades of its colour
    from dark to light, in the order given; no two methods get the same style."""
    from matplotlib import colormaps

    def kind(name: str) -> tuple[str, str, str]:
        k = kinds[name]
        family = k.get("family", "other")
        return (
            family if family in FAMILY_COLOURS else "other",
            k.get("learner", "single"),
            k.get("pool", "reachable"),
        )

    groups: dict[tuple[str, str, str], list[str]] = {}
    for name in kinds:
        groups.setdefault(kind(name), []).append(name)
    styles = {}
    for (family, learner, pool), names in groups.items():
        cmap = colormaps[FAMILY_COLOURS[family]]
        for i, name in enumerate(names):
            shade = 0.9 - 0.5 * i / (len(names) - 1) if len(names) > 1 else 0.8
            styles[name] = {
                "color": cmap(shade),
                "linestyle": LEARNER_LINES.get(learner, ":"),
                "marker": POOL_MARKERS.get(pool, "+"),
            }
    return styles


def _styles(names: Sequence[str], styles: Mapping[str, dict] | None) -> dict[str, dict]:
    """The given styles, or a colour of matplotlib's cycle per method where none were given."""
    if styles is not None:
        return {m: styles[m] for m in names}
    return {m: {"color": f"C{i}", "linestyle": "-", "marker": ""} for i, m in enumerate(names)}


def _line(style: Mapping) -> dict:
    """A style as plot()'s arguments: its marker every tenth of the line, so the line stays readable."""
    return {**style, "markevery": 0.1, "markersize": 6} if style.get("marker") else dict(style)


def comparison_figure(
    runs: Mapping[str, Sequence[Sequence[Mapping]]],
    title: str = "",
    thresholds: Mapping[str, Sequence[float]] | None = None,
    styles: Mapping[str, dict] | None = None,
) -> Figure:
    """G and mean position error against examples labelled and against T, for every method.

    ``runs`` maps a method's name to its runs' histories (one per seed); ``styles`` its line's style
    (:func:`method_styles`; default: a colour each). Each curve is the mean over seeds of what a run
    had reached at that budget, with a band from the lowest to the highest seed; a run that stopped at
    its target G keeps its last value, one cut off by a budget drops out, and the curve ends where fewer
    than half the seeds are left.
    A method whose label count never changes (passive learning and selection from a labelled pool:
    the whole grid is labelled up front) is a vertical line at that count, from its first to its last
    value, with the last one marked ± its std over seeds. ``thresholds`` (y key -> values) draws
    dotted reference lines (the levels the report's tables ask about).
    """
    if not runs:
        raise ValueError("comparison_figure needs at least one method")
    rows_y = [
        y for y in COMPARISON_AXES["y"] if any(h and y[0] in h[-1] for histories in runs.values() for h in histories)
    ]
    fig = new_figure(13, 4.5 * len(rows_y))
    axes = np.atleast_2d(fig.subplots(len(rows_y), 2))
    styles = _styles(list(runs), styles)
    for col, (xkey, xlabel, xlog) in enumerate(COMPARISON_AXES["x"]):
        for row, (ykey, ylabel, ylog) in enumerate(rows_y):
            ax = axes[row, col]
            for method, histories in runs.items():
                histories = [h for h in histories if h]
                if not histories:
                    continue
                xs = [_column(h, xkey) for h in histories]
                ys = [_column(h, ykey) for h in histories]
                if not all(np.isfinite(x).any() for x in xs):
                    continue  # a budget this method does not count (a scikit-learn peer's T)
                style = styles[method]
                label = f"{method} (n={len(histories)})"
                if all(np.nanmax(x) == np.nanmin(x) for x in xs):
                    x0 = float(np.mean([x[0] for x in xs]))
                    first = np.array([y[0] for y in ys])
                    last = np.array([y[-1] for y in ys])
                    ax.plot([x0, x0], [np.nanmean(first), np.nanmean(last)], color=style["color"], lw=2, alpha=0.6)
                    ax.errorbar(
                        [x0],
                        [np.nanmean(last)],
                        yerr=[np.nanstd(last)],
                        fmt="s",
                        color=style["color"],
                        ms=7,
                        capsize=4,
                        label=label + ": all labelled up front",
                    )
                    continue
                grid = _budget_grid(xs, xlog)
                done = [h[-1].get("stop_reason") == "target_g" for h in histories]
                values = np.stack([curve_on_grid(x, y, grid, d) for x, y, d in zip(xs, ys, done)])
                count = np.isfinite(values).sum(axis=0)
                shown = count >= max(1, math.ceil(len(histories) / 2))  # at least half the seeds
                with np.errstate(all="ignore"):
                    mean = np.where(shown, np.nanmean(np.where(np.isfinite(values), values, np.nan), axis=0), np.nan)
                    lo = np.where(shown, np.nanmin(values, axis=0), np.nan)
                    hi = np.where(shown, np.nanmax(values, axis=0), np.nan)
                ax.plot(grid, mean, lw=2, label=label, **_line(style))
                ax.fill_between(grid, lo, hi, color=style["color"], alpha=0.12, lw=0)
            for level in (thresholds or {}).get(ykey, ()):
                ax.axhline(level, color="0.4", ls=":", lw=1)
            if xlog:
                ax.set_xscale("log")
            if ylog:
                ax.set_yscale("log")
            else:
                ax.set_ylim(0, 1)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3, which="major")
            if ylog:  # plain millimetres, with lines at the minor ticks too
                ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
                ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}" if f"{v:g}"[0] in "1235" else ""))
                ax.grid(alpha=0.15, which="minor", axis="y")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=min(3, max(1, len(labels))), fontsize=10)
    fig.suptitle(
        f"{title + ': ' if title else ''}G and position error against examples labelled and "
        f"against T (line: mean over seeds; band: lowest to highest seed)"
    )
    return fig


def learning_curve_figure(
    runs: Mapping[str, Sequence[Sequence[Mapping]]],
    key: str,
    budgets: Sequence[int],
    ylabel: str,
    title: str = "",
    styles: Mapping[str, dict] | None = None,
) -> Figure:
    """``key`` (the task's off-grid metric) against examples labelled and against teacher queries, up to the
    last of ``budgets`` (grey lines at each), mean and min-max band over seeds per method, log scale;
    methods that label everything up front as a level line at their final value."""
    import warnings

    fig = new_figure(12, 4.6)
    axes = fig.subplots(1, 2)
    styles = _styles(list(runs), styles)
    grid = np.arange(1, budgets[-1] + 1)
    for ax, budget, word in zip(axes, ("search/labelled", "search/queries"), ("examples labelled", "teacher queries")):
        for method, histories in runs.items():
            curves = []
            for history in (h for h in histories if h):
                spent, value = _column(history, budget), _column(history, key)
                if not np.isfinite(spent).any():
                    continue  # a budget this run does not count
                if spent[0] > budgets[-1]:  # labelled everything up front: its final value, as a line
                    curves.append(np.full(grid.shape, value[-1]))
                    continue
                idx = np.searchsorted(spent, grid, side="right") - 1
                curve = np.where(idx >= 0, value[np.clip(idx, 0, None)], np.nan)
                curve[grid > spent[-1]] = np.nan
                curves.append(curve)
            if not curves:
                continue
            stack = np.vstack(curves)
            with warnings.catch_warnings():  # all-NaN columns (no seed got that far) stay NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                mean, low, high = np.nanmean(stack, 0), np.nanmin(stack, 0), np.nanmax(stack, 0)
            ax.plot(grid, mean, label=f"{method} ({len(curves)})", **_line(styles[method]))
            ax.fill_between(grid, low, high, color=styles[method]["color"], alpha=0.12, linewidth=0)
        ax.set_yscale("log")
        ax.set_xlabel(word)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        for b in budgets:
            ax.axvline(b, color="0.8", linewidth=0.8, zorder=0)
    axes[0].legend(fontsize=8)
    fig.suptitle(title or "Learning curves: mean and range over seeds")
    return fig


def error_time_figure(
    panels: Mapping[str, Mapping[str, Sequence[Sequence[Mapping]]]],
    key: str,
    ylabel: str,
    levels: Mapping[str, float] | None = None,
    title: str = "",
    styles: Mapping[str, dict] | None = None,
) -> Figure:
    """``key`` against the run's wall seconds (``time/wall``), log-log, a panel per entry of ``panels``.

    ``panels`` maps a panel's title to its methods' runs (method -> one history per seed); every run is
    its own line, its method's style (:func:`method_styles`; default: a colour each), since seeds end at
    different seconds; ``levels`` (panel title -> value) draws the accuracy the panel compares at as a
    dotted line. Steps without the metric (not evaluated) are left out of the line.
    """
    if not panels:
        raise ValueError("error_time_figure needs at least one panel")
    names = list(dict.fromkeys(m for runs in panels.values() for m in runs))
    styles = _styles(names, styles)
    fig = new_figure(6.2 * len(panels), 4.6)
    axes = np.atleast_1d(fig.subplots(1, len(panels)))
    for ax, (panel, runs) in zip(axes, panels.items()):
        for method, histories in runs.items():
            for i, history in enumerate(h for h in histories if h):
                seconds, value = _column(history, "time/wall"), _column(history, key)
                keep = np.isfinite(seconds) & np.isfinite(value)
                label = f"{method} ({len(histories)})" if i == 0 else None
                ax.plot(seconds[keep], value[keep], label=label, **_line(styles[method]))
        if levels and panel in levels:
            ax.axhline(levels[panel], color="0.4", linestyle=":", linewidth=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the run (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(panel, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(title or "Error against seconds: speed at equal accuracy")
    return fig


def axis_pairs(dims: int) -> list[tuple[int, int]]:
    """The pairs of axes a box of ``dims`` coordinates is drawn on: (1, 2), (3, 4), ...; an odd last axis
    paired with the first, so that every axis is drawn once and no figure holds D(D-1)/2 panels."""
    pairs = [(i, i + 1) for i in range(0, dims - 1, 2)]
    return pairs + ([(dims - 1, 0)] if dims % 2 and dims > 1 else [])


def projection_figure(
    train_positions, train_generation, reference_positions, low, high, names: Sequence[str], title: str = ""
) -> Figure:
    """A box of more than three coordinates: the training points projected onto pairs of axes
    (:func:`axis_pairs`), shaded by the selection step that added them, over the reference set's points
    (what the teacher answered: grey dots), within the box's limits."""
    dims = len(names)
    pos = np.asarray(train_positions, dtype=float).reshape(-1, dims)
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    ref = np.asarray(reference_positions, dtype=float).reshape(-1, dims)
    if pos.shape[0] != gen.shape[0]:
        raise ValueError(f"{pos.shape[0]} training positions but {gen.shape[0]} generations")
    low, high = np.asarray(low, dtype=float).reshape(-1), np.asarray(high, dtype=float).reshape(-1)
    pairs = axis_pairs(dims)
    fig = new_figure(4.2 * len(pairs) + 1.2, 4.6)
    axes = np.atleast_1d(fig.subplots(1, len(pairs)))
    norm = Normalize(vmin=0, vmax=max(float(gen.max()) if gen.size else 1.0, 1.0))
    sc = None
    for ax, (i, j) in zip(axes, pairs):
        ax.scatter(ref[:, i], ref[:, j], s=8, c="0.75", marker="o", zorder=1, label="reference set (answered)")
        sc = _generation_scatter(ax, pos[:, i], pos[:, j], gen, norm)
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
        pad_i, pad_j = 0.03 * (high[i] - low[i]), 0.03 * (high[j] - low[j])
        ax.set_xlim(low[i] - pad_i, high[i] + pad_i)
        ax.set_ylim(low[j] - pad_j, high[j] + pad_j)
        ax.set_title(f"{names[i]} against {names[j]}")
    axes[0].legend(loc="upper left", fontsize=8, framealpha=0.9)
    if sc is None:
        raise ValueError(f"projection_figure needs at least two coordinates, got {dims}")
    cbar = fig.colorbar(sc, ax=list(axes), shrink=0.85, pad=0.01)
    cbar.set_label("selection step s that added the example")
    fig.suptitle(
        f"{title + ': ' if title else ''}{pos.shape[0]} training examples in a box of {dims} coordinates, "
        f"projected onto pairs of axes"
    )
    return fig


# ------------------------------------------------------------------------------------ one run's set
def run_figures(
    history: Sequence[Mapping], train_positions, train_generation, train_angles, task, title: str = "", network=None
) -> dict[str, Figure]:
    """The figures of one run: Figure 8 (``fig8_growth``) for every task; for an arm also Figures 9
    and 10 (``fig9_workspace``, ``fig10_joint_space``); for a box of more than three coordinates,
    instead of Figure 9, the training points on pairs of axes (``fig9_projections``,
    :func:`projection_figure`); and what the task draws of its own
    (``task.figures(network, train_positions, train_generation, title)``, e.g. the spirals' class maps).

    ``task`` is the run's task (:class:`~selfteach.tasks.task.GridTask`: its grid, reachability, values and,
    for an arm, its chain); ``network`` the trained network, which a task's own figures may draw.
    """
    import torch  # the task's tensors; kept local so plotting from files needs no task at all

    out = {"fig8_growth": growth_figure(history, title)}
    chain = getattr(task.teacher, "chain", None)
    dims = int(task.low.numel())
    if dims > 3:  # no work space of three coordinates to draw: the box's pairs of axes instead of Figure 9
        out["fig9_projections"] = projection_figure(
            train_positions,
            train_generation,
            task.grid_positions().numpy(),
            task.low.numpy(),
            task.high.numpy(),
            task.axis_names,
            title,
        )
    if chain is not None:  # an arm: its work space with the arm drawn (three coordinates), and its joint space
        space = task.space
        if dims <= 3:
            grid = task.grid_positions()
            try:
                frames = chain.forward_kinematics(task.teacher.home.unsqueeze(0), end_only=False)
                arm = torch.stack([t.get_matrix()[0, :3, 3] for t in frames.values()]).numpy()
            except Exception:  # a chain that cannot list its links: the figure draws the base alone
                arm = None
            out["fig9_workspace"] = workspace_figure(
                train_positions, train_generation, grid.numpy(), space.reachable.numpy(), arm, title
            )
        out["fig10_joint_space"] = joint_space_figure(
            train_angles,
            train_generation,
            task.teacher.joints,
            task.teacher.angle_low.numpy(),
            task.teacher.angle_high.numpy(),
            space.examples.values.numpy(),
            title,
        )
    own = getattr(task, "figures", None)
    if callable(own):
        out.update(own(network, train_positions, train_generation, title))
    return out


def save_figures(
    figures: Mapping[str, Figure],
    directory: str | Path,
    log_image: Callable[[str, np.ndarray, int], None] | None = None,
    step: int = 0,
) -> list[Path]:
    """Write each figure as ``<directory>/<name>.png`` and, with ``log_image``, log it as ``figures/<name>``.

    Each figure is drawn once: TensorBoard gets the pixels the PNG was written from (a second draw
    runs the constrained layout again, costs a third of a figure's time and moves a few pixels).
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figures.items():
        path = directory / f"{name}.png"
        fig.savefig(path)
        if log_image is not None:
            log_image(f"figures/{name}", figure_to_rgb(fig, redraw=False), step)
        paths.append(path)
    return paths
