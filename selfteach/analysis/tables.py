"""The comparison's tables: each method's values over seeds (mean ± std) at equal budgets, as Markdown.

Each table has its rows (per method, per column, every seed's value: what ``comparison.json`` keeps)
and its Markdown form: :func:`at_budget_table` (a metric at equal labels, queries or examples trained
on), :func:`method_table` (the final values), :func:`threshold_table` (the budget needed to first reach
a level), :func:`speed_table` (weight modifications T to first reach an error, the paper's measure).
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from .runs import Comparison, MethodRun, metric_kind, metric_label, objective, task_metrics

__all__ = [
    "G_LEVELS",
    "ERROR_LEVELS_MM",
    "COVERAGE_LEVEL",
    "TABLE_COLUMNS",
    "final_columns",
    "final_value",
    "mean_std",
    "first_reached",
    "value_at",
    "budget_rows",
    "budget_table",
    "at_budget_rows",
    "at_budget_table",
    "method_table",
    "threshold_rows",
    "threshold_table",
    "speed_rows",
    "speed_table",
    "Reach",
    "reach_rows",
    "reach_table",
]

G_LEVELS: tuple[float, ...] = (0.5, 0.6, 0.7, 0.8, 0.9)
ERROR_LEVELS_MM: tuple[float, ...] = (100.0, 50.0, 25.0, 15.0)
COVERAGE_LEVEL = 0.9  # of the reachable grid within one grid step of D (runs.add_coverage)


# ------------------------------------------------------------------------------------ measures
def mean_std(values: Sequence[float | None]) -> tuple[float, float]:
    """Mean and sample std of the finite values (std 0 for one value; NaN, NaN for none)."""
    values = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not values:
        return math.nan, math.nan
    return statistics.fmean(values), statistics.stdev(values) if len(values) > 1 else 0.0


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


def value_at(
    history: Sequence[Mapping], key: str, budget_value: float, budget: str = "search/labelled"
) -> float | None:
    """``key`` at the last step whose ``budget`` was <= ``budget_value``; None if the run never spent that much
    (its last record is below it, unless it stopped because it reached its target G: then its last
    value holds) or had not started (its first record is above it)."""
    best = None
    for record in history:
        spent = record.get(budget)
        if spent is not None and spent <= budget_value:
            best = record.get(key)
    if not history or (
        history[-1].get(budget, -math.inf) < budget_value and history[-1].get("stop_reason") != "target_g"
    ):
        return None
    return None if best is None else float(best)


# ------------------------------------------------------------------------------------ cells
def _fmt(value: float | None, kind: str = "g") -> str:
    """A number as a cell: ``e`` 1.23e+09, ``int`` 251, ``3`` 0.123, ``2`` 0.12, ``%`` 12%, ``g`` 12.3; "–" when
    not finite."""
    if value is None or not math.isfinite(value):
        return "–"
    forms = {"e": f"{value:.2e}", "int": f"{value:.0f}", "3": f"{value:.3f}", "2": f"{value:.2f}", "%": f"{value:.0%}"}
    return forms.get(kind, f"{value:.1f}")


def _cell(values: Sequence[float | None], kind: str = "g") -> str:
    """Mean ± std over the seeds' finite values; the value alone for one seed."""
    mean, std = mean_std(values)
    if not math.isfinite(mean):
        return "–"
    if len([v for v in values if v is not None]) == 1:
        return _fmt(mean, kind)
    return f"{_fmt(mean, kind)} ± {_fmt(std, kind)}"


def _reached_cell(values: Sequence[float | None], kind: str, missing: str = "not reached") -> str:
    """:func:`_cell` over the seeds that got there, "(k/n)" when only k of n did, ``missing`` when none did."""
    got = [v for v in values if v is not None]
    if not got:
        return missing
    cell = _cell(got, kind)
    return cell if len(got) == len(values) else f"{cell} ({len(got)}/{len(values)})"


