"""Reading a comparison back and reporting it: the runs, the tables at equal budgets, the figures.

:func:`load_comparison` reads the run directories of a sweep (``summary.json``, ``metrics.jsonl``,
``config.yaml``: the learner's and the peers' alike, :mod:`selfteach.run.files`); the tables give each
method's final values (:func:`method_table`), the budgets it needed to reach given G and
position-error levels (:func:`threshold_table`) and its error at equal budgets (:func:`at_budget_table`);
:func:`write_report` writes ``report.md``, ``comparison.json``, ``comparison.png`` and
``learning_curves.png`` into the sweep directory.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..run.files import write_atomically
from .launch import DESCRIPTIONS, EXPERIMENTS, LABEL_BUDGETS, TASK_COMPARISONS
from .sweeps import find_runs

__all__ = [
    "G_LEVELS",
    "ERROR_LEVELS_MM",
    "COVERAGE_LEVEL",
    "MethodRun",
    "Comparison",
    "load_comparison",
    "first_covered",
    "add_coverage",
    "first_reached",
    "value_at",
    "speed_rows",
    "speed_table",
    "SPEED_LEVELS_MM",
    "mean_std",
    "method_table",
    "threshold_rows",
    "threshold_table",
    "at_budget_table",
    "at_budget_rows",
    "learning_curve_figure",
    "write_report",
]

G_LEVELS: tuple[float, ...] = (0.5, 0.6, 0.7, 0.8, 0.9)
ERROR_LEVELS_MM: tuple[float, ...] = (100.0, 50.0, 25.0, 15.0)
# The paper's other claim, convergence speed (issue 20): the weight modifications T, and the wall
# time beside them, each method needed to first reach these off-grid position errors.
SPEED_LEVELS_MM: tuple[float, ...] = (25.0, 10.0, 5.0, 3.0, 2.0)
COVERAGE_LEVEL = 0.9  # of the reachable grid within one grid step of D (add_coverage)


# ------------------------------------------------------------------------------------- reading
@dataclass
class MethodRun:
    """One finished run of a comparison: its method (the experiment's name), seed, summary and history."""

    method: str
    seed: int
    path: Path
    summary: dict
    history: list[dict]
    task: dict = field(default_factory=dict)  # the run's task settings, as in its config.yaml

    def training_set(self) -> dict | None:
        path = self.path / "training_set.json"
        return json.loads(path.read_text()) if path.is_file() else None


@dataclass
class Comparison:
    """The runs of a comparison grouped by method, in :data:`EXPERIMENTS` order, then any others."""

    root: Path
    runs: dict[str, list[MethodRun]]
    incomplete: list[Path] = field(default_factory=list)

    @property
    def num_runs(self) -> int:
        return sum(len(r) for r in self.runs.values())

    def histories(self) -> dict[str, list[list[dict]]]:
        return {m: [r.history for r in runs] for m, runs in self.runs.items()}


def _read_history(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def load_comparison(root: str | Path) -> Comparison:
    """Every finished run under ``root``, grouped by its config's ``name`` and sorted by seed."""
    runs, incomplete = find_runs(root)
    grouped: dict[str, list[MethodRun]] = {}
    for run in runs:
        method = str(run.config.get("name", run.path.name))
        nested = yaml.safe_load((run.path / "config.yaml").read_text()) or {}
        grouped.setdefault(method, []).append(
            MethodRun(
                method,
                int(run.config.get("seed", 0)),
                run.path,
                run.summary,
                _read_history(run.path / "metrics.jsonl"),
                nested.get("task", {}),
            )
        )
    order = [m for m in EXPERIMENTS if m in grouped] + sorted(m for m in grouped if m not in EXPERIMENTS)
    return Comparison(Path(root), {m: sorted(grouped[m], key=lambda r: r.seed) for m in order}, incomplete)


# ------------------------------------------------------------------------------------ coverage
def first_covered(grid_levels: np.ndarray, train_levels: np.ndarray, train_generation: np.ndarray) -> np.ndarray:
    """Per grid point, the earliest generation of a training example within one grid step of it.

    One grid step: every integer level differs by at most 1 (Chebyshev distance <= 1). +inf where no
    training example ever came that close.
    """
    grid_levels = np.asarray(grid_levels, dtype=float)
    axes = grid_levels.shape[-1] if grid_levels.ndim == 2 else 3  # the coded coordinates (2 for the spirals)
    grid_levels = grid_levels.reshape(-1, axes)
    train_levels = np.asarray(train_levels, dtype=float).reshape(-1, axes)
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    if train_levels.shape[0] == 0:
        return np.full(grid_levels.shape[0], np.inf)
    near = np.abs(grid_levels[:, None, :] - train_levels[None, :, :]).max(axis=2) <= 1.0 + 1e-9
    return np.where(near, gen[None, :], np.inf).min(axis=1)


def add_coverage(comparison: Comparison) -> None:
    """Add ``train/coverage`` to every history record: the fraction of the reachable grid within one
    grid step of the training set D that step trained on (D at step s holds the examples of generation < s).

    How fast creation spreads over the work space. The reachable grid is labelled once per distinct
    task of the comparison (the teacher's IK on the grid, seconds).
    """
    import torch

    from ..run.model_io import task_settings_from_dict
    from ..tasks.task import build_task_of

    tasks: dict[str, tuple[np.ndarray, object]] = {}
    for runs in comparison.runs.values():
        for run in runs:
            ts = run.training_set()
            if not ts or not run.task or not run.history:
                continue
            key = json.dumps(
                {k: v for k, v in run.task.items() if k not in ("offgrid_targets", "offgrid_seed")}, sort_keys=True
            )
            if key not in tasks:
                settings = task_settings_from_dict({**run.task, "offgrid_targets": 0})
                task = build_task_of(settings)  # an arm, the spirals, a task of your own
                code = task.input_code
                grid = task.coordinates(task.space.examples.positions.double())
                tasks[key] = (code.value_to_level(grid).round().numpy(), code, task.axes)
            grid_levels, code, axes = tasks[key]
            positions = torch.tensor(ts["train_positions"], dtype=torch.float64).reshape(-1, 3)
            train_levels = code.value_to_level(positions[:, axes]).round().numpy()
            first = first_covered(grid_levels, train_levels, np.asarray(ts["train_generation"]))
            for record in run.history:
                record["train/coverage"] = float((first < record["step"]).mean()) if first.size else math.nan


# ------------------------------------------------------------------------------------ measures
def first_reached(
    history: Sequence[Mapping], key: str, level: float, below: bool = False, budget: str = "search/labelled"
) -> float | None:
    """The ``budget`` (examples labelled, T, ...) at the first step where ``key`` reached ``level``.

    ``key`` reaches it when it is >= level (G), or <= level with ``below`` (an error); None if no
    step of the history did.
    """
    for record in history:
        value = record.get(key)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        if (value <= level) if below else (value >= level):
            spent = record.get(budget)
            # a method that does not count this budget (a GP has no weight modifications): no answer
            return None if spent is None or not math.isfinite(float(spent)) else float(spent)
    return None


def mean_std(values: Sequence[float]) -> tuple[float, float]:
    values = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not values:
        return math.nan, math.nan
    return statistics.fmean(values), statistics.stdev(values) if len(values) > 1 else 0.0


def _fmt(value: float, kind: str = "g") -> str:
    if value is None or not math.isfinite(value):
        return "–"
    if kind == "e":
        return f"{value:.2e}"
    if kind == "int":
        return f"{value:.0f}"
    if kind == "3":
        return f"{value:.3f}"
    return f"{value:.1f}"


def _cell(values: Sequence[float], kind: str = "g") -> str:
    mean, std = mean_std(values)
    if not math.isfinite(mean):
        return "–"
    if len([v for v in values if v is not None]) == 1:
        return _fmt(mean, kind)
    return f"{_fmt(mean, kind)} ± {_fmt(std, kind)}"


# Table columns: (header, summary key or callable, format).
TABLE_COLUMNS = (
    ("labelled", "labelled", "int"),
    ("trained on", "train_size", "int"),
    ("labelled, never trained on", lambda s: s["labelled"] - s["train_size"], "int"),
    ("teacher queries", "queries", "int"),
    ("T", "weight_updates", "e"),
    ("final h", "hidden", "int"),
    ("G (grid)", "grid_G", "3"),
    ("position error, grid (mm)", "grid_position_error_mm", "g"),
    ("position error, off grid (mm)", "offgrid_position_error_mm", "g"),
    ("grid covered", "coverage", "3"),
    ("steps", "steps", "int"),
    ("wall time (s)", "wall_time", "g"),
)


def _column_values(runs: Sequence[MethodRun], key) -> list[float]:
    out = []
    for r in runs:
        try:
            if key == "coverage":  # from the history (add_coverage), not the summary
                out.append(float(r.history[-1]["train/coverage"]))
                continue
            out.append(float(key(r.summary) if callable(key) else r.summary[key]))
        except (KeyError, TypeError, ValueError):
            out.append(math.nan)
    return out


def method_table(comparison: Comparison) -> str:
    """Markdown: per method, the final values (mean ± std over seeds) and why the runs stopped."""
    key = objective(comparison)
    columns = list(TABLE_COLUMNS)
    if not key.endswith("_mm"):  # another task's metric instead of an arm's position errors
        summary_key = key.replace("/", "_", 1)
        columns = [c for c in columns if not (isinstance(c[1], str) and "position_error" in c[1])] + [
            (f"{metric_label(key)}, off grid", summary_key, "3")  # a rate or a value error: three decimals
        ]
    head = ["method", "runs", *(c[0] for c in columns), "stopped by"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] + ["---:"] * (len(head) - 2) + ["---"]) + "|"]
    for method, runs in comparison.runs.items():
        reasons: dict[str, int] = {}
        for r in runs:
            reasons[str(r.summary.get("stop_reason"))] = reasons.get(str(r.summary.get("stop_reason")), 0) + 1
        cells = [f"`{method}`", str(len(runs))] + [_cell(_column_values(runs, k), kind) for _, k, kind in columns]
        cells.append(", ".join(f"{k} {v}" for k, v in sorted(reasons.items())))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _reached_cell(values: Sequence[float | None], kind: str) -> str:
    got = [v for v in values if v is not None]
    if not got:
        return "not reached"
    cell = _cell(got, kind)
    return cell if len(got) == len(values) else f"{cell} ({len(got)}/{len(values)})"


