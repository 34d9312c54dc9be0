"""The README's main job (``make train``, rvm1) under another adaptation schedule against today's, side by side.

    python probes/probe_schedule.py --seeds 0 1 2 3 4 --set adaptation.step_iterations=200

For each seed the job runs twice, one process after the other, the order alternating from seed to seed
(so that a machine's drift falls on both): as configured, and with the ``--set`` overrides. It prints
the headline table of each (``selfteach.analysis.bench.headline_table``: h, |D| / labelled, T,
off-grid mm, ...) and the learning time, the runs' own phase timers (``time_adaptation`` and the
run's wall time), summed over the seeds, new against old. Run it at normal priority: a timing.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from selfteach.analysis.bench import PACKAGE_PARENT, headline_command, headline_figures, headline_table


def run(seed: int, out: Path, overrides: list[str]) -> dict:
    cmd = headline_command(seed, out, sys.executable) + overrides
    env = {**os.environ, "PYTHONPATH": str(PACKAGE_PARENT)}
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=PACKAGE_PARENT, env=env)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
    summary = json.loads((out / "summary.json").read_text())
    return {
        "seed": seed,
        **headline_figures(summary),
        "adaptation_s": summary["time_adaptation"],
        "process_s": time.perf_counter() - start,
    }


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE", help="the new schedule's overrides")
    args = parser.parse_args(argv)
    rows = {"old": [], "new": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i, seed in enumerate(args.seeds):
            order = [("old", []), ("new", args.set)]
            for name, overrides in order[::-1] if i % 2 else order:
                rows[name].append(run(seed, Path(tmp) / f"{name}{i}_seed{seed}", overrides))
    for name in ("old", "new"):
        print(f"\n## {name}: +experiment=rvm1 {' '.join(args.set) if name == 'new' else ''}\n")
        print(headline_table(rows[name]))
    print()
    for key in ("adaptation_s", "wall_time"):
        old, new = (sum(r[key] for r in rows[n]) for n in ("old", "new"))
        ratios = [n[key] / o[key] for o, n in zip(rows["old"], rows["new"])]
        print(
            f"{key}: old {old:.1f} s, new {new:.1f} s over the seeds: {new / old:.2f}x (per seed median {statistics.median(ratios):.2f}x)"
        )
    return rows


if __name__ == "__main__":
    main()
