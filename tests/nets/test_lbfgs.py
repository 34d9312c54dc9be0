"""The one L-BFGS driver (selfteach.nets.lbfgs): known optima, the compact direction, every stop reason,
and the adaptation's use of its reasons (a spent budget is not convergence and never grows the net)."""

import math

import numpy as np
import pytest
import torch

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.development import Development
from selfteach.nets.lbfgs import LBFGS
from selfteach.nets.network import GrowingMLP
from selfteach.nets.stopping import FIT_STOP_REASONS


class Quadratic:
    """F(x) = ½ xᵀAx − bᵀx with A symmetric positive definite: the minimiser is A⁻¹b."""

    def __init__(self, n=40, seed=0):
        g = torch.Generator().manual_seed(seed)
        m = torch.randn(n, n, generator=g, dtype=torch.float64)
        self.a = m @ m.t() / n + 0.1 * torch.eye(n, dtype=torch.float64)
        self.b = torch.randn(n, generator=g, dtype=torch.float64)
        self.x = torch.zeros(n, dtype=torch.float64)
        self.g = torch.zeros(n, dtype=torch.float64)
        self.calls = 0

    def __call__(self):
        self.calls += 1
        ax = self.a @ self.x
        self.g.copy_(ax - self.b)
        return 0.5 * self.x.dot(ax) - self.b.dot(self.x)


class Rosenbrock:
    """The chained Rosenbrock function, minimum 0 at (1, ..., 1), from the classic start (-1.2, 1, -1.2, ...)."""

    def __init__(self, n):
        self.x = torch.ones(n, dtype=torch.float64)
        self.x[0::2] = -1.2
        self.g = torch.zeros(n, dtype=torch.float64)

    def __call__(self):
        x, g = self.x, self.g
        a, b = x[:-1], x[1:]
        g.zero_()
        g[:-1] += -400.0 * a * (b - a * a) - 2.0 * (1.0 - a)
        g[1:] += 200.0 * (b - a * a)
        return (100.0 * (b - a * a) ** 2 + (1.0 - a) ** 2).sum()


def test_the_driver_finds_a_convex_quadratic_s_minimiser():
    q = Quadratic()
    res = LBFGS(q.x, q.g, q, history=10).minimize(500)
    exact = torch.linalg.solve(q.a, q.b)
    assert res.converged and res.reason in ("no_descent", "converged")
    assert (q.x - exact).abs().max() < 1e-6
    assert res.evaluations == q.calls  # every evaluation counted
    assert float(q.g.norm()) < 1e-6  # the buffers hold the accepted point


@pytest.mark.parametrize("n", [2, 4, 6])
def test_the_driver_finds_rosenbrock_s_minimum(n):
    r = Rosenbrock(n)
    res = LBFGS(r.x, r.g, r, history=10).minimize(
        2000, check_every=5, check=lambda i, f: "fitted" if f < 1e-18 else None
    )
    assert res.reason == "fitted", res
    assert (r.x - 1.0).abs().max() < 1e-8


def test_the_compact_direction_is_the_two_loop_recursion_s():
    q = Quadratic(n=30, seed=1)
    drv = LBFGS(q.x, q.g, q, history=5)
    drv.minimize(12, check_every=100)  # 12 iterations: the 5-pair history has wrapped
    assert len(drv.order) == 5
    pairs = [(drv.slots[j, 0].clone(), drv.slots[j, 1].clone()) for j in drv.order]  # oldest first
    s_new, y_new = pairs[-1]
    gamma = float(s_new.dot(y_new) / y_new.dot(y_new))
    g = torch.randn(30, generator=torch.Generator().manual_seed(2), dtype=torch.float64)
    # two-loop recursion (Nocedal & Wright, Algorithm 7.4)
    qv, alphas = g.clone(), []
    for s, y in reversed(pairs):
        a = float(s.dot(qv) / y.dot(s))
        alphas.append(a)
        qv -= a * y
    r = gamma * qv
    for (s, y), a in zip(pairs, reversed(alphas)):
        b = float(y.dot(r) / y.dot(s))
        r += (a - b) * s
    drv.grad.copy_(g)
    drv._direction(gamma)
    assert torch.allclose(drv.d, -r, rtol=1e-9, atol=1e-12)