def _markdown(head: Sequence[str], rows: Sequence[Sequence[str]], text_last: bool = False) -> str:
    """A Markdown table: the first column (and with ``text_last`` the last) left-aligned, the rest numbers."""
    align = ["---", *["---:"] * (len(head) - 1 - int(text_last)), *["---"] * int(text_last)]
    return "\n".join(
        ["| " + " | ".join(head) + " |", "|" + "|".join(align) + "|", *("| " + " | ".join(r) + " |" for r in rows)]
    )


# ------------------------------------------------------------------------------------ tables
def budget_rows(
    runs: Mapping[str, Mapping[int, Sequence[MethodRun]]], key: str, columns: Sequence[Column] = ()
) -> dict[str, dict[str, dict[str, list[float]]]]:
    """Per method and budget (each budget a run of its own), every seed's final ``key`` (a summary key),
    its share of the reference targets reached (``offgrid_coverage``, where it was measured) and ``columns``."""
    return {
        m: {
            f"{b}": {
                "seeds": [float(r.seed) for r in at],
                key: [final_value(r, key) for r in at],
                "offgrid_coverage": [final_value(r, "offgrid_coverage") for r in at],
                **{head: [final_value(r, f) for r in at] for head, f, _ in columns},
            }
            for b, at in sorted(budgets.items())
        }
        for m, budgets in runs.items()
    }


def budget_table(
    runs: Mapping[str, Mapping[int, Sequence[MethodRun]]],
    key: str,
    kind: str = "g",
    word: str = "labels",
    columns: Sequence[Column] = (),
) -> str:
    """Markdown: per method, its runs' final ``key`` (a summary key; mean ± std over seeds) at each budget, each
    budget a run of its own that stopped there, with ``/`` the mean share of the reference targets it reached
    where its runs measured it (``logging.coverage_mm``); then ``columns`` at the last budget."""
    budgets = sorted({b for at in runs.values() for b in at})
    last = budgets[-1] if budgets else -1
    rows = []
    for method, at in runs.items():
        cells = []
        for b in budgets:
            values = [final_value(r, key) for r in at.get(b, [])]
            cell = _reached_cell([v if math.isfinite(v) else None for v in values], kind, "–") if values else "–"
            shares = [final_value(r, "offgrid_coverage") for r in at.get(b, [])]
            if any(math.isfinite(v) for v in shares):
                cell += f" / {mean_std(shares)[0]:.2f}"
            cells.append(cell)
        cells += [_cell([final_value(r, f) for r in at.get(last, [])], form) for _, f, form in columns]
        rows.append([f"`{method}`", *cells])
    return _markdown(["method", *(f"{b} {word}" for b in budgets), *(f"{h} at {last}" for h, *_ in columns)], rows)


def at_budget_rows(
    comparison: Comparison, budgets: Sequence[float], key: str, budget: str
) -> dict[str, dict[str, list[float | None]]]:
    """Per method and budget, ``key`` of every seed at that budget (None where it never got there)."""
    return {
        m: {f"{b:g}": [value_at(r.history, key, b, budget) for r in runs] for b in budgets}
        for m, runs in comparison.runs.items()
    }


