"""A metric of finished runs at equal label budgets, mean ± std over seeds, as a Markdown table.

Any task: give the run directories (or folders holding them) and the record key to read, for
example the two-spirals comparison of docs/REPRODUCTION.md §4:

    python scripts/budget_table.py outputs/spirals_cmp --key offgrid/accuracy --budgets 51 101 201 401

Finished runs (summary.json and config.yaml; found and read as ``selfteach-compare`` finds them,
:func:`selfteach.analysis.runs.load_comparison`) are grouped by their ``name``; a group's row holds, per
budget, the key's value at the last step whose labelled count (``search/labelled``) was within the budget
(:func:`selfteach.analysis.tables.value_at`), then the hidden units and labels at the end. A run that
never spent a budget leaves it out.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from selfteach.analysis.runs import MethodRun, load_comparison
from selfteach.analysis.tables import mean_std, value_at


def runs_by_name(paths: list[str]) -> dict[str, list[MethodRun]]:
    """The finished runs (summary.json and config.yaml, :func:`selfteach.analysis.sweeps.find_runs`) under
    ``paths``, grouped by their config's ``name``."""
    groups: dict[str, list[MethodRun]] = {}
    for p in map(Path, paths):
        if not p.exists():
            raise SystemExit(f"error: no such folder '{p}'")
        for name, runs in load_comparison(p).runs.items():
            groups.setdefault(name, []).extend(runs)
    if not groups:
        raise SystemExit(f"error: no finished run directory (summary.json and config.yaml) under {paths}")
    return groups


def _cell(values: list[float], digits: int) -> str:
    mean, std = mean_std(values)  # over the finite values, as selfteach-compare's tables
    return "—" if not math.isfinite(mean) else f"{mean:.{digits}f} ± {std:.{digits}f}"


def table(groups: dict[str, list[MethodRun]], key: str, budgets: list[int], digits: int = 3) -> str:
    head = ["run", "seeds", *(f"{key} at {b} labels" for b in budgets), "hidden units at the end", "labels at the end"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, runs in sorted(groups.items()):
        histories = [r.history for r in runs if r.history]
        for run, history in zip(runs, histories):  # value_at reads the stop reason from the last record
            history[-1] = {**history[-1], "stop_reason": run.summary.get("stop_reason")}
        cells = [_cell([value_at(h, key, b) for h in histories], digits) for b in budgets]
        hidden = _cell([h[-1].get("net/hidden") for h in histories], 1)
        labels = _cell([h[-1].get("search/labelled") for h in histories], 0)
        lines.append("| " + " | ".join([name, str(len(histories)), *cells, hidden, labels]) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+", help="run directories, or folders holding them")
    parser.add_argument("--key", default="offgrid/position_error_mm", help="the record key (metrics.jsonl)")
    parser.add_argument("--budgets", nargs="+", type=int, default=[11, 51, 101, 151, 251])
    parser.add_argument("--digits", type=int, default=3)
    args = parser.parse_args(argv)
    print(table(runs_by_name(args.paths), args.key, args.budgets, args.digits))
    return 0


if __name__ == "__main__":
    sys.exit(main())
