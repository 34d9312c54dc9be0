"""Does torch.compile beat the hand-written L-BFGS objective? One measurement for docs/BENCHMARKS.md.

Times ``selfteach.nets.backprop.FlatMLP.loss_and_grad`` (preallocated buffers, no autograd) against the
same arithmetic written as plain eager tensor code and that code under ``torch.compile``, for the
30-61-24 net on 250 examples, float64, one intra-op thread; medians of 5 repeats.

Usage: python probes/bench_compile.py        (the compile takes about 30 s)
"""

import statistics
import time

import torch

from selfteach.nets.backprop import FlatMLP
from selfteach.nets.network import GrowingMLP

N, HIDDEN, ALPHA = 250, 61, 1e-4


def milliseconds(call, calls: int = 2000, repeats: int = 5) -> float:
    for _ in range(50):
        call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls // repeats):
            call()
        times.append((time.perf_counter() - start) / (calls // repeats))
    return statistics.median(times) * 1e3


def main() -> None:
    torch.set_num_threads(1)
    g = torch.Generator().manual_seed(0)
    x = (torch.rand(N, 30, generator=g) > 0.5).double()
    y = torch.rand(N, 24, generator=g).double()
    net = GrowingMLP(30, 24, [HIDDEN], generator=g, dtype=torch.float64, output_activation="identity")
    flat = FlatMLP(net, x, y, ALPHA)
    w1, b1, w2, b2 = (
        t[0].clone() for t in (flat.weights[0], flat.biases[0], flat.weights[1], flat.biases[1])
    )  # member 0 of K = 1

    def functional(w1, b1, w2, b2):
        a = torch.sigmoid(torch.addmm(b1, x, w1.t()))
        d = torch.addmm(b2, a, w2.t()) - y
        loss = (d * d).sum() + ALPHA * ((w1 * w1).sum() + (w2 * w2).sum())
        d = 2 * d
        d1 = (d @ w2) * a * (1 - a)
        return loss, d1.t() @ x + 2 * ALPHA * w1, d1.sum(0), d.t() @ a + 2 * ALPHA * w2, d.sum(0)

    hand = milliseconds(flat.loss_and_grad)
    eager = milliseconds(lambda: functional(w1, b1, w2, b2))
    start = time.perf_counter()
    compiled_fn = torch.compile(functional)
    compiled_fn(w1, b1, w2, b2)
    compile_seconds = time.perf_counter() - start
    compiled = milliseconds(lambda: compiled_fn(w1, b1, w2, b2))
    print(
        f"(N, h) = ({N}, {HIDDEN}), float64, 1 thread: hand-written FlatMLP {hand:.3f} ms, "
        f"the same math as eager code {eager:.3f} ms, torch.compile {compiled:.3f} ms "
        f"(compile {compile_seconds:.1f} s)"
    )


if __name__ == "__main__":
    main()
