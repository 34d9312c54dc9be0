"""One measurement for docs/BENCHMARKS.md: the hand-written L-BFGS objective (selfteach.backprop.FlatMLP)
against the same arithmetic as plain eager tensor code and under torch.compile, at (N, h) = (250, 61),
float64, one thread. Usage: python scripts/bench_compile.py (the compile takes about 30 s)."""
import statistics as st
import time

import torch

torch.set_num_threads(1)
from selfteach.network import GrowingMLP
from selfteach.backprop import FlatMLP
N, h = 250, 61
g = torch.Generator().manual_seed(0)
x = (torch.rand(N, 30, generator=g) > 0.5).double(); y = torch.rand(N, 24, generator=g).double()
net = GrowingMLP(30, 24, [h], generator=g, dtype=torch.float64, output_activation="identity")
flat = FlatMLP(net, x, y, 1e-4)
def bench(f, n=2000):
    for _ in range(50): f()
    ts = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(n // 5): f()
        ts.append((time.perf_counter() - t) / (n // 5))
    return st.median(ts) * 1e3
W1, b1, W2, b2 = [t.clone() for t in (flat.weights[0], flat.biases[0], flat.weights[1], flat.biases[1])]
def pure(W1, b1, W2, b2):
    a = torch.sigmoid(torch.addmm(b1, x, W1.t()))
    out = torch.addmm(b2, a, W2.t())
    d = out - y
    loss = (d * d).sum() + 1e-4 * ((W1 * W1).sum() + (W2 * W2).sum())
    d2 = 2 * d
    gW2 = d2.t() @ a + 2e-4 * W2; gb2 = d2.sum(0)
    d1 = (d2 @ W2) * a * (1 - a)
    gW1 = d1.t() @ x + 2e-4 * W1; gb1 = d1.sum(0)
    return loss, gW1, gb1, gW2, gb2
eager = bench(lambda: flat.loss_and_grad())
puree = bench(lambda: pure(W1, b1, W2, b2))
t = time.perf_counter()
try:
    comp = torch.compile(pure)
    comp(W1, b1, W2, b2)
    ct = time.perf_counter() - t
    compiled = bench(lambda: comp(W1, b1, W2, b2))
except Exception as e:
    ct, compiled = float('nan'), float('nan'); print("compile failed:", type(e).__name__, str(e)[:200])
print(f"(N, h) = ({N}, {h}) float64: hand-written FlatMLP {eager:.3f} ms, same math eager functional {puree:.3f} ms, torch.compile {compiled:.3f} ms (compile {ct:.1f} s)")
