"""The lessons tables of docs/REPRODUCTION.md §9 (learning without a teacher), now comparisons of ``selfteach-compare``.

A thin alias kept for the commands the docs give: each arm's rows are ``configs/comparison/<arm>_lessons.yaml``
(rvm1_lessons, planar3_free_lessons, planar3_lessons), each budget of movements a run of its own, and the
table is the report's first (``<out>/report.md``). The options map onto selfteach-compare's:

    python scripts/lessons_table.py --arm planar3 --seeds 0 1 2 --budgets 101 251 --only planar3_movement --out DIR
    selfteach-compare task=planar3_lessons --seeds 0,1,2 --budgets 101,251 --methods planar3_movement \\
        --sweep-dir DIR --resume --jobs 1

(a run already finished in ``--out`` is kept, as before: ``--resume``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from selfteach.analysis.compare import main as compare  # noqa: E402


def arguments(argv: list[str] | None = None) -> list[str]:
    """selfteach-compare's arguments for lessons_table's."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--budgets", type=int, nargs="+", help="default: the comparison's (label_budgets)")
    p.add_argument("--out", type=Path, default=Path("outputs/lessons"))
    p.add_argument("--arm", choices=["rvm1", "planar3_free", "planar3"], default="rvm1")
    p.add_argument("--only", nargs="+", metavar="ROW", help="only these rows (the comparison's method names)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time")
    a = p.parse_args(argv)
    seeds = ",".join(str(s) for s in a.seeds) + ("," if len(a.seeds) == 1 else "")  # a list, not a count
    out = [f"task={a.arm}_lessons", "--seeds", seeds, "--jobs", str(a.jobs)]
    out += ["--sweep-dir", str(a.out), "--resume"]
    if a.budgets:
        out += ["--budgets", ",".join(str(b) for b in a.budgets)]
    if a.only:
        out += ["--methods", ",".join(a.only)]
    return out


if __name__ == "__main__":
    sys.exit(compare(arguments()))