def at_budget_table(
    comparison: Comparison,
    budgets: Sequence[float],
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
    rows = []
    for method, values in at_budget_rows(comparison, budgets, key, budget).items():
        runs = comparison.runs[method]
        end = _reached_cell([r.history[-1].get(key) if r.history else None for r in runs], kind, "–")
        spent = [r.history[-1].get(budget) if r.history else None for r in runs]
        if any(v is not None for v in spent):
            end += f" at {_cell(spent, 'int')}"
        rows.append([f"`{method}`", *(_reached_cell(v, kind, "–") for v in values.values()), end])
    return _markdown(["method", *(f"{b:g} {word}" for b in budgets), "at the end"], rows)


# Final-value columns: (header, summary key or a function of a run, format). The counters every run has;
# the task's own metrics come between them and the rest (:func:`final_columns`).
Column = tuple[str, str | Callable[[MethodRun], float], str]
TABLE_COLUMNS: tuple[Column, ...] = (
    ("labelled", "labelled", "int"),
    ("trained on", "train_size", "int"),
    ("labelled, never trained on", lambda r: r.summary["labelled"] - r.summary["train_size"], "int"),
    ("teacher queries", "queries", "int"),
    ("T", "weight_updates", "e"),
    ("final h", "hidden", "int"),
)
COVERED: Column = ("grid covered", lambda r: r.history[-1]["train/coverage"], "3")  # from the history (add_coverage)
AFTER_COLUMNS: tuple[Column, ...] = (("steps", "steps", "int"), ("wall time (s)", "wall_time", "g"))


def final_value(run: MethodRun, key) -> float:
    try:
        return float(key(run) if callable(key) else run.summary[key])
    except (KeyError, IndexError, TypeError, ValueError):
        return math.nan


def final_columns(comparison: Comparison) -> list[Column]:
    """The final-values table's columns: the counters, then the task's metrics (:func:`~selfteach.analysis.runs.
    task_metrics`: G on the grid where the task has one, the objective on the grid, every metric off the grid),
    how much of the grid D covers (where the task has a grid), the steps and the wall time."""
    metrics, key = task_metrics(comparison), objective(comparison).split("/", 1)[-1]
    columns = list(TABLE_COLUMNS)
    if "G" in metrics.names:
        columns.append(("G (grid)", "grid_G", "3"))
    if metrics.grid:
        columns.append((f"{metric_label(key)}, grid", f"grid_{key}", metric_kind(key)))
    columns += [(f"{metric_label(n)}, off grid", f"offgrid_{n}", metric_kind(n)) for n in metrics.names if n != "G"]
    if metrics.grid:
        columns.append(COVERED)
    return [*columns, *AFTER_COLUMNS]


def method_table(comparison: Comparison, columns: Sequence[Column] | None = None) -> str:
    """Markdown: per method, the final values (mean ± std over seeds; ``columns``, default :func:`final_columns`)
    and why the runs stopped."""
    columns = final_columns(comparison) if columns is None else list(columns)
    rows = []
    for method, runs in comparison.runs.items():
        reasons: dict[str, int] = {}
        for r in runs:
            reasons[str(r.summary.get("stop_reason"))] = reasons.get(str(r.summary.get("stop_reason")), 0) + 1
        cells = [_cell([final_value(r, k) for r in runs], kind) for _, k, kind in columns]
        rows.append([f"`{method}`", str(len(runs)), *cells, ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))])
    return _markdown(["method", "runs", *(c[0] for c in columns), "stopped by"], rows, text_last=True)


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
        row = {f"G ≥ {g:g}": [first_reached(r.history, "grid/G", g, budget=budget) for r in runs] for g in g_levels}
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
    cells = [
        [f"`{m}`", *(_reached_cell(row[lv], kind) if lv in row else "–" for lv in levels)] for m, row in rows.items()
    ]
    return _markdown(["method", *levels], cells)


def _level_name(level: float, key: str) -> str:
    return f"≤ {level:g}{' mm' if key.endswith('_mm') else ''}"


def speed_rows(
    comparison: Comparison, levels: Sequence[float], key: str = "offgrid/position_error_mm"
) -> dict[str, dict[str, tuple[list[float | None], list[float | None]]]]:
    """Per method and level, (T, wall seconds) of each seed at the first step where ``key`` fell to the level."""
    return {
        method: {
            _level_name(level, key): (
                [first_reached(r.history, key, level, below=True, budget="net/weight_updates") for r in runs],
                [first_reached(r.history, key, level, below=True, budget="time/wall") for r in runs],
            )
            for level in levels
        }
        for method, runs in comparison.runs.items()
    }


