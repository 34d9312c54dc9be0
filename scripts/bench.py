"""Benchmarks that print their figures: teacher labels per second, training epochs per second by thread count.

Usage: python scripts/bench.py [--repeats 7]   (medians over repeats; these machines are noisy)
"""

import argparse
import statistics
import time

import torch

from selfteach.metrics import evaluate
from selfteach.network import GrowingMLP
from selfteach.settings import TaskSettings
from selfteach.task import Examples, IKTask, resolve_path
from selfteach.teacher import KinematicTeacher


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    torch.set_num_threads(1)
    t = TaskSettings().teacher
    teacher = KinematicTeacher.from_urdf(resolve_path(t.urdf), t.end_link, joints=t.joints, home=t.home)
    g = torch.Generator().manual_seed(0)
    low, high = torch.tensor(TaskSettings().workspace_low), torch.tensor(TaskSettings().workspace_high)
    targets = (torch.rand(1000, 3, generator=g) * (high - low) + low).double()
    sec = median_time(lambda: teacher.label(targets), args.repeats)
    reach = teacher.label(targets)[1].float().mean().item()
    print(f"teacher: 1000 random targets in the RV-M1 box labelled in {sec * 1e3:.0f} ms (median of {args.repeats}) "
          f"= {1000 / sec:,.0f} labels/s on one thread; {reach:.1%} reachable")
    task = IKTask.from_settings(TaskSettings())
    print(f"grid: {task.space.num_reachable} of {task.space.num_points} grid points reachable "
          f"({task.space.num_reachable / task.space.num_points:.1%})")
    x, y = task.space.examples.inputs, task.space.examples.targets
    for batch, label in ((len(x), "full batch"), (1, "per pattern")):
        results = {}
        for threads in (1, 2):
            torch.set_num_threads(threads)
            net = GrowingMLP(x.shape[1], y.shape[1], [61], generator=torch.Generator().manual_seed(0))
            opt = torch.optim.SGD(net.parameters(), lr=0.1, momentum=0.9)
            n = len(x) if batch == 1 else None
            xs, ys = (x[:250], y[:250]) if batch == 1 else (x, y)

            def epoch():
                for i in range(0, len(xs), batch):
                    opt.zero_grad()
                    ((ys[i:i + batch] - net(xs[i:i + batch])) ** 2).sum(1).mean().backward()
                    opt.step()

            reps = 20 if batch != 1 else 1
            results[threads] = median_time(lambda: [epoch() for _ in range(reps)], args.repeats) / reps
            del n
        print(f"training 30-61-24, {label} ({len(xs)} patterns): {results[1] * 1e3:.2f} ms/epoch on 1 thread, "
              f"{results[2] * 1e3:.2f} ms/epoch on 2 threads: 1 thread is {results[2] / results[1]:.2f}x as fast")
    torch.set_num_threads(1)
    interpolation(task)


def interpolation(task: IKTask, epochs: int = 6000) -> None:
    """Off-grid error of a passively trained net: fractional thermometer input vs rounding to the grid."""
    x, y = task.space.examples.inputs, task.space.examples.targets
    net = GrowingMLP(x.shape[1], y.shape[1], [61], generator=torch.Generator().manual_seed(0))
    opt = torch.optim.Adam(net.parameters(), lr=0.01)
    for _ in range(epochs):
        opt.zero_grad()
        ((y - net(x)) ** 2).sum(1).mean().backward()
        opt.step()
    off, code = task.offgrid, task.input_code
    snapped = code.level_to_value(code.value_to_level(off.positions).round())
    rounded = Examples(off.positions, off.angles, task.encode_positions(snapped), off.targets)
    grid = evaluate(net, task.space.examples, task)["position_error_mm"]
    frac = evaluate(net, off, task)["position_error_mm"]
    near = evaluate(net, rounded, task)["position_error_mm"]
    print(f"interpolation (30-61-24 trained on the whole grid, Adam, {epochs} epochs): grid {grid:.1f} mm; "
          f"{len(off)} off-grid targets {frac:.1f} mm with the fractional thermometer unit, "
          f"{near:.1f} mm rounded to the nearest grid point")


if __name__ == "__main__":
    main()
