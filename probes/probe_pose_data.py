"""Which data or which training path: pose6's training sets refitted by one learner (docs/REPRODUCTION.md §8).

    python probes/probe_pose_data.py RUN_DIR [RUN_DIR ...] --sizes 181 426 909 --hidden 200

For each finished run directory (its ``training_set.json``: D in the order its examples joined) and
each size N, the first N examples of D (D as it was when it held N examples):

- coverage: for every reference pose of the task (the 500 of ``task.offgrid``), the distance to its
  nearest input in D, in the pose box scaled to the unit cube (the scale novelty and the reachability
  rule use); the mean, the median and the 90th percentile, and the mean distance of D's own inputs to
  the box's centre and the share of them within 0.05 of a wall of the box;
- the share of D and of the reference poses in the outer shell of the ball of rotation vectors
  (rotation above 25° of 30°), and the refit's mean position error there and inside;
- the refit: a fresh net of ``--hidden`` units (the run's learner otherwise: pose6's L-BFGS to
  convergence, α, the centred inputs and z-scored targets) fitted once on those N examples, no growth;
  its mean and median position error (mm) and orientation error (degrees) on the reference set, and the
  Spearman correlation, over the reference poses, of the position error with the distance to D.

A run's own error at N labels came through its training path (growth, warm starts, D growing by λ);
the refit through one fit. Equal refits on two runs' D at equal N with unequal run errors point at
the path; unequal refits point at the data.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import torch

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.search.reachability import unit_cube

SHELL_DEG = 25.0  # the outer shell of the 30° ball of rotation vectors: 42 % of a uniform ball's volume


def rotation_deg(positions: torch.Tensor) -> torch.Tensor:
    """(N,) the rotation angle of each pose's rotation vector (its last three coordinates), degrees."""
    return positions[:, 3:].norm(dim=1) * 180.0 / math.pi


def ranks(x: torch.Tensor) -> torch.Tensor:
    out = torch.empty_like(x, dtype=torch.float64)
    out[x.argsort()] = torch.arange(x.numel(), dtype=torch.float64)
    return out


def spearman(a: torch.Tensor, b: torch.Tensor) -> float:
    ra, rb = ranks(a), ranks(b)
    ra, rb = ra - ra.mean(), rb - rb.mean()
    return float((ra * rb).sum() / (ra.norm() * rb.norm()))


def refit(overrides: list[str], task, positions: torch.Tensor, angles: torch.Tensor, seed: int) -> dict:
    """A fresh net of the run's learner fitted once on (positions, angles); its reference-set errors."""
    s = compose_settings(["+experiment=pose6", f"seed={seed}", "logging.console=false", *overrides])
    generator = seed_everything(s.seed, s.threads)
    learner = build_learner(s, task, generator)
    inputs = task.encode_positions(positions.to(task.dtype))
    targets = task.encode_angles(angles.to(task.dtype))
    learner.model.refit_targets(targets)
    features, scaled = learner.scaling.features(inputs), learner.scaling.scale_targets(targets)
    result = learner.adaptation.train(
        learner.network,
        learner.optimizer,
        features,
        scaled,
        None,
        budget=learner.adaptation.budget,
        precision=learner.scaling.precision(learner.adaptation.precision),
    )
    with torch.no_grad():
        outputs = learner.model(task.offgrid.inputs)
    out = task.metrics(outputs, task.offgrid)
    position, _ = task.teacher.pose_errors(task.decode_angles(outputs), task.offgrid.positions)
    out["per_pose_mm"] = position * 1000.0
    out["iterations"] = result.iterations
    out["stop"] = result.stop_reason
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--sizes", nargs="+", type=int, default=[181, 426, 909])
    parser.add_argument("--hidden", type=int, default=200)
    parser.add_argument("--no-refit", action="store_true", help="coverage only")
    parser.add_argument("--set", nargs="*", default=[], help="more overrides of the refit's learner")
    args = parser.parse_args()
    s = compose_settings(["+experiment=pose6", "logging.console=false"])
    seed_everything(0, s.threads)
    task = build_task(s)
    low, high = task.low, task.high
    reference = unit_cube(task.offgrid.positions.to(torch.float64), low, high)
    shell = rotation_deg(task.offgrid.positions.to(torch.float64)) > SHELL_DEG
    print(f"reference poses in the rotation shell (> {SHELL_DEG}°): {float(shell.to(torch.float64).mean()):.2f}")
    overrides = [f"network.hidden=[{args.hidden}]", f"network.max_hidden={max(args.hidden, 200)}", *args.set]
    print(f"reference poses: {len(reference)}; refit: {' '.join(overrides)}")
    for run in args.runs:
        data = json.loads((run / "training_set.json").read_text())
        positions = torch.tensor(data["train_positions"], dtype=torch.float64)
        angles = torch.tensor(data["train_angles"], dtype=torch.float64)
        for n in args.sizes:
            if n > len(positions):
                continue
            d = unit_cube(positions[:n], low, high)
            nearest = torch.cdist(reference, d).min(dim=1).values
            centre = (d - 0.5).norm(dim=1).mean()
            wall = ((d < 0.05) | (d > 0.95)).any(dim=1).to(torch.float64).mean()
            d_shell = float((rotation_deg(positions[:n]) > SHELL_DEG).to(torch.float64).mean())
            line = (
                f"{run.name:24s} N={n:4d} nearest D: mean {nearest.mean():.3f} median {nearest.median():.3f} "
                f"p90 {nearest.quantile(0.9):.3f} | D to centre {centre:.3f}, near a wall {wall:.2f}, in the shell {d_shell:.2f}"
            )
            if not args.no_refit:
                fit = refit(overrides, task, positions[:n], angles[:n], 0)
                rho = spearman(fit["per_pose_mm"].to(torch.float64), nearest)
                per_pose = fit["per_pose_mm"].to(torch.float64)
                shell_error = per_pose[shell].mean()
                inner_error = per_pose[~shell].mean()
                line += (
                    f" | shell {shell_error:.1f} / inner {inner_error:.1f} mm"
                    f" | refit {fit['position_error_mm']:.1f} mm (median {fit['position_error_median_mm']:.1f}), "
                    f"{fit['orientation_error_deg']:.2f}° ; rho(error, nearest) {rho:.2f} ; "
                    f"{fit['iterations']} it {fit['stop']}"
                )
            print(line, flush=True)


if __name__ == "__main__":
    main()
