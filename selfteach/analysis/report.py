"""A comparison's report: ``report.md``, ``comparison.json`` and the figures, from the runs of a sweep.

:func:`write_report` reads the runs (:mod:`selfteach.analysis.runs`), writes the tables
(:mod:`selfteach.analysis.tables`) under a heading each, the methods' descriptions (their experiments'
``# description:`` lines, :mod:`selfteach.analysis.methods`) and draws the figures
(:mod:`selfteach.figures`), each method in its family's style.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from .. import figures
from ..run.files import write_atomically
from . import tables
from .lessons import COLUMNS
from .methods import TaskComparison, comparison_of, method_kind, split_budget_run, task_comparison
from .runs import Comparison, add_coverage, load_comparison, metric_kind, metric_label, objective, task_metrics

__all__ = ["write_report"]

QUERIES = """The fair comparison for self-teaching, which has to find the work space by asking: queries include
the targets the teacher could not reach (no label comes back). Methods that pick from the reachable
grid are told in advance which targets the arm can reach (an oracle's pool) and never waste a query;
the `_box` methods pick from the box's whole grid (or, on a box that cannot be listed, from random
samples of it), as a user who does not know the work space would."""
REACH = """The queries each method needs to reach twice the final error of `{reference}` (its mean over seeds), and
their ratio to its own: below 1, fewer. A task of three inputs and its twin of six give the effect of dimension."""
SPEED = """The paper's other claim, measured as the paper measures time (T); the wall time beside it depends on
the machine and its load."""


BUDGET_RUNS = """Each budget is a run of its own, stopped there and fitted there on every lesson (`{key}`); after
the `/`, the share of the reference targets it reached within {mm} mm. The tables below read the runs of the
last budget."""


def _per_budget(comparison: Comparison, spec: TaskComparison) -> tuple[Comparison, dict]:
    """A comparison whose budgets are runs of their own, split: the runs of each method's last budget as a
    comparison of their own (what the other tables read), and per method and budget its runs."""
    per: dict[str, dict[int, list]] = {}
    for name, runs in comparison.runs.items():
        method, budget = split_budget_run(spec, name) or (name, -1)
        for run in runs:
            run.method = method
        per.setdefault(method, {})[budget] = runs
    order = [m for m in spec.methods if m in per] + [m for m in per if m not in spec.methods]  # the file's
    per = {m: dict(sorted(per[m].items())) for m in order}
    last = {m: at[max(at)] for m, at in per.items()}
    return Comparison(comparison.root, last, comparison.incomplete), per


def _columns(comparison: Comparison, spec: TaskComparison) -> list:
    return [*tables.final_columns(comparison), *(COLUMNS[c] for c in spec.columns)]


def _sections(
    comparison: Comparison, spec: TaskComparison, per_budget: dict | None = None
) -> list[tuple[str, str, str]]:
    """(heading, text, table) of every table of the report, in its order."""
    key = objective(comparison)
    budgets, label, arm = spec.label_budgets, metric_label(key), key.endswith("_mm")
    kind = metric_kind(key)  # millimetres to 0.1; an error rate or a value error to 0.001
    errors = tables.ERROR_LEVELS_MM if arm else ()
    # G, the paper's measure, where the task has a grid to read it on (task_metrics)
    g_levels = tables.G_LEVELS if "G" in task_metrics(comparison).names else ()

    def at(budget: str, what: str = key, form: str = kind) -> str:
        return tables.at_budget_table(comparison, budgets, key=what, budget=budget, kind=form)

    reach = []
    if spec.reach in comparison.runs:
        rows = tables.reach_rows(comparison, spec.reach, key=key)
        reach = [
            (
                f"Teacher queries to reach twice `{spec.reach}`'s final {label}",
                REACH.format(reference=spec.reach),
                tables.reach_table(rows, "mm" if arm else ""),
            )
        ]
    first = []
    if per_budget is not None:
        mm = next((r.setting("logging.coverage_mm") for runs in comparison.runs.values() for r in runs), None)
        first = [
            (
                f"Off-grid {label} (mean ± std over seeds) at equal numbers of {spec.budget_word}",
                BUDGET_RUNS.format(key=spec.budget_key, mm=f"{mm:g}" if isinstance(mm, (int, float)) else mm),
                tables.budget_table(
                    per_budget, key.replace("/", "_", 1), kind, spec.budget_word, [COLUMNS[c] for c in spec.columns]
                ),
            )
        ]
    others = [
        (
            f"Off-grid {metric_label(m)} at equal numbers of teacher queries",
            "",
            at("search/queries", f"offgrid/{m}", metric_kind(m)),
        )
        for m in spec.metrics
    ]
    return [
        *first,
        (f"Off-grid {label} at equal numbers of teacher queries", QUERIES, at("search/queries")),
        *others,
        *reach,
        (f"Off-grid {label} at equal numbers of examples labelled", "", at("search/labelled")),
        ("Final values (mean ± std over seeds)", "", tables.method_table(comparison, _columns(comparison, spec))),
        (
            "Examples labelled to first reach a level (mean ± std over the seeds that reached it)",
            "",
            tables.threshold_table(comparison, "search/labelled", g_levels=g_levels, error_levels=errors),
        ),
        (
            f"Convergence speed: weight modifications T (wall time) to first reach an off-grid {label}",
            SPEED,
            tables.speed_table(comparison, spec.speed_levels, key),
        ),
        (
            f"Off-grid {label} at equal numbers of examples trained on",
            "For the methods that label the whole grid first, this is the budget that compares.",
            at("train/size"),
        ),
        *(
            [("G (grid) at equal numbers of examples labelled", "", at("search/labelled", "grid/G", "3"))]
            if g_levels
            else []
        ),
        (
            "Weight modifications T to first reach a level",
            "",
            tables.threshold_table(comparison, "net/weight_updates", g_levels=g_levels, error_levels=errors),
        ),
    ]


def _figures(comparison: Comparison, root: Path, title: str, spec: TaskComparison) -> list[str]:
    """Draw comparison.png and learning_curves.png into ``root``; their Markdown lines."""
    key, runs = objective(comparison), comparison.histories()
    styles = figures.method_styles({m: method_kind(m) for m in runs})
    marks = {"grid/G": tables.G_LEVELS[1:4:2]}
    if key.endswith("_mm"):
        marks["grid/position_error_mm"] = tables.ERROR_LEVELS_MM[1:3]
    budgets = spec.label_budgets
    drawn = {
        "comparison.png": figures.comparison_figure(runs, title, marks, styles),
        "learning_curves.png": figures.learning_curve_figure(
            runs, key, budgets, f"off-grid {metric_label(key)}", title, styles
        ),
        # speed at equal accuracy: the seconds each run took to each error (the machine's and its load's)
        "error_seconds.png": figures.error_time_figure(
            {"every run of the comparison": runs}, key, f"off-grid {metric_label(key)}", title=title, styles=styles
        ),
    }
    for name, fig in drawn.items():
        write_atomically(root / name, figures.figure_png(fig))
    return [
        "![comparison](comparison.png)",
        "",
        "![learning curves](learning_curves.png)",
        "",
        "![error against seconds](error_seconds.png)",
        "",
    ]


def _saved(
    comparison: Comparison,
    command: str | None,
    sweep_seconds: float | None,
    spec: TaskComparison,
    per_budget: dict | None = None,
) -> dict:
    """What comparison.json keeps: the comparison's task and budgets, every run's summary and every table's
    rows, per seed."""
    key = objective(comparison)
    columns = [COLUMNS[c] for c in spec.columns]
    return {
        "task": spec.task,
        "label_budgets": list(spec.label_budgets),
        **(
            {"at_budgets": tables.budget_rows(per_budget, key.replace("/", "_", 1), columns)}
            if per_budget is not None
            else {}
        ),
        "runs": {
            m: [{"seed": r.seed, "path": str(r.path), "summary": r.summary} for r in runs]
            for m, runs in comparison.runs.items()
        },
        "labelled_to_reach": tables.threshold_rows(comparison, "search/labelled"),
        "T_to_reach": tables.threshold_rows(comparison, "net/weight_updates"),
        "objective": key,
        "offgrid_error_at_labels": tables.at_budget_rows(comparison, spec.label_budgets, key, "search/labelled"),
        "offgrid_error_at_queries": tables.at_budget_rows(comparison, spec.label_budgets, key, "search/queries"),
        "T_to_reach_offgrid": tables.speed_rows(comparison, spec.speed_levels, key),
        **(
            {"queries_to_reach": dataclasses.asdict(tables.reach_rows(comparison, spec.reach, key=key))}
            if spec.reach in comparison.runs
            else {}
        ),
        "final_columns": {
            m: {head: [tables.final_value(r, f) for r in runs] for head, f, _ in columns}
            for m, runs in comparison.runs.items()
        },
        "sweep_seconds": sweep_seconds,
        "command": command,
    }


def write_report(
    root: str | Path,
    title: str = "",
    command: str | None = None,
    sweep_seconds: float | None = None,
    figure: bool = True,
    coverage: bool = True,
    spec: TaskComparison | None = None,
) -> Path:
    """Write ``report.md``, ``comparison.json`` and (``figure``) the figures into the sweep dir ``root``.

    With ``coverage``, each history gains ``train/coverage`` (:func:`~selfteach.analysis.runs.add_coverage`;
    labels the grid once, seconds): the tables and the figure then show how fast each method's D spreads.
    """
    root = Path(root)
    comparison = load_comparison(root)
    if not comparison.runs:
        raise FileNotFoundError(f"no finished run (summary.json + config.yaml) under {root}")
    saved = root / "comparison.json"
    old = json.loads(saved.read_text()) if saved.is_file() else {}
    if command is None and sweep_seconds is None:  # a rebuild keeps how the sweep was made
        command, sweep_seconds = old.get("command"), old.get("sweep_seconds")
    if spec is None and old.get("task"):  # the comparison it was, with the budgets it ran
        spec = task_comparison(old["task"])
        if old.get("label_budgets"):
            spec = dataclasses.replace(spec, label_budgets=tuple(old["label_budgets"]))
    spec = spec or comparison_of(list(comparison.runs))
    per_budget, total = None, comparison.num_runs
    if spec.runs_per_budget:
        comparison, per_budget = _per_budget(comparison, spec)
    if coverage:
        add_coverage(comparison)
    seeds = sorted({r.seed for runs in comparison.runs.values() for r in runs})
    timing = f"; the whole sweep took {sweep_seconds / 60:.1f} min" if sweep_seconds else ""
    fitted = [r for runs in comparison.runs.values() for r in runs if any(h.get("train/final_fit") for h in r.history)]
    parts = [f"# {title or 'Self-teaching against its baselines'}", ""]
    if command:
        parts += ["Made by:", "", "```bash", command, "```", ""]
    parts += [
        f"{total} runs in `{root}`: seeds {seeds}{timing}.",
        "",
        "Budgets are hard (no run labels or asks more than it was allowed). "
        f"{len(fitted)} of the runs that a budget stopped with labelled examples still untrained made a final "
        "fit on every labelled example (`stopping.final_fit=true`, one more step at the same labels).",
        "",
        "| method | what it is |",
        "|---|---|",
        *(f"| `{m}` | {spec.describe(m)} |" for m in comparison.runs),
    ]
    for heading, text, table in _sections(comparison, spec, per_budget):
        parts += ["", f"## {heading}", "", *([text, ""] if text else []), table]
    parts.append("")
    if comparison.incomplete:
        parts += [f"Left out, no summary.json: {', '.join(str(p) for p in comparison.incomplete)}", ""]
    if figure:
        parts += _figures(comparison, root, title, spec)
    write_atomically(
        saved, json.dumps(_saved(comparison, command, sweep_seconds, spec, per_budget), indent=1, default=str)
    )
    path = root / "report.md"
    write_atomically(path, "\n".join(parts))
    return path
