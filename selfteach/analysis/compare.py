"""``selfteach-compare``: self-teaching against its baselines over several seeds, at equal label budgets.

The paper claims that a network taught by examples it creates itself converges faster and
generalizes better than conventional learning. :func:`main` runs a comparison sweep (the task's
methods and budgets from ``configs/comparison/<task>.yaml``, :mod:`selfteach.analysis.methods`; the
commands, :mod:`selfteach.analysis.launch`) and writes its report (:mod:`selfteach.analysis.report`), or
with ``--from`` only rebuilds the report of a sweep that ran. Also ``scripts/compare.py`` and
``python -m selfteach.analysis.compare``.
"""

from __future__ import annotations

import argparse
import dataclasses
import shlex
import sys
import time
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path

from .launch import DEFAULT_SEEDS, QUICK_SEEDS, launcher_config, launchers, run_sweep
from .methods import budget_runs, choose_methods, choose_peers, comparison_tasks, task_comparison
from .peers import is_peer
from .report import write_report

__all__ = ["USAGE", "usage", "main"]


USAGE = """Compare self-teaching with its baselines over seeds at equal label budgets; a Markdown report and figures.

Usage:
  selfteach-compare                      # the default set (5 methods) x 5 seeds, to 251 labels: about 10 min
  selfteach-compare --methods all        # every method of the task's comparison (rvm1: 22; its 15 with a teacher about 70 min)
  selfteach-compare --quick              # smoke-sized, 2 seeds, about a minute
  selfteach-compare --from <sweep dir>   # only rebuild report.md / comparison.png
  selfteach-compare --seeds 3 --methods rvm1,rvm1_random stopping.max_labels=101
  selfteach-compare --peers              # and the task's default peers (pip install -e '.[peers]'); --peers all
  selfteach-compare --methods rvm1_reach,skactiveml_random,skactiveml_gsi_std   # peers by name
  selfteach-compare task=spirals         # another task's comparison ({tasks}), its own metric
  selfteach-compare --sweep-dir DIR --resume   # finish a comparison cut short: only the runs without summary.json
  selfteach-compare task=rvm1_lessons --seeds 0,1,2 --budgets 51,101   # learning without a teacher, at equal movements
  selfteach-compare --launcher ray       # on Ray (pip install -e '.[cluster]'); hydra.launcher.* overrides go with it
  selfteach-compare --launcher slurm hydra.launcher.partition=cpu   # on Slurm, via submitit
The methods, budgets and default set of each task are configs/comparison/<task>.yaml. Extra key=value
arguments go to every run (after the budget, so they win); task=<name> picks the comparison.
"""


def usage() -> str:
    """:data:`USAGE` with the tasks that have a comparison: the files of ``configs/comparison/``, read now."""
    return USAGE.replace("{tasks}", ", ".join(comparison_tasks()))


def _seeds(text: str) -> list[int]:
    """``--seeds``: N (seeds 0..N-1) or the seeds themselves, comma-separated."""
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"a number of seeds or seeds comma-separated (5,6,7), got {text!r}") from None
    if not values or any(v < 0 for v in values) or (len(values) == 1 and "," not in text and values[0] < 1):
        raise argparse.ArgumentTypeError(f"a number of seeds (at least 1) or seeds >= 0, got {text!r}")
    return list(range(values[0])) if len(values) == 1 and "," not in text else list(dict.fromkeys(values))


def _budgets(text: str) -> tuple[int, ...]:
    """``--budgets``: the budgets, comma-separated, each a positive whole number (sorted)."""
    try:
        values = sorted({int(v) for v in text.split(",") if v.strip()})
    except ValueError:
        raise argparse.ArgumentTypeError(f"budgets are whole numbers, comma-separated (51,101), got {text!r}") from None
    if not values or values[0] < 1:
        raise argparse.ArgumentTypeError(f"budgets are whole numbers >= 1, comma-separated, got {text!r}")
    return tuple(values)


