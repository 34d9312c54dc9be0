"""The benchmark table (docs/BENCHMARKS.md), or the README's headline over seeds: the command over
:mod:`selfteach.analysis.bench`, where the rows and what each measures are described.

Usage: python scripts/bench.py [--quick] [--json PATH] [--e2e-seconds 60] [--no-sweep] [--no-sklearn]
       python scripts/bench.py --table PATH             (the table of an earlier --json file)
       python scripts/bench.py --headline 0 1 2 3 4 [--json PATH]   (make train per seed, and the band)
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from selfteach.analysis import bench
from selfteach.cli import compose_settings


def main(argv: list[str] | None = None) -> dict | list:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a few seconds: small sizes, the smoke run")
    parser.add_argument("--json", type=Path, help="also write the figures here")
    parser.add_argument("--e2e-seconds", type=float, default=60.0, help="the rvm1 run's stopping.max_seconds")
    parser.add_argument("--no-sweep", action="store_true", help="leave out the 4-job sweep")
    parser.add_argument("--no-sklearn", action="store_true", help="leave out the scikit-learn rows (no peers extra)")
    parser.add_argument("--table", type=Path, help="print the table of an earlier --json file and stop")
    parser.add_argument("--headline", type=int, nargs="+", metavar="SEED", help="run make train for these seeds")
    args = parser.parse_args(argv)
    if args.table:
        r = json.loads(args.table.read_text())
        print(bench.table(r))
        return r
    with tempfile.TemporaryDirectory() as tmp:
        if args.headline:
            r = bench.headline(args.headline, Path(tmp))
            print(bench.headline_table(r))
        else:
            settings = compose_settings(bench.end_to_end_overrides(args.quick, args.e2e_seconds))
            command = " ".join([Path(sys.argv[0]).name, *(sys.argv[1:] if argv is None else argv)])
            r = bench.measure(
                args.quick,
                Path(tmp),
                settings,
                with_sweep=not args.no_sweep,
                with_sklearn=not args.no_sklearn,
                command=command,
            )
            print(bench.table(r))
    if args.json:
        args.json.write_text(json.dumps(r, indent=2))
    return r


if __name__ == "__main__":
    main()
