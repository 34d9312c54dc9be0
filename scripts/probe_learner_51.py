"""Probes of the shared learner at 51 random labels (docs/REPRODUCTION.md §4, "The learner at 51 labels").

    python scripts/probe_learner_51.py --seeds 0 1 2 3 4 --outputs joint data zscore --start warm fresh

Runs ``rvm1_random`` to 51 labels for each seed and variant and prints the off-grid position error:
``--outputs`` scales the real output units over each joint's whole range (``joint``, the library's
code), over the range of the reachable grid's angles (``data``), or over their mean ± 2 std
(``zscore``, a z-score shifted into [0, 1]); ``--start`` warm-starts each adaptation phase from the
last weights (``warm``, the library's rule) or draws fresh random weights before every phase
(``fresh``, as scikit-learn's MLPRegressor refits). Probes only: the library keeps ``joint``/``warm``.
"""

from __future__ import annotations

import argparse
import statistics

import torch

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.nets import adaptation as adaptation_module
from selfteach.nets.network import _uniform
from selfteach.tasks.codes import vector_code
from selfteach.tasks.task import Examples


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
        angles = task.space.examples.angles.double()
        low, high = angles.min(0).values, angles.max(0).values
        if outputs == "zscore":
            low, high = angles.mean(0) - 2 * angles.std(0), angles.mean(0) + 2 * angles.std(0)
        task.output_code = vector_code("real", 1, low.tolist(), high.tolist(), levels=7, names=task.teacher.joints)
        recode = lambda ex: Examples(ex.positions, ex.angles, ex.inputs, task.encode_angles(ex.angles))  # noqa: E731
        task.space.examples, task.offgrid = recode(task.space.examples), recode(task.offgrid)
    learner = build_learner(s, task, generator)
    original = adaptation_module.Adaptation.train
    if start == "fresh":
        draws = torch.Generator().manual_seed(1000 + seed)

        def train(self, network, optimizer, inputs, targets, *args, **kwargs):
            with torch.no_grad():
                for linear in network.layers:
                    linear.weight.copy_(_uniform(tuple(linear.weight.shape), network.init_scale, draws, linear.weight))
                    linear.bias.copy_(_uniform(tuple(linear.bias.shape), network.init_scale, draws, linear.bias))
            return original(self, network, optimizer, inputs, targets, *args, **kwargs)

        adaptation_module.Adaptation.train = train
    try:
        return float(learner.run()["offgrid_position_error_mm"])
    finally:
        adaptation_module.Adaptation.train = original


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
