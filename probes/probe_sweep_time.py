"""Where a comparison's wall time goes: its runs' spans, the cores' idle time, and the two launch orders replayed.

    python probes/probe_sweep_time.py SWEEP_DIR [SWEEP_DIR ...] [--jobs 2] [--runs]

For each sweep directory (a finished ``selfteach-compare`` run): the sum of its runs' wall times (each run's
own clock, ``summary.json``), the time from the first run's start (its ``.hydra/config.yaml``) to the last
run's end (its ``summary.json``), the lower bound (the sum over ``jobs``) and the idle core time inside that
span. Then the same runs' wall times replayed through two launch orders, as list scheduling on ``jobs``
slots with no start-up cost: the up-front methods' multiruns one after the other behind the label-budget
multirun (each multirun's runs in their Hydra order, a new multirun only when the last one has ended), and
one multirun per method (or run of its seeds), longest first by the comparison file's ``seconds``
(``selfteach.analysis.launch.sweep_jobs``). The replay isolates the order from the machine's load.
(docs/BENCHMARKS.md, "The comparison's wall time")
"""

from __future__ import annotations

import argparse
import heapq
import json
import statistics
from pathlib import Path

from selfteach.analysis.launch import sweep_jobs
from selfteach.analysis.methods import task_comparison


def runs_of(sweep: Path) -> list[dict]:
    """Every finished run of ``sweep``: name, method, seed, start and end (file times) and its own wall time."""
    out = []
    for run in sorted(sweep.iterdir()):
        summary = run / "summary.json"
        started = run / ".hydra" / "config.yaml"
        if not summary.is_file() or not started.is_file():
            continue
        method, _, seed = run.name.rpartition("_seed")
        out.append(
            {
                "name": run.name,
                "method": method,
                "seed": int(seed),
                "start": started.stat().st_mtime,
                "end": summary.stat().st_mtime,
                "wall": float(json.loads(summary.read_text())["wall_time"]),
            }
        )
    return out


def list_schedule(batches: list[list[float]], jobs: int) -> float:
    """The makespan of ``batches`` run one after another, each batch's items in order on ``jobs`` slots
    (the next item to the first slot that frees)."""
    now = 0.0
    for items in batches:
        slots = [now] * jobs
        heapq.heapify(slots)
        for seconds in items:
            heapq.heappush(slots, heapq.heappop(slots) + seconds)
        now = max(slots)
    return now


def replay(runs: list[dict], jobs: int) -> tuple[float, float]:
    """The makespans of the same runs in the old order (three multiruns) and the new (one per method, longest first)."""
    spec = task_comparison("rvm1")
    runs = sorted(runs, key=lambda r: r["start"])  # the old order is the order they started in
    wall = {(r["method"], r["seed"]): r["wall"] for r in runs}
    methods = list(dict.fromkeys(r["method"] for r in runs))
    seeds = sorted({r["seed"] for r in runs})
    if len(wall) != len(methods) * len(seeds):
        raise SystemExit("the replay needs every method's every seed finished")
    budgeted = [r["wall"] for r in runs if r["method"] not in spec.up_front]
    old = [budgeted] + [[wall[m, s] for s in seeds] for m in methods if m in spec.up_front]
    chunks = []
    for _, cmd in sweep_jobs("DIR", methods, seeds, jobs=jobs, spec=spec):
        method = cmd[cmd.index("--multirun") + 1].removeprefix("+experiment=")
        group = [int(s) for s in cmd[cmd.index("--multirun") + 2].removeprefix("seed=").split(",")]
        chunks.append(sum(wall[method, s] for s in group))  # a chunk's runs follow one another in one process
    return list_schedule(old, jobs), list_schedule([chunks], jobs)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweeps", nargs="+", type=Path)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--runs", action="store_true", help="also every run's start, end and wall time")
    args = p.parse_args()
    for sweep in args.sweeps:
        runs = runs_of(sweep)
        if not runs:
            print(f"{sweep}: no finished runs")
            continue
        t0, t1 = min(r["start"] for r in runs), max(r["end"] for r in runs)
        total = sum(r["wall"] for r in runs)
        busy = sum(r["end"] - r["start"] for r in runs)
        span = t1 - t0
        print(f"{sweep}: {len(runs)} runs")
        print(f"  sum of the runs' wall times   {total / 60:6.2f} min  (/{args.jobs} = {total / args.jobs / 60:.2f})")
        print(f"  first start to last end       {span / 60:6.2f} min")
        print(f"  idle core time in that span   {(args.jobs * span - busy) / 60:6.2f} min")
        old, new = replay(runs, args.jobs)
        print(f"  replayed: three multiruns     {old / 60:6.2f} min;  one a method, longest first {new / 60:6.2f} min")
        for method in dict.fromkeys(r["method"] for r in runs):
            walls = [r["wall"] for r in runs if r["method"] == method]
            print(f"    {method:22s} median {statistics.median(walls):6.1f} s  sum {sum(walls):6.1f} s")
        if args.runs:
            for r in sorted(runs, key=lambda r: r["start"]):
                print(f"    {r['start'] - t0:7.1f} {r['end'] - t0:7.1f} {r['wall']:6.1f}  {r['name']}")


if __name__ == "__main__":
    main()