def _speed_cell(ts: Sequence[float | None], walls: Sequence[float | None]) -> str:
    got = [(t, w) for t, w in zip(ts, walls) if t is not None and math.isfinite(t)]
    if not got:
        return "not reached"
    t_mean = statistics.fmean(t for t, _ in got)
    w_mean = statistics.fmean(w for _, w in got if w is not None)
    cell = f"{t_mean:.2e} ({w_mean:.0f} s)"
    return cell if len(got) == len(ts) else f"{cell} ({len(got)}/{len(ts)})"


def speed_table(comparison: Comparison, levels: Sequence[float], key: str = "offgrid/position_error_mm") -> str:
    """Markdown: weight modifications T (wall seconds in brackets) to first reach each off-grid error level.

    Cells are means over the seeds that reached the level ("(k/n)" when only k of n did). T counts one
    weight modification per weight and training example presented (the paper's measure); the wall
    time depends on the machine and its load, and is given only beside it. A method that counts no T
    (the scikit-learn peers and the GP: no weight modifications of ours) has "–" in every cell, not
    "not reached"."""
    rows = []
    for method, row in speed_rows(comparison, levels, key).items():
        counted = any(r.get("net/weight_updates") is not None for run in comparison.runs[method] for r in run.history)
        rows.append([f"`{method}`", *(_speed_cell(*row[n]) if counted else "–" for n in row)])
    return _markdown(["method", *(_level_name(level, key) for level in levels)], rows)


# ------------------------------------------------------------------------- queries to reach a level
@dataclass(frozen=True)
class Reach:
    """The queries each method needed to reach one error level, and their ratio to a reference method's."""

    level: float  # the error level: ``factor`` x the reference's final error (mean over its seeds)
    reference: str
    queries: dict[str, list[float | None]]  # per method, each seed's queries to first reach the level (None: never)

    def mean(self, method: str) -> float:
        """The mean queries of the seeds of ``method`` that reached the level (NaN: none did)."""
        return mean_std(self.queries[method])[0]

    def ratio(self, method: str) -> float:
        """Mean queries of ``method`` / mean queries of the reference to the level (NaN if either never got there);
        below 1: it needed fewer."""
        return self.mean(method) / self.mean(self.reference)


def reach_rows(
    comparison: Comparison,
    reference: str,
    factor: float = 2.0,
    key: str | None = None,
    budget: str = "search/queries",
) -> Reach:
    """The queries (``budget``) each method of ``comparison`` needs to first reach ``factor`` x the final error
    ``key`` (default the comparison's objective) of ``reference``, its mean over seeds: the level is one the
    reference itself reaches, so every ratio is read at an error both can get to.

    The effect of dimension compares ``Reach.ratio`` of self-teaching against random picks from the box
    (the reference) on a task of three inputs and on its twin of six."""
    key = key or objective(comparison)
    if reference not in comparison.runs:
        raise ValueError(f"reach: no runs of the reference {reference!r}; the methods are {sorted(comparison.runs)}")
    finals = [r.history[-1].get(key) for r in comparison.runs[reference] if r.history]
    level = factor * mean_std(finals)[0]
    queries = {
        m: [first_reached(r.history, key, level, below=True, budget=budget) for r in runs]
        for m, runs in comparison.runs.items()
    }
    return Reach(level, reference, queries)


def reach_table(reach: Reach, unit: str = "mm") -> str:
    """Markdown: per method, the queries to first reach ``reach.level`` (mean ± std over the seeds that did,
    "(k/n)") and the ratio of its mean to the reference's."""
    rows = []
    for method, values in reach.queries.items():
        ratio = reach.ratio(method)
        rows.append([f"`{method}`", _reached_cell(values, "int"), _fmt(ratio, "3") if math.isfinite(ratio) else "–"])
    head = ["method", f"queries to ≤ {reach.level:.1f} {unit}".rstrip(), f"÷ `{reach.reference}`"]
    return _markdown(head, rows)
