"""What the mean of K nets gives on random labels, each net fitted on its own (the case for ``network.members``).

    python probes/probe_ensemble.py --seeds 0 1 2 3 4 --budgets 51 101 251 --members 5 [overrides ...]

For each seed the reachable grid is put in a random order (the seed's generator) and D at budget b is
its first b examples, as random picks draw them. K nets of the shared learner (``+experiment=
rvm1_random`` and the overrides; by default the settings of ``converged``) are each fitted to D from
their own initial weights (member k: seed 1000·k + seed), in adaptation phases from scratch until a
phase ends without growth, and the off-grid position error of every member and of the members' mean
output is printed, with the median fit time per member. The library's ensemble is ``network.members``;
this probe fits the members one after another, from the public API only.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings


def fit_member(settings, task, train, member_seed: int):
    """One net of the learner fitted to ``train`` from its own initial weights; (model, seconds)."""
    settings.seed = member_seed
    generator = seed_everything(member_seed, settings.threads)
    learner = build_learner(settings, task, generator)
    learner.training_set = train
    start = time.perf_counter()
    scaling, network = learner.scaling, learner.network
    learner.model.refit_targets(train.targets)
    x, y = scaling.features(train.inputs), scaling.scale_targets(train.targets)
    precision = scaling.precision(learner.adaptation.precision)
    for _ in range(100):  # phases until one ends without growing (development.max_stages_per_step)
        result = learner.adaptation.train(network, learner.optimizer, x, y, learner.development, precision=precision)
        if not result.grown:
            break
    return learner.model, time.perf_counter() - start


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("overrides", nargs="*")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--budgets", type=int, nargs="+", default=[51, 101, 251])
    p.add_argument("--members", type=int, default=5)
    args = p.parse_args()
    settings = compose_settings(["+experiment=rvm1_random", "logging.console=false", *args.overrides])
    seed_everything(0, settings.threads)
    task = build_task(settings)
    grid = task.space.examples
    rows = {b: {"mean": [], "members": [], "best": [], "worst": []} for b in args.budgets}
    seconds = []
    for seed in args.seeds:
        order = torch.randperm(len(grid), generator=torch.Generator().manual_seed(seed))
        for b in args.budgets:
            train = grid.take(order[:b])
            outputs, errors = [], []
            for k in range(args.members):
                model, sec = fit_member(settings, task, train, 1000 * (k + 1) + seed)
                seconds.append(sec)
                with torch.no_grad():
                    out = model(task.offgrid.inputs)
                outputs.append(out)
                errors.append(task.metrics(out, task.offgrid)["position_error_mm"])
            mean = task.metrics(torch.stack(outputs).mean(dim=0), task.offgrid)["position_error_mm"]
            r = rows[b]
            r["mean"].append(mean)
            r["members"].append(statistics.mean(errors))
            r["best"].append(min(errors))
            r["worst"].append(max(errors))
            print(
                f"seed {seed} labels {b}: members {[round(e, 2) for e in errors]} mean of {args.members}: {mean:.2f} mm"
            )
    print(f"\n{len(args.seeds)} seeds, K = {args.members}, overrides {args.overrides}")
    print("| labels | one member (mean over members) | best member | worst member | mean of the members |")
    print("|---:|---:|---:|---:|---:|")

    def ms(v):
        return f"{statistics.mean(v):.2f} ± {statistics.stdev(v) if len(v) > 1 else 0.0:.2f}"

    for b, r in rows.items():
        print(f"| {b} | {ms(r['members'])} | {ms(r['best'])} | {ms(r['worst'])} | {ms(r['mean'])} |")
    print(f"median fit per member: {statistics.median(seconds):.2f} s")


if __name__ == "__main__":
    main()
