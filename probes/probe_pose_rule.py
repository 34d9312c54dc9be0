"""What a pose6 run's reachability rule keeps it from asking (docs/REPRODUCTION.md §8).

    python probes/probe_pose_rule.py RUN_DIR [RUN_DIR ...] [--thresholds 0.3 0.5 0.7 0.9]

For each run directory with a ``checkpoint.pt`` (the teacher's answers so far: D, C and the rejected
queries) the logistic rule of ``creation.reachability`` is fitted to them as creation fits it, and
read on the task's reference poses (every one reachable: drawn uniformly in the box and answered) and
on as many uniform samples of the box, labelled by the teacher. Printed per threshold: the share of the
reachable reference poses the rule would skip (never asked, whatever novelty says) and, of the box's
samples it would let through, the share the teacher rejects (what an unbiased pick among them would
waste). First, the share of the box's samples the teacher answers: of the poses, of those inside the
ball of rotation vectors, and of their positions alone (the orientation held at the nominal one, as
pose6_position asks).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import torch

from selfteach.build import build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.search.reachability import Reachability


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--thresholds", nargs="+", type=float, default=[0.3, 0.5, 0.7, 0.9])
    parser.add_argument("--samples", type=int, default=2000)
    args = parser.parse_args()
    s = compose_settings(["+experiment=pose6", "logging.console=false"])
    seed_everything(0, s.threads)
    task = build_task(s)
    rule = Reachability(s.creation.reachability)
    reference = task.offgrid.positions.to(torch.float64)
    draws = torch.Generator().manual_seed(12345)
    box = task.low + (task.high - task.low) * torch.rand(
        args.samples, len(task.low), generator=draws, dtype=torch.float64
    )
    _, answered = task.label(box.to(task.dtype))
    in_ball = box[:, 3:].norm(dim=1) <= math.radians(float(s.task.params["max_rotation_deg"]))
    position_task = build_task(compose_settings(["+experiment=pose6_position", "logging.console=false"]))
    _, positions_answered = position_task.label(box[:, :3].to(position_task.dtype))
    share = lambda mask: float(mask.to(torch.float64).mean())  # noqa: E731
    print(
        f"box samples: {args.samples}; answered: {share(answered):.3f} of the poses, {share(in_ball):.3f} in the "
        f"ball, {share(answered[in_ball]):.3f} of those; {share(positions_answered):.3f} of the positions"
    )
    for run in args.runs:
        state = torch.load(run / "checkpoint.pt", weights_only=False)
        learner = state["learner"] if "learner" in state else state
        reach = torch.cat([learner["train"]["positions"], learner["candidates"]["positions"]]).to(torch.float64)
        rejected = task.genomes_to_positions(learner["rejected"])[0].to(torch.float64)
        p_ref = rule.unreachable_probability(reference, reach, rejected, task.low, task.high)
        p_box = rule.unreachable_probability(box, reach, rejected, task.low, task.high)
        print(f"{run.name}: {len(reach)} reached, {len(rejected)} rejected")
        for t in args.thresholds:
            skipped = float((p_ref > t).to(torch.float64).mean())
            passed = p_box <= t
            wasted = float((~answered[passed]).to(torch.float64).mean()) if passed.any() else float("nan")
            print(
                f"  threshold {t:.2f}: skips {skipped:.3f} of the reachable reference poses; "
                f"lets {float(passed.to(torch.float64).mean()):.3f} of the box through, {wasted:.3f} of them unreachable"
            )


if __name__ == "__main__":
    main()
