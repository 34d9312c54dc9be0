"""The share of a pose task's box that its teacher answers, and what a teacher call costs (docs/TASKS.md).

    python probes/probe_pose_share.py [TASK ...] [--samples 2000] [--threads 1]

For each pose task config (default: panda_pose and panda_position) the teacher of configs/task/TASK.yaml
labels uniform random points of the box (the seed of probes/probe_pose_rule.py): printed are the share
answered and, with six coordinates, the share inside the ball of rotation vectors and the share of those
answered; then the wall time of one teacher call on 1,000 poses asked (inside the ball).
"""

from __future__ import annotations

import argparse
import time

import torch

from selfteach.cli import compose_settings
from selfteach.tasks.pose import PoseTask


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="*", default=["panda_pose", "panda_position"])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    share = lambda mask: float(mask.to(torch.float64).mean())  # noqa: E731
    for name in args.tasks:
        s = compose_settings([f"task={name}", "logging.console=false"])
        teacher = PoseTask.teacher_of(s.task)
        low = torch.tensor(s.task.workspace_low, dtype=torch.float64)
        high = torch.tensor(s.task.workspace_high, dtype=torch.float64)
        draws = torch.Generator().manual_seed(12345)
        box = low + (high - low) * torch.rand(args.samples, len(low), generator=draws, dtype=torch.float64)
        _, answered = teacher.label(box)
        line = f"{name}: {args.samples} box samples, {share(answered):.3f} answered"
        if teacher.dims == 6:
            in_ball = box[:, 3:].norm(dim=1) <= teacher.max_rotation
            line += f"; {share(in_ball):.3f} in the ball, {share(answered[in_ball]):.3f} of those answered"
        print(line)
        more = low + (high - low) * torch.rand(4 * 1000, len(low), generator=draws, dtype=torch.float64)
        if teacher.dims == 6:
            more = more[more[:, 3:].norm(dim=1) <= teacher.max_rotation]
        asked = more[:1000]
        start = time.perf_counter()
        _, ok = teacher.label(asked)
        seconds = time.perf_counter() - start
        print(f"{name}: one teacher call on {len(asked)} poses: {seconds:.2f} s, {int(ok.sum())} answered")


if __name__ == "__main__":
    main()
