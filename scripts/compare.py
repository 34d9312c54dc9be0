"""Compare self-teaching with its baselines over seeds: one multirun, then a Markdown report and a figure.

Usage:
  python scripts/compare.py                      # every method x 5 seeds, to 251 labels each
  python scripts/compare.py --quick              # smoke-sized, 2 seeds, about a minute
  python scripts/compare.py --from <sweep dir>   # only rebuild report.md / comparison.png
  python scripts/compare.py --seeds 3 --methods rvm1,rvm1_random stopping.max_labels=101
Extra key=value arguments go to every run (after the budget, so they win).
"""

import argparse
import shlex
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

from selfteach import compare


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("overrides", nargs="*", help="key=value overrides for every run")
    p.add_argument("--seeds", type=int, help=f"seeds 0..N-1 (default {compare.DEFAULT_SEEDS}; --quick {compare.QUICK_SEEDS})")
    p.add_argument("--methods", default=",".join(compare.METHODS), help="experiment configs, comma-separated")
    p.add_argument("--quick", action="store_true", help="smoke-sized budgets, for trying the pipeline")
    p.add_argument("--jobs", type=int, default=2, help="runs at once (joblib launcher), default 2")
    p.add_argument("--sweep-dir", help="where the runs go (default multirun/compare/<time>)")
    p.add_argument("--from", dest="source", help="an existing sweep dir: only rebuild its report")
    args = p.parse_args()
    if args.source:
        print(f"wrote {compare.write_report(args.source, command=None)}")
        return 0
    seeds = range(args.seeds or (compare.QUICK_SEEDS if args.quick else compare.DEFAULT_SEEDS))
    sweep_dir = Path(args.sweep_dir or f"multirun/compare{'_quick' if args.quick else ''}/{datetime.now():%Y-%m-%d_%H-%M-%S}")
    commands = compare.sweep_commands(sweep_dir.resolve(), args.methods.split(","), seeds, args.overrides, args.jobs,
                                      quick=args.quick)
    start = time.perf_counter()
    rc = 0
    for cmd in commands:
        print(" ".join(shlex.quote(c) for c in cmd), flush=True)
        rc = subprocess.run(cmd, cwd=compare.ROOT).returncode or rc
    seconds = time.perf_counter() - start
    if rc != 0:
        print(f"compare: the sweep failed (exit {rc}); a report of the runs that finished follows", file=sys.stderr)
    report = compare.write_report(sweep_dir, command=" ".join(shlex.quote(a) for a in ["python", *sys.argv]),
                                  sweep_seconds=seconds)
    print(f"{seconds / 60:.1f} min; wrote {report}")
    return rc


if __name__ == "__main__":
    sys.exit(main())
