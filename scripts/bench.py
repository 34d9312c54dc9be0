"""The benchmark table (docs/BENCHMARKS.md), or the README's headline over seeds: the command over
:mod:`selfteach.analysis.bench`, where the rows and what each measures are described.

Usage: python scripts/bench.py [--quick] [--json PATH] [--e2e-seconds 60] [--no-sweep] [--no-sklearn]
                                [--rows time_to_accuracy,random] [--figures DIR]
       python scripts/bench.py --table PATH [--figures DIR]   (the table of an earlier --json file)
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
    parser.add_argument(
        "--rows",
        type=lambda text: [name.strip() for name in text.split(",") if name.strip()],
        help=f"only these rows, comma-separated, of: {', '.join(bench.ROWS)}",
    )
    parser.add_argument(
        "--figures", type=Path, help="draw the figures here (time_to_accuracy.png: error against seconds)"
    )
    parser.add_argument("--table", type=Path, help="print the table of an earlier --json file and stop")
    parser.add_argument("--headline", type=int, nargs="+", metavar="SEED", help="run make train for these seeds")
    args = parser.parse_args(argv)
    if args.table:
        r = json.loads(args.table.read_text())
        print(bench.table(r))
        draw(r, args.figures)
        return r
    with tempfile.TemporaryDirectory() as tmp:
        if args.headline:
            r = bench.headline(args.headline, Path(tmp))
            print(bench.headline_table(r))
        else:
            if args.rows is not None and (unknown := [name for name in args.rows if name not in bench.ROWS]):
                parser.error(f"--rows: unknown rows {unknown}; the rows are {', '.join(bench.ROWS)}")
            e2e = args.rows is None or "end_to_end" in args.rows
            settings = compose_settings(bench.end_to_end_overrides(args.quick, args.e2e_seconds)) if e2e else None
            command = " ".join([Path(sys.argv[0]).name, *(sys.argv[1:] if argv is None else argv)])
            r = bench.measure(
                args.quick,
                Path(tmp),
                settings,
                with_sweep=not args.no_sweep,
                with_sklearn=not args.no_sklearn,
                command=command,
                rows=args.rows,
            )
            print(bench.table(r))
    if args.json:
        args.json.write_text(json.dumps(r, indent=2))
    if isinstance(r, dict):
        draw(r, args.figures)
    return r


def draw(r: dict, figures: Path | None) -> None:
    """The table's figures into ``figures`` (none asked for: nothing): time_to_accuracy.png where that row ran."""
    if figures is None or not r.get("time_to_accuracy"):
        return
    from selfteach.figures import figure_png

    figures.mkdir(parents=True, exist_ok=True)
    (figures / "time_to_accuracy.png").write_bytes(figure_png(bench.time_to_accuracy_figure(r["time_to_accuracy"])))


if __name__ == "__main__":
    main()
