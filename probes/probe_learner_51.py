"""Probes of the shared learner at 51 random labels (docs/REPRODUCTION.md §1).

    python probes/probe_learner_51.py --seeds 0 1 2 3 4 --outputs joint data zscore --start warm fresh

Runs ``rvm1_random`` to 51 labels for each seed and variant and prints the off-grid position error:
``--outputs`` scales the real output units over each joint's whole range (``joint``, the library's
code), over the range of the reachable grid's angles (``data``), or over their mean ± 2 std
(``zscore``, a z-score shifted into [0, 1]); ``--start`` warm-starts each adaptation phase from the
last weights (``warm``, the library's rule) or draws fresh random weights before every phase
(``fresh``, as scikit-learn's MLPRegressor refits). Probes only: the library keeps ``joint``/``warm``.

Public API only: the fresh start redraws the weights (uniform in ±``network.init_scale``, drawn as
GrowingMLP draws them) before the first step and in the step callback, i.e. after every step and so
before the next step's adaptation phase; creation and selection still see the trained weights.
"""

from __future__ import annotations

import argparse
import statistics

import torch

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.tasks.codes import vector_code
from selfteach.tasks.task import Examples


def redraw(network, draws: torch.Generator) -> None:
    """Fresh weights and biases, uniform in ±init_scale (float64 draws, as GrowingMLP's own)."""
    with torch.no_grad():
        for linear in network.layers:
            for p in (linear.weight, linear.bias):
                u = torch.rand(tuple(p.shape), generator=draws, dtype=torch.float64)
                p.copy_(((2.0 * u - 1.0) * network.init_scale).to(p.dtype))


def run(seed: int, outputs: str, start: str) -> float:
    s = compose_settings(
        [
            "+experiment=rvm1_random",
            f"seed={seed}",
            "stopping.max_labels=51",
            "stopping.target_g=1.1",
            "logging.console=false",
        ]
    )
    generator = seed_everything(s.seed, s.threads)
    task = build_task(s)
    if outputs != "joint":
        angles = task.space.examples.values.double()
        low, high = angles.min(0).values, angles.max(0).values
        if outputs == "zscore":
            low, high = angles.mean(0) - 2 * angles.std(0), angles.mean(0) + 2 * angles.std(0)
        task.output_code = vector_code("real", 1, low.tolist(), high.tolist(), levels=7, names=task.teacher.joints)
        recode = lambda ex: Examples(ex.positions, ex.values, ex.inputs, task.encode_angles(ex.values))  # noqa: E731
        task.space.examples, task.offgrid = recode(task.space.examples), recode(task.offgrid)
    learner = build_learner(s, task, generator)
    callback = None
    if start == "fresh":
        draws = torch.Generator().manual_seed(1000 + seed)
        redraw(learner.network, draws)
        callback = lambda record: redraw(learner.network, draws)  # noqa: E731  (before the next phase)
    return float(learner.run(callback)["offgrid_position_error_mm"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    parser.add_argument("--outputs", nargs="+", choices=["joint", "data", "zscore"], default=["joint"])
    parser.add_argument("--start", nargs="+", choices=["warm", "fresh"], default=["warm"])
    args = parser.parse_args()
    for outputs in args.outputs:
        for start in args.start:
            errors = [run(seed, outputs, start) for seed in args.seeds]
            spread = statistics.stdev(errors) if len(errors) > 1 else 0.0
            print(
                f"outputs={outputs:6s} start={start:5s} off-grid mm at 51 labels: "
                f"{statistics.mean(errors):.1f} ± {spread:.1f}  ({', '.join(f'{e:.1f}' for e in errors)})"
            )


if __name__ == "__main__":
    main()