def threshold_rows(
    comparison: Comparison,
    budget: str = "search/labelled",
    g_levels: Sequence[float] = G_LEVELS,
    error_levels: Sequence[float] = ERROR_LEVELS_MM,
    coverage: float | None = COVERAGE_LEVEL,
) -> dict[str, dict[str, list[float | None]]]:
    """Per method and level ("G ≥ 0.6", "error ≤ 25 mm", "covered ≥ 0.9" where the histories have
    ``train/coverage``), the budget each seed needed to first reach it (None: not reached)."""
    rows: dict[str, dict[str, list[float | None]]] = {}
    for method, runs in comparison.runs.items():
        row = {}
        for g in g_levels:
            row[f"G ≥ {g:g}"] = [first_reached(r.history, "grid/G", g, budget=budget) for r in runs]
        for e in error_levels:
            row[f"error ≤ {e:g} mm"] = [
                first_reached(r.history, "grid/position_error_mm", e, below=True, budget=budget) for r in runs
            ]
        # The first development stage: until it, the net has its h0 units (the RV-M1 run: one).
        row["first growth"] = [
            first_reached(r.history, "net/hidden", r.history[0]["net/hidden"] + 1, budget=budget)
            if r.history and isinstance(r.history[0].get("net/hidden"), (int, float))  # a GP has no hidden units
            else None
            for r in runs
        ]
        if coverage is not None and any("train/coverage" in (r.history or [{}])[-1] for r in runs):
            row[f"covered ≥ {coverage:g}"] = [
                first_reached(r.history, "train/coverage", coverage, budget=budget) for r in runs
            ]
        rows[method] = row
    return rows


