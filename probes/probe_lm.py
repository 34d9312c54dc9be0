"""Levenberg-Marquardt against our L-BFGS and scikit-learn's, to scikit-learn's final objective (docs/BENCHMARKS.md).

Usage: python probes/probe_lm.py [--quick] [--json PATH]      (needs `pip install -e .[peers]`: scikit-learn)

A measurement, not a learner: the cases of ``scripts/bench.py``'s scikit-learn rows (N random picks of
the RV-M1's reachable grid, the position scaled to [-1, 1], the four angles z-scored, a 3-h-4 net with
linear outputs, α = 1e-4, scikit-learn's initial weights). scikit-learn's ``MLPRegressor(solver="lbfgs")``
fits first; its final objective, converted to ours (SSE + αO‖W‖²), is the target that our L-BFGS
(:class:`selfteach.nets.lbfgs.LBFGS`, m = 10 like scikit-learn's) and a plain Levenberg-Marquardt
iteration must reach from the same weights. The LM step solves (JᵀJ + αO·I_W + λ·diag) δ = −(Jᵀr +
αO·W) with the residuals r = f − y and the net's Jacobian J written out; λ ÷ 3 after a step that lowers
F, × 4 after one that does not. Prints the median time and iterations of each, over 3 seeds.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from bench import SKLEARN_CASES, lbfgs_to_target, sklearn_case  # noqa: E402  (the scikit-learn rows' cases)

from selfteach.config.settings import TaskSettings  # noqa: E402
from selfteach.nets.network import GrowingMLP  # noqa: E402  (lm_fit's argument)
from selfteach.tasks.task import IKTask  # noqa: E402


def lm_fit(net: GrowingMLP, x: torch.Tensor, y: torch.Tensor, weight_decay: float, target: float, max_iter: int = 2000):
    """Levenberg-Marquardt on SSE + weight_decay‖W‖² for a one-hidden-layer sigmoid net with linear outputs,
    from ``net``'s weights, until F ≤ ``target``. Returns (F, iterations, reached)."""
    first, second = net.layers
    n_ex, n_in = x.shape
    hidden, n_out = first.out_features, second.out_features
    w1, b1 = first.weight.detach().clone(), first.bias.detach().clone()
    w2, b2 = second.weight.detach().clone(), second.bias.detach().clone()
    theta = torch.cat([w1.flatten(), w2.flatten(), b1, b2])
    n_w1, n_w = hidden * n_in, hidden * n_in + n_out * hidden
    n = theta.numel()
    decay = torch.zeros(n, dtype=theta.dtype)
    decay[:n_w] = weight_decay
    eye_out = torch.eye(n_out, dtype=theta.dtype)

    def unpack(t):
        return (
            t[:n_w1].view(hidden, n_in),
            t[n_w : n_w + hidden],
            t[n_w1:n_w].view(n_out, hidden),
            t[n_w + hidden :],
        )

    def objective(t) -> float:
        a1, c1, a2, c2 = unpack(t)
        out = torch.sigmoid(x @ a1.T + c1) @ a2.T + c2
        return float(((out - y) ** 2).sum()) + float((decay * t * t).sum())

    def residuals_and_jacobian(t):
        a1, c1, a2, c2 = unpack(t)
        act = torch.sigmoid(x @ a1.T + c1)  # (N, h)
        r = act @ a2.T + c2 - y  # (N, O)
        g = a2[None, :, :] * (act * (1.0 - act))[:, None, :]  # (N, O, h): d f_o / d (pre-activation j)
        jac = torch.cat(
            [
                (g[:, :, :, None] * x[:, None, None, :]).reshape(n_ex, n_out, n_w1),  # W1
                (eye_out[None, :, :, None] * act[:, None, None, :]).reshape(n_ex, n_out, n_out * hidden),  # W2
                g,  # b1
                eye_out.expand(n_ex, n_out, n_out),  # b2
            ],
            dim=2,
        )
        return r.reshape(-1), jac.reshape(n_ex * n_out, n)

    damping, f, iterations = 1e-3, objective(theta), 0
    while f > target and iterations < max_iter:
        r, jac = residuals_and_jacobian(theta)
        grad = jac.T @ r + decay * theta
        normal = jac.T @ jac
        normal.diagonal().add_(decay)
        while True:
            system = normal.clone()
            system.diagonal().add_(damping * (normal.diagonal() + 1e-12))
            trial = theta + torch.linalg.solve(system, -grad)
            f_trial = objective(trial)
            if f_trial < f:
                theta, f, damping = trial, f_trial, max(damping / 3.0, 1e-12)
                break
            damping *= 4.0
            if damping > 1e12:
                return f, iterations, False
        iterations += 1
    return f, iterations, f <= target


def run(quick: bool) -> list[dict]:
    from threadpoolctl import threadpool_limits

    torch.set_num_threads(1)
    task = IKTask.from_settings(TaskSettings())
    cases = ((51, 21),) if quick else SKLEARN_CASES
    seeds = (0,) if quick else (0, 1, 2)
    rows = []
    for n, h in cases:
        samples = []
        for seed in seeds:
            case = sklearn_case(task, n, h, seed)
            x, y, net, target, decay = case["x"], case["y"], case["net"], case["target"], case["weight_decay"]
            with torch.inference_mode(), threadpool_limits(1):
                start = time.perf_counter()
                f_lm, lm_it, lm_reached = lm_fit(net, x, y, decay, target)
                lm_s = time.perf_counter() - start
            lbfgs_s, res = lbfgs_to_target(case)
            samples.append(
                {
                    "sklearn_s": case["sklearn_s"],
                    "lbfgs_s": lbfgs_s,
                    "lm_s": lm_s,
                    "sklearn_iterations": case["sklearn_iterations"],
                    "lbfgs_iterations": res.iterations,
                    "lm_iterations": lm_it,
                    "lm_reached": lm_reached,
                    "lbfgs_reached": res.reason == "fitted",
                    "target": target,
                    "lm_objective": f_lm,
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
