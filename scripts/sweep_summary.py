"""Print one table of a sweep: the parameters that vary between its runs and their final metrics.

Usage: python scripts/sweep_summary.py <sweep dir> [--csv out.csv] [--sort objective] [--descending]

Reads every run directory (summary.json + config.yaml) under the sweep directory, recursively: a
basic, joblib, submitit or ray multirun, an Optuna search, or a folder of several. Best run first:
by default the objective, the mean off-grid position error in mm, lowest first.
"""

import argparse
import sys

from selfteach.analysis.sweeps import DEFAULT_METRICS, sweep_table


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir", help="a multirun sweep directory (or any folder of run dirs)")
    parser.add_argument("--csv", help="also write every run's varying parameters and summary fields here")
    parser.add_argument("--sort", default="objective", help="summary field or config key (default: objective)")
    parser.add_argument("--descending", action="store_true", help="largest first, e.g. with --sort grid_G")
    parser.add_argument(
        "--metrics", default=",".join(DEFAULT_METRICS), help="comma-separated summary fields for the printed table"
    )
    args = parser.parse_args()
    try:
        table = sweep_table(args.sweep_dir, args.sort, args.descending, args.metrics.split(","))
    except (FileNotFoundError, KeyError) as error:
        print(f"sweep_summary: {error.args[0]}", file=sys.stderr)
        return 2
    if not table.runs:
        print(f"sweep_summary: no run directory (summary.json + config.yaml) under {args.sweep_dir}", file=sys.stderr)
        return 1
    print(table.to_text())
    if args.csv:
        print(f"wrote {table.write_csv(args.csv)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