def test_every_stop_reason_on_purpose():
    reasons = {}
    q = Quadratic()
    reasons["iterations"] = LBFGS(q.x, q.g, q).minimize(3)
    q = Quadratic()
    reasons["evaluations"] = LBFGS(q.x, q.g, q).minimize(100, max_eval=4)
    q = Quadratic()
    reasons["converged"] = LBFGS(q.x, q.g, q).minimize(1000, check_every=5, rtol=0.5)  # a large rtol
    q = Quadratic()
    reasons["precision"] = LBFGS(q.x, q.g, q).minimize(
        1000, check_every=1, check=lambda i, f: "precision" if i == 7 else None
    )
    q = Quadratic()
    reasons["fitted"] = LBFGS(q.x, q.g, q).minimize(
        1000, check_every=1, check=lambda i, f: "fitted" if f < -1 else None
    )
    q = Quadratic()
    q.x.copy_(torch.linalg.solve(q.a, q.b))  # at the minimum already: no descent exists
    reasons["no_descent"] = LBFGS(q.x, q.g, q).minimize(1000)
    assert set(reasons) == set(FIT_STOP_REASONS)
    for want, res in reasons.items():
        assert res.reason == want, (want, res)
    assert reasons["iterations"].iterations == 3 and not reasons["iterations"].converged
    assert reasons["evaluations"].evaluations >= 4 and not reasons["evaluations"].converged
    assert reasons["precision"].iterations == 7 and not reasons["precision"].converged
    assert reasons["converged"].converged and reasons["fitted"].converged and reasons["no_descent"].converged


def test_a_step_that_overflows_is_rejected_by_the_line_search():
    x = torch.tensor([3.0], dtype=torch.float64)
    g = torch.zeros(1, dtype=torch.float64)

    def f():  # exp(x²): a long first step overflows to inf
        g.copy_(2 * x * torch.exp(x * x))
        return torch.exp(x * x).sum()

    res = LBFGS(x, g, f).minimize(200)
    assert math.isfinite(res.loss) and abs(float(x)) < 1e-4


def _net(h=1, seed=0):
    return GrowingMLP(
        6,
        4,
        [h],
        max_hidden=50,
        generator=torch.Generator().manual_seed(seed),
        dtype=torch.float64,
        output_activation="identity",
    )


def _toy(n=16):
    g = torch.Generator().manual_seed(0)
    x = (torch.rand(n, 6, generator=g) > 0.5).to(torch.float64)
    y = torch.stack([x[:, 0], 1 - x[:, 1], x[:, 2] * x[:, 3], (x[:, 4] + x[:, 5]) / 2], dim=1)
    return x, y


def test_a_spent_budget_is_no_convergence_and_never_grows_the_net():
    x, y = _toy()
    net = _net()
    ad = make_adaptation(
        AdaptationSettings(
            optimizer="lbfgs", precision=0.01, max_iterations=5, stop_at_precision=False, check_every=5, rtol=1e-12
        )
    )
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5)))
    assert res.stop_reason == "iterations" and not res.converged
    assert not res.grown and net.hidden_sizes == [1]
    # the same phase with a budget to converge grows (a 1-unit net cannot fit this set to 0.01)
    net = _net()
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.01, max_iterations=3000, stop_at_precision=False, rtol=1e-4)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5, max_stages_per_step=1)))
    assert res.grown and net.hidden_sizes == [6]


def test_adaptation_reports_why_a_phase_ended():
    x, y = _toy()
    net = _net(h=12)
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.05, max_iterations=3000, stop_at_precision=True)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y)
    assert res.stop_reason == "precision" and res.reached and res.max_unit_error <= 0.05
    assert (y - net(x).detach()).abs().max() <= 0.05  # the accepted weights were written back


def test_the_pass_allocates_its_buffers_once():
    x, y = _toy()
    net = _net(h=7)
    flat = FlatMLP(net, x, y, weight_decay=1e-3)
    flat.loss_and_grad()
    pointers = [t.data_ptr() for t in (*flat.acts, *flat.deltas, *flat.slopes, flat.residual, flat.grad, flat.theta)]
    flat.theta.add_(0.01)
    flat.loss_and_grad()
    assert pointers == [
        t.data_ptr() for t in (*flat.acts, *flat.deltas, *flat.slopes, flat.residual, flat.grad, flat.theta)
    ]
    assert np.isfinite(flat.grad.numpy()).all()