def main(argv: Sequence[str] | None = None) -> int:
    """``selfteach-compare``: run a comparison sweep (or read one back) and write its report; the exit status."""
    p = argparse.ArgumentParser(
        prog="selfteach-compare",
        description=USAGE.splitlines()[0],
        epilog=usage(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("overrides", nargs="*", help="key=value overrides for every run")
    p.add_argument(
        "--seeds",
        type=_seeds,
        help=f"N: seeds 0..N-1 (default {DEFAULT_SEEDS}; --quick {QUICK_SEEDS}); or the seeds, comma-separated: 5,6,7",
    )
    p.add_argument(
        "--budgets",
        type=_budgets,
        help="the budgets, comma-separated, in place of the comparison's (configs/comparison/<task>.yaml: "
        "label_budgets; the last is the runs' budget, or each a run of its own where runs_per_budget)",
    )
    p.add_argument(
        "--methods",
        help="experiment configs or peers, comma-separated; all: every method of the task's comparison "
        "(default: the task's default set, configs/comparison/<task>.yaml)",
    )
    p.add_argument(
        "--peers",
        nargs="?",
        const="default",
        default="",
        help="also run peers (selfteach/analysis/peers.py, gp.py), comma-separated; alone: the task's default "
        "peers; all: every peer",
    )
    p.add_argument("--quick", action="store_true", help="smoke-sized budgets, for trying the pipeline")
    p.add_argument(
        "--jobs",
        type=int,
        help="multiruns at once (the longest first), default 2; with --launcher 1 (the launcher runs each one's jobs)",
    )
    p.add_argument(
        "--launcher",
        help=f"run on a Hydra launcher of the sweeps (configs/hydra/launcher/: {', '.join(launchers())}; ray, slurm "
        "for short); hydra/launcher=<name> as an override does the same",
    )
    p.add_argument("--sweep-dir", help="where the runs go (default multirun/compare/<time>)")
    p.add_argument("--from", dest="source", help="an existing sweep dir: only rebuild its report")
    p.add_argument("--resume", action="store_true", help="with --sweep-dir: run only the runs that did not finish")
    p.add_argument("--progress", type=float, default=60.0, help="seconds between progress lines (default 60)")
    args = p.parse_args(argv)
    tasks = [o.partition("=")[2] for o in args.overrides if o.startswith("task=")]
    if args.source:
        try:
            spec = task_comparison(tasks[-1]) if tasks else None
        except ValueError as err:
            p.error(str(err))
        print(f"wrote {write_report(args.source, command=None, spec=spec)}")
        return 0
    if args.resume and not args.sweep_dir:
        p.error("--resume needs --sweep-dir (the comparison to finish)")
    overrides = [o for o in args.overrides if not o.startswith("task=")]  # the comparison's task, not a run's
    named = [o.partition("=")[2] for o in overrides if o.startswith("hydra/launcher=")]
    overrides = [o for o in overrides if not o.startswith("hydra/launcher=")]  # the launcher goes once, last
    try:
        launcher = launcher_config(args.launcher or named[-1]) if args.launcher or named else None
    except ValueError as err:
        p.error(str(err))
    jobs = args.jobs if args.jobs is not None else 1 if launcher else 2
    try:
        spec = task_comparison(tasks[-1] if tasks else "rvm1")
    except ValueError as err:
        p.error(str(err))
    if args.budgets:
        spec = dataclasses.replace(spec, label_budgets=args.budgets)
    seeds = args.seeds or range(QUICK_SEEDS if args.quick else DEFAULT_SEEDS)
    sweep_dir = Path(
        args.sweep_dir or f"multirun/compare{'_quick' if args.quick else ''}/{datetime.now():%Y-%m-%d_%H-%M-%S}"
    )
    try:
        names = choose_methods(spec, args.methods)
        peers = list(dict.fromkeys([m for m in names if is_peer(m)] + choose_peers(spec, args.peers or "")))
    except ValueError as err:
        p.error(str(err))
    if (peers or args.peers) and not spec.peers:
        p.error(f"task={spec.task}'s comparison names no peers (configs/comparison/{spec.task}.yaml: peers)")
    methods = [m for m in names if not is_peer(m)]
    runs, run_spec = methods, spec
    if spec.runs_per_budget:  # one method a budget: each budget a run of its own
        run_spec = budget_runs(spec, methods, spec.quick_budgets() if args.quick else spec.label_budgets)
        runs = list(run_spec.methods)
    start = time.perf_counter()
    rc = run_sweep(
        sweep_dir, runs, peers, seeds, overrides, jobs, args.quick, run_spec, args.resume, args.progress, launcher
    )
    seconds = time.perf_counter() - start
    if rc != 0:
        print(f"compare: the sweep failed (exit {rc}); a report of the runs that finished follows", file=sys.stderr)
    argv = sys.argv[1:] if argv is None else list(argv)
    report = write_report(
        sweep_dir,
        command=" ".join(shlex.quote(a) for a in ["selfteach-compare", *argv]),
        sweep_seconds=seconds,
        spec=spec,
    )
    print(f"{seconds / 60:.1f} min; wrote {report}")
    return rc


if __name__ == "__main__":  # python -m selfteach.analysis.compare, as the console script selfteach-compare
    sys.exit(main())
