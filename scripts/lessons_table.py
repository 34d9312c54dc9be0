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

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from selfteach.analysis.compare import main as compare  # noqa: E402
from selfteach.analysis.lessons import lessons_table_arguments  # noqa: E402

if __name__ == "__main__":
    sys.exit(compare(lessons_table_arguments()))
