"""A metric of finished runs at equal label budgets, mean ± std over seeds, as a Markdown table.

Any task: give the run directories (or folders holding them) and the record key to read, for
example the two-spirals comparison of docs/TASKS.md:

    python scripts/budget_table.py outputs/spirals_cmp --key offgrid/accuracy --budgets 51 101 201 401

Runs are grouped by their ``name`` (config.yaml); a group's row holds, per budget, the key's value at
the last step whose labelled count (``search/labelled``) was within the budget (selfteach.analysis.report.
value_at), then the hidden units and labels at the end. A run that never spent a budget leaves it out.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from pathlib import Path

from selfteach.analysis.report import mean_std, value_at


def run_dirs(paths: list[str]) -> list[Path]:
    """Every folder under ``paths`` (or given) that holds a metrics.jsonl and a config.yaml."""
    out = []
    for p in map(Path, paths):
        if not p.exists():
            raise SystemExit(f"error: no such folder '{p}'")
        out += sorted(m.parent for m in p.rglob("metrics.jsonl") if (m.parent / "config.yaml").is_file())
    if not out:
        raise SystemExit(f"error: no run directory (metrics.jsonl and config.yaml) under {paths}")
    return out


def _name(run: Path) -> str:
    for line in (run / "config.yaml").read_text().splitlines():
        if line.startswith("name:"):
            return line.split(":", 1)[1].strip()
    return run.name


def _cell(values: list[float], digits: int) -> str:
    mean, std = mean_std(values)  # over the finite values, as selfteach-compare's tables
    return "—" if not math.isfinite(mean) else f"{mean:.{digits}f} ± {std:.{digits}f}"


def table(runs: list[Path], key: str, budgets: list[int], digits: int = 3) -> str:
    groups: dict[str, list[list[dict]]] = defaultdict(list)
    for run in runs:
        history = [json.loads(x) for x in (run / "metrics.jsonl").read_text().splitlines() if x.strip()]
        summary = run / "summary.json"
        if history and summary.is_file():  # value_at reads the stop reason from the last record
            history[-1] = {**history[-1], "stop_reason": json.loads(summary.read_text()).get("stop_reason")}
        groups[_name(run)].append(history)
    head = ["run", "seeds", *(f"{key} at {b} labels" for b in budgets), "hidden units at the end", "labels at the end"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, histories in sorted(groups.items()):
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
    print(table(run_dirs(args.paths), args.key, args.budgets, args.digits))
    return 0


if __name__ == "__main__":
    sys.exit(main())
