"""Levenberg-Marquardt against our L-BFGS and scikit-learn's, to scikit-learn's final objective (docs/BENCHMARKS.md).

Usage: python probes/probe_lm.py [--quick] [--json PATH]      (needs `pip install -e .[peers]`: scikit-learn)

A measurement of one fit, not of the learner: the cases of the benchmark's scikit-learn rows
(:mod:`selfteach.analysis.bench`: N random picks of the RV-M1's reachable grid, the position scaled to [-1, 1], the four angles z-scored, a
3-h-4 net with linear outputs, α = 1e-4, scikit-learn's initial weights). scikit-learn's
``MLPRegressor(solver="lbfgs")`` fits first; its final objective, converted to ours (SSE + αO‖W‖²), is
the target that our L-BFGS (:class:`selfteach.nets.lbfgs.LBFGS`, m = 10 like scikit-learn's) and the
learner's Levenberg-Marquardt (:class:`selfteach.nets.lm.LevenbergMarquardt`, ``adaptation.optimizer=lm``)
must reach from the same weights (``bench.fit_to_target``). Prints the median time and iterations of
each, over 3 seeds.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

import torch

from selfteach.analysis.bench import SKLEARN_CASES, fit_to_target, sklearn_case  # the scikit-learn rows' cases
from selfteach.config.settings import TaskSettings
from selfteach.tasks.task import IKTask


def run(quick: bool) -> list[dict]:
    torch.set_num_threads(1)
    task = IKTask.from_settings(TaskSettings())
    cases = ((51, 21),) if quick else SKLEARN_CASES
    seeds = (0,) if quick else (0, 1, 2)
    rows = []
    for n, h in cases:
        samples = []
        for seed in seeds:
            case = sklearn_case(task, n, h, seed)
            lm_s, lm = fit_to_target(case, "lm")
            lbfgs_s, res = fit_to_target(case)
            samples.append(
                {
                    "sklearn_s": case["sklearn_s"],
                    "lbfgs_s": lbfgs_s,
                    "lm_s": lm_s,
                    "sklearn_iterations": case["sklearn_iterations"],
                    "lbfgs_iterations": res.iterations,
                    "lm_iterations": lm.iterations,
                    "lm_reached": lm.reason == "fitted",
                    "lbfgs_reached": res.reason == "fitted",
                    "target": case["target"],
                    "lm_objective": lm.loss,
                }
            )
        row = {"N": n, "h": h, "seeds": len(seeds)}
        for key in ("sklearn_s", "lbfgs_s", "lm_s", "sklearn_iterations", "lbfgs_iterations", "lm_iterations"):
            row[key] = statistics.median(s[key] for s in samples)
        row["lm_vs_lbfgs"] = statistics.median(s["lm_s"] / s["lbfgs_s"] for s in samples)
        row["lm_vs_sklearn"] = statistics.median(s["lm_s"] / s["sklearn_s"] for s in samples)
        row["lm_reached"] = sum(s["lm_reached"] for s in samples)
        row["lbfgs_reached"] = sum(s["lbfgs_reached"] for s in samples)
        rows.append(row)
        print(
            f"N={n:3d} h={h:3d}: sklearn {row['sklearn_s']:.3f} s ({row['sklearn_iterations']:.0f} it), "
            f"L-BFGS {row['lbfgs_s']:.3f} s ({row['lbfgs_iterations']:.0f} it, reached {row['lbfgs_reached']}/{len(seeds)}), "
            f"LM {row['lm_s']:.3f} s ({row['lm_iterations']:.0f} it, reached {row['lm_reached']}/{len(seeds)}): "
            f"LM/L-BFGS {row['lm_vs_lbfgs']:.2f}x, LM/sklearn {row['lm_vs_sklearn']:.2f}x",
            flush=True,
        )
    return rows


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one case, one seed (seconds)")
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args(argv)
    rows = run(args.quick)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    main()