def threshold_table(
    comparison: Comparison,
    budget: str = "search/labelled",
    g_levels: Sequence[float] = G_LEVELS,
    error_levels: Sequence[float] = ERROR_LEVELS_MM,
) -> str:
    """Markdown: per method, the ``budget`` needed to first reach each G and grid position-error level.

    A cell is mean ± std over the seeds that reached the level, "(k/n)" when only k of n did, and
    "not reached" when none did within its run's budget.
    """
    rows = threshold_rows(comparison, budget, g_levels, error_levels)
    levels = list(dict.fromkeys(level for row in rows.values() for level in row))
    kind = "e" if budget == "net/weight_updates" else "int"
    lines = ["| method | " + " | ".join(levels) + " |", "|---|" + "---:|" * len(levels)]
    for method, row in rows.items():
        cells = (_reached_cell(row[level], kind) if level in row else "–" for level in levels)
        lines.append(f"| `{method}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def objective(comparison: Comparison) -> str:
    """The record key of the comparison's metric: the runs' ``objective_key`` (``offgrid_position_error_mm``
    for an arm, ``offgrid_error_rate`` for the spirals, ``offgrid_value_error`` for a task of your own)."""
    keys = [r.summary.get("objective_key") for runs in comparison.runs.values() for r in runs]
    key = next((k for k in keys if k), "offgrid_position_error_mm")
    return key.replace("_", "/", 1)


def metric_label(key: str) -> str:
    """``offgrid/position_error_mm`` -> ``position error (mm)``: a metric key as a table's title reads it."""
    name = key.split("/", 1)[-1]
    unit = " (mm)" if name.endswith("_mm") else ""
    return name.removesuffix("_mm").replace("_", " ") + unit


def task_budgets(comparison: Comparison) -> tuple[tuple[int, ...], tuple[float, ...]]:
    """(label budgets, convergence-speed levels) of the task comparison whose methods these runs are."""
    for spec in TASK_COMPARISONS.values():
        if any(m in spec.experiments for m in comparison.runs):
            return spec.label_budgets, spec.speed_levels
    return LABEL_BUDGETS, SPEED_LEVELS_MM


def speed_rows(
    comparison: Comparison, levels: Sequence[float] = SPEED_LEVELS_MM, key: str = "offgrid/position_error_mm"
) -> dict[str, dict[str, tuple[list[float | None], list[float | None]]]]:
    """Per method and level, (T, wall seconds) of each seed at the first step where ``key`` fell to the level."""
    return {
        method: {
            f"≤ {level:g}{' mm' if key.endswith('_mm') else ''}": (
                [first_reached(r.history, key, level, below=True, budget="net/weight_updates") for r in runs],
                [first_reached(r.history, key, level, below=True, budget="time/wall") for r in runs],
            )
            for level in levels
        }
        for method, runs in comparison.runs.items()
    }


def speed_table(
    comparison: Comparison, levels: Sequence[float] = SPEED_LEVELS_MM, key: str = "offgrid/position_error_mm"
) -> str:
    """Markdown: weight modifications T (wall seconds in brackets) to first reach each off-grid error level.

    Cells are means over the seeds that reached the level ("(k/n)" when only k of n did). T counts one
    weight modification per weight and training example presented (the paper's measure); the wall
    time depends on the machine and its load, and is given only beside it. A method that counts no T
    (the scikit-learn peers and the GP: no weight modifications of ours) has "–" in every cell, not
    "not reached"."""
    rows = speed_rows(comparison, levels, key)
    names = [f"≤ {level:g}{' mm' if key.endswith('_mm') else ''}" for level in levels]
    lines = ["| method | " + " | ".join(names) + " |", "|---|" + "---:|" * len(names)]
    for method, row in rows.items():
        counted = any(
            rec.get("net/weight_updates") is not None for run in comparison.runs[method] for rec in run.history
        )
        if not counted:
            lines.append(f"| `{method}` | " + " | ".join("–" for _ in names) + " |")
            continue
        cells = []
        for name in names:
            ts, walls = row[name]
            got = [(t, w) for t, w in zip(ts, walls) if t is not None and math.isfinite(t)]
            if not got:
                cells.append("not reached")
                continue
            t_mean = statistics.fmean(t for t, _ in got)
            w_mean = statistics.fmean(w for _, w in got if w is not None)
            cell = f"{t_mean:.2e} ({w_mean:.0f} s)"
            cells.append(cell if len(got) == len(ts) else f"{cell} ({len(got)}/{len(ts)})")
        lines.append(f"| `{method}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def value_at(
    history: Sequence[Mapping], key: str, budget_value: float, budget: str = "search/labelled"
) -> float | None:
    """``key`` at the last step whose ``budget`` was <= ``budget_value``; None if the run never spent that much
    (its last record is below it, unless it stopped because it reached its target G: then its last
    value holds) or had not started (its first record is above it)."""
    best = None
    for record in history:
        spent = record.get(budget)
        if spent is None:
            continue
        if spent <= budget_value:
            best = record.get(key)
    if not history or (
        history[-1].get(budget, -math.inf) < budget_value and history[-1].get("stop_reason") != "target_g"
    ):
        return None
    return None if best is None else float(best)


def at_budget_table(
    comparison: Comparison,
    budgets: Sequence[float] = LABEL_BUDGETS,
    key: str = "offgrid/position_error_mm",
    budget: str = "search/labelled",
    kind: str = "g",
) -> str:
    """Markdown: ``key`` (mean ± std over seeds; default the off-grid position error) of each method
    at the last step within each of ``budgets`` (default: examples labelled; or teacher queries).

    A method that labels the whole grid up front has every budget below its grid size marked "–": it
    cannot be stopped there; its final value stands in the last column. "(k/n)": only k of n seeds
    got that far.
    """
    word = {"search/labelled": "labels", "search/queries": "queries", "train/size": "trained on"}.get(budget, budget)
    head = [f"{b:g} {word}" for b in budgets] + ["at the end"]
    lines = ["| method | " + " | ".join(head) + " |", "|---|" + "---:|" * len(head)]
    for method, runs in comparison.runs.items():
        cells = []
        for b in budgets:
            values = [value_at(r.history, key, b, budget) for r in runs]
            cells.append(_reached_cell(values, kind).replace("not reached", "–"))
        ends = [r.history[-1].get(key) if r.history else None for r in runs]
        spent = [r.history[-1].get(budget) if r.history else None for r in runs]
        end = _reached_cell(ends, kind).replace("not reached", "–")
        if any(v is not None for v in spent):
            end += f" at {_cell(spent, 'int')}"
        lines.append(f"| `{method}` | " + " | ".join(cells + [end]) + " |")
    return "\n".join(lines)


def at_budget_rows(
    comparison: Comparison, budgets: Sequence[float], key: str, budget: str
) -> dict[str, dict[str, list[float | None]]]:
    """Per method and budget, ``key`` of every seed at that budget (None where it never got there)."""
    return {
        m: {f"{b:g}": [value_at(r.history, key, b, budget) for r in runs] for b in budgets}
        for m, runs in comparison.runs.items()
    }


def learning_curve_figure(comparison: Comparison, title: str = ""):
    """The off-grid metric (the task's: position error for an arm) against examples labelled and against
    teacher queries, mean and min-max band over seeds per method, log scale; methods that label
    everything up front as a line."""
    import warnings

    from ..figures import new_figure

    key, (budgets, _) = objective(comparison), task_budgets(comparison)

    fig = new_figure(12, 4.6)
    axes = fig.subplots(1, 2)
    for ax, budget, word in zip(axes, ("search/labelled", "search/queries"), ("examples labelled", "teacher queries")):
        for i, (method, runs) in enumerate(comparison.runs.items()):
            color = f"C{i}"
            grid = np.arange(1, budgets[-1] + 1)
            curves = []
            for r in runs:
                if not r.history:
                    continue
                spent = np.array([h.get(budget, np.nan) for h in r.history], dtype=float)
                err = np.array([h.get(key, np.nan) for h in r.history], dtype=float)
                if spent[0] > budgets[-1]:  # labelled everything up front: its final error, as a line
                    curves.append(np.full(grid.shape, err[-1]))
                    continue
                idx = np.searchsorted(spent, grid, side="right") - 1
                curve = np.where(idx >= 0, err[np.clip(idx, 0, None)], np.nan)
                curve[grid > spent[-1]] = np.nan
                curves.append(curve)
            if not curves:
                continue
            stack = np.vstack(curves)
            with warnings.catch_warnings():  # all-NaN columns (no seed got that far) stay NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                mean, low, high = np.nanmean(stack, 0), np.nanmin(stack, 0), np.nanmax(stack, 0)
            ax.plot(grid, mean, color=color, label=f"{method} ({len(curves)})")
            ax.fill_between(grid, low, high, color=color, alpha=0.15, linewidth=0)
        ax.set_yscale("log")
        ax.set_xlabel(word)
        ax.set_ylabel(f"off-grid {metric_label(key)}")
        ax.grid(True, which="both", alpha=0.3)
        for b in budgets:
            ax.axvline(b, color="0.8", linewidth=0.8, zorder=0)
    axes[0].legend(fontsize=8)
    fig.suptitle(title or "Learning curves: mean and range over seeds")
    return fig


# -------------------------------------------------------------------------------------- report
def write_report(
    root: str | Path,
    title: str = "",
    command: str | None = None,
    sweep_seconds: float | None = None,
    figure: bool = True,
    coverage: bool = True,
) -> Path:
    """Write ``report.md``, ``comparison.json`` and (``figure``) ``comparison.png`` into the sweep dir ``root``.

    With ``coverage``, each history gains ``train/coverage`` (:func:`add_coverage`; labels the grid
    once, seconds): the tables and the figure then show how fast each method's D spreads.
    """
    root = Path(root)
    comparison = load_comparison(root)
    if not comparison.runs:
        raise FileNotFoundError(f"no finished run (summary.json + config.yaml) under {root}")
    saved = root / "comparison.json"
    if saved.is_file() and command is None and sweep_seconds is None:  # a rebuild keeps how the sweep was made
        old = json.loads(saved.read_text())
        command, sweep_seconds = old.get("command"), old.get("sweep_seconds")
    if coverage:
        add_coverage(comparison)
    parts = [f"# {title or 'Self-teaching against its baselines'}", ""]
    if command:
        parts += ["Made by:", "", "```bash", command, "```", ""]
    seeds = sorted({r.seed for runs in comparison.runs.values() for r in runs})
    timing = f"; the whole sweep took {sweep_seconds / 60:.1f} min" if sweep_seconds else ""
    parts += [f"{comparison.num_runs} runs in `{root}`: seeds {seeds}{timing}.", ""]
    fitted = [r for runs in comparison.runs.values() for r in runs if any(h.get("train/final_fit") for h in r.history)]
    parts += [
        "Budgets are hard (no run labels or asks more than it was allowed). "
        f"{len(fitted)} of the runs that a budget stopped with labelled examples still untrained made a final "
        "fit on every labelled example (`stopping.final_fit=true`, one more step at the same labels).",
        "",
    ]
    parts += ["| method | what it is |", "|---|---|"]
    parts += [f"| `{m}` | {DESCRIPTIONS.get(m, '')} |" for m in comparison.runs]
    key, (budgets, levels) = objective(comparison), task_budgets(comparison)
    label, arm = metric_label(key), key.endswith("_mm")
    kind = "g" if arm else "3"  # millimetres to 0.1; an error rate or a value error to 0.001
    parts += [
        "",
        f"## Off-grid {label} at equal numbers of teacher queries",
        "",
        "The fair comparison for self-teaching, which has to find the work space by asking: queries include",
        "the targets the teacher could not reach (no label comes back). Methods that pick from the reachable",
        "grid are told in advance which targets the arm can reach (an oracle's pool) and never waste a query;",
        "the `_box` methods pick from the box's whole grid, as a user who does not know the work space would.",
        "",
        at_budget_table(comparison, budgets, key=key, budget="search/queries", kind=kind),
        "",
        f"## Off-grid {label} at equal numbers of examples labelled",
        "",
        at_budget_table(comparison, budgets, key=key, kind=kind),
        "",
        "## Final values (mean ± std over seeds)",
        "",
        method_table(comparison),
        "",
        "## Examples labelled to first reach a level (mean ± std over the seeds that reached it)",
        "",
        threshold_table(comparison, "search/labelled", error_levels=ERROR_LEVELS_MM if arm else ()),
        "",
        f"## Convergence speed: weight modifications T (wall time) to first reach an off-grid {label}",
        "",
        "The paper's other claim, measured as the paper measures time (T); the wall time beside it depends on",
        "the machine and its load.",
        "",
        speed_table(comparison, levels, key),
        "",
        f"## Off-grid {label} at equal numbers of examples trained on",
        "",
        "For the methods that label the whole grid first, this is the budget that compares.",
        "",
        at_budget_table(comparison, budgets, key=key, budget="train/size", kind=kind),
        "",
        "## G (grid) at equal numbers of examples labelled",
        "",
        at_budget_table(comparison, budgets, key="grid/G", kind="3"),
        "",
        "## Weight modifications T to first reach a level",
        "",
        threshold_table(comparison, "net/weight_updates", error_levels=ERROR_LEVELS_MM if arm else ()),
        "",
    ]
    if comparison.incomplete:
        parts += [f"Left out, no summary.json: {', '.join(str(p) for p in comparison.incomplete)}", ""]
    if figure:
        from ..figures import comparison_figure, figure_png

        marks = {"grid/G": G_LEVELS[1:4:2], **({"grid/position_error_mm": ERROR_LEVELS_MM[1:3]} if arm else {})}
        fig = comparison_figure(comparison.histories(), title, marks)
        write_atomically(root / "comparison.png", figure_png(fig))
        curves = learning_curve_figure(comparison, title)
        write_atomically(root / "learning_curves.png", figure_png(curves))
        parts += ["![comparison](comparison.png)", "", "![learning curves](learning_curves.png)", ""]
    write_atomically(
        root / "comparison.json",
        json.dumps(
            {
                "runs": {
                    m: [{"seed": r.seed, "path": str(r.path), "summary": r.summary} for r in runs]
                    for m, runs in comparison.runs.items()
                },
                "labelled_to_reach": threshold_rows(comparison, "search/labelled"),
                "T_to_reach": threshold_rows(comparison, "net/weight_updates"),
                "objective": key,
                "offgrid_error_at_labels": at_budget_rows(comparison, budgets, key, "search/labelled"),
                "offgrid_error_at_queries": at_budget_rows(comparison, budgets, key, "search/queries"),
                "T_to_reach_offgrid": speed_rows(comparison, levels, key),
                "sweep_seconds": sweep_seconds,
                "command": command,
            },
            indent=1,
            default=str,
        ),
    )
    path = root / "report.md"
    write_atomically(path, "\n".join(parts))
    return path
