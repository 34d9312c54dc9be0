"""What a pose6 reachability rule wastes, on creation alone (docs/REPRODUCTION.md §8): no learner in the loop.

    python probes/probe_pose_waste.py [--queries 1001] [--seeds 0,1] [--goals uniform] [--experiment pose6_position] [OVERRIDE ...]

pose6's creation (``+experiment=pose6`` and the overrides, e.g. ``creation.reachability.method=knn``)
runs its rounds on its own: every labelled child joins the parents at once, every parent weighs the
same (no net, so no criticality), the rule sees the labelled and rejected queries as in a run. Printed
per seed: the wasted share of the queries by window (the first 20, 20-100, 100-500, from 500 on, all;
the answers within a round of 20 counted together) and,
at 250 / 500 / 1,000 queries, the mean distance (unit cube) from each reference pose to its nearest
labelled pose and its 90th percentile, the share of the rejected poses beyond the 30° ball of rotation
vectors (the rest the arm cannot reach), and the share of the labelled poses in the outer shell of rotation vectors (above
25°; the coverage the net learns from; random reachable poses for comparison, the oracle's
data at the same number of queries) and the rule's errors on held-out poses: the share of the
reachable reference poses it skips and the share of uniform box samples it lets through that the
teacher rejects. The reference poses (every one reachable) are used here for the evaluation only.
"""

from __future__ import annotations

import argparse
import math
import time

import torch

from selfteach.build import build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.config.settings import ExplorationSettings
from selfteach.search.creation import Creation
from selfteach.search.reachability import Reachability, unit_cube

CHECKS = (250, 500, 1000)
# the outer shell of the ball of rotation vectors (pose6: within 30°), where 44 % of the reference poses lie
SHELL = math.radians(25.0)
BALL = math.radians(30.0)  # pose6's ball of rotation vectors (task.params.max_rotation_deg)
WINDOWS = ((0, 20), (20, 100), (100, 500), (500, 10**9), (0, 10**9))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=1001)
    parser.add_argument("--seeds", default="0,1", help="comma-separated")
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--experiment", default="pose6", help="pose6 | pose6_position (3 inputs: no rotation shell)")
    parser.add_argument(
        "--goals", default="bred", help="bred (pose6's) | uniform: the brood drawn in the box, no parents"
    )
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    s = compose_settings([f"+experiment={args.experiment}", "logging.console=false", *args.overrides])
    seed_everything(0, s.threads)
    task = build_task(s)
    low, high = task.low, task.high
    reference = task.offgrid.positions.to(torch.float64)
    ref_unit = unit_cube(reference, low, high)
    draws = torch.Generator().manual_seed(12345)
    box = low + (high - low) * torch.rand(args.samples, len(low), generator=draws, dtype=torch.float64)
    _, box_answered = task.label(box.to(task.dtype))
    # the oracle's data: random reachable poses (box samples the teacher answered), as many as a run asks
    more = low + (high - low) * torch.rand(4 * args.queries, len(low), generator=draws, dtype=torch.float64)
    oracle = more[task.label(more.to(task.dtype))[1]]
    rule = Reachability(s.creation.reachability)
    print(
        f"{args.experiment}, overrides: {' '.join(args.overrides) or '(none)'}; box answered {float(box_answered.double().mean()):.3f}"
    )
    for seed in [int(v) for v in args.seeds.split(",")]:
        generator = torch.Generator().manual_seed(seed)
        started = time.perf_counter()
        creation = Creation(
            task, s.creation, reachability=rule, goals=ExplorationSettings(goals=args.goals).goal_settings()
        )
        # the seed example: the first of random box samples the teacher answers
        while True:
            first = creation.random_positions(20, generator)
            examples, answered = task.label(first.to(task.dtype))
            if answered.any():
                train = examples.take(torch.tensor([0]))
                break
        rejected = train.inputs[:0]
        asked = [True]  # the answered flag of every query, in order
        checks = {}
        while len(asked) < args.queries:
            made = creation.round(
                train,
                torch.ones(len(train), dtype=torch.float64),
                torch.cat([train.inputs, rejected]),
                generator,
                reachable=train.inputs,
                unreachable=rejected,
                limit=args.queries - len(asked),
            )
            if made.counts.queries == 0:
                break
            # the order of the answers within a round is not kept; a round asks 20 at most
            asked += [True] * len(made.examples) + [False] * made.rejected.shape[0]
            train = train.cat([train, made.examples])
            rejected = torch.cat([rejected, made.rejected])
            for c in CHECKS:
                if c not in checks and len(asked) >= c:
                    checks[c] = (train.positions.to(torch.float64), task.genomes_to_positions(rejected)[0])
        flags = torch.tensor(asked)
        waste = []
        for a, b in WINDOWS:
            part = flags[a : min(b, len(flags))]
            waste.append(f"{float((~part).double().mean()):.3f}" if part.numel() else "-")
        print(
            f"seed {seed} ({time.perf_counter() - started:.0f} s): {len(flags)} queries, {len(train)} labelled; wasted "
            "0-20 / 20-100 / 100-500 / 500- / all: " + " / ".join(waste)
        )
        for c, (reach, rej) in checks.items():
            n = c  # the oracle's data at equal queries
            near = torch.cdist(ref_unit, unit_cube(reach, low, high)).min(dim=1).values
            near_o = torch.cdist(ref_unit, unit_cube(oracle[:n], low, high)).min(dim=1).values
            shell = float((reach[:, 3:].norm(dim=1) > SHELL).double().mean()) if reach.shape[1] == 6 else math.nan
            # the rejected poses whose rotation vector lies beyond the ball (pose6: 30°), not the arm's reach
            beyond = (
                float((rej[:, 3:].norm(dim=1) > BALL).double().mean())
                if rej.shape[0] and rej.shape[1] == 6
                else math.nan
            )
            risk_ref = rule.risk(reference, reach, rej, low, high)
            risk_box = rule.risk(box, reach, rej, low, high)
            passed = risk_box <= rule.threshold
            print(
                f"  {c} queries: {reach.shape[0]} labelled, {rej.shape[0]} rejected; nearest distance "
                f"{float(near.mean()):.3f}, 90th percentile {float(near.quantile(0.9)):.3f} (oracle "
                f"{float(near_o.mean()):.3f}, {float(near_o.quantile(0.9)):.3f}), {shell:.2f} in the rotation shell, {beyond:.2f} of the rejected beyond the ball; skips {float((risk_ref > rule.threshold).double().mean()):.3f} "
                f"of the reference poses; of the box passed ({float(passed.double().mean()):.3f}) "
                f"{float((~box_answered[passed]).double().mean()):.3f} unreachable"
            )


if __name__ == "__main__":
    main()
