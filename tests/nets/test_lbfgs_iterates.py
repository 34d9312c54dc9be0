"""The L-BFGS driver's bookkeeping (selfteach.nets.lbfgs) computes the reference arithmetic bit for bit.

``Reference`` is a frozen copy of a plain version of the bookkeeping (torch calls, products over the
whole history, fancy indexing, fresh arrays): the same line search and loop drive both, so any change
to how the direction, the kept pairs and the slopes are computed that alters one rounding shows here
as a θ that is not exactly equal.
"""

import numpy as np
import pytest
import torch
from scipy.linalg.blas import dtrsv

from selfteach.nets.backprop import FlatMLP
from selfteach.nets.lbfgs import LBFGS


class Reference(LBFGS):
    """The driver's bookkeeping as plain calls: the arithmetic the optimised methods must reproduce."""

    def __init__(self, theta, grad, objective, history):
        chrono = [(start + np.arange(history)) % history for start in range(history)]
        self.ref_s_rows = [2 * c for c in chrono]
        self.ref_y_rows = [2 * c + 1 for c in chrono]
        super().__init__(theta, grad, objective, history)
        m, n, dtype = self.m, theta.numel(), theta.dtype
        self.slots = torch.zeros(m, 2, n, dtype=dtype)
        self.pairs = self.slots.view(2 * m, n)
        self.pairs_t = self.pairs.t()
        self.proj = torch.zeros(2 * m, dtype=dtype)
        self.coef = torch.zeros(2 * m, dtype=dtype)
        self.proj_np, self.coef_np = self.proj.numpy(), self.coef.numpy()
        self.cross = torch.empty(2, 2 * m, dtype=dtype)
        self.cross_row = self.cross.numpy()[1]
        self.r_mat = np.zeros((m, m), order="F")
        self.yy = np.zeros((m, m))
        self.oldest = self.k = 0
        self._index()

    def _slope(self):
        return float(self.grad.dot(self.d))

    def _set_point(self, t):
        torch.add(self.x0, self.d, alpha=t, out=self.theta)

    def _forget(self):
        self.oldest = self.k = 0
        self._index()
        self.slots.zero_()

    def _index(self):
        self.s_idx = self.ref_s_rows[self.oldest][: self.k]
        self.y_idx = self.ref_y_rows[self.oldest][: self.k]

    def _direction(self, gamma):
        k = self.k
        if k == 0:
            torch.mul(self.grad, -gamma, out=self.d)
            return
        torch.mv(self.pairs, self.grad, out=self.proj)
        p, s_idx, y_idx = self.proj_np, self.s_idx, self.y_idx
        r_mat = self.r_mat[:k, :k]
        r = dtrsv(r_mat, p[s_idx])
        inner = np.diagonal(r_mat) * r + gamma * (self.yy[:k, :k] @ r - p[y_idx])
        c = self.coef_np
        c[:] = 0.0
        c[s_idx] = dtrsv(r_mat, inner, trans=1)
        c[y_idx] = -gamma * r
        torch.addmv(self.grad, self.pairs_t, self.coef, beta=-gamma, alpha=-1.0, out=self.d)

    def _keep_pair(self, t, ys):
        m, k, r_mat, yy = self.m, self.k, self.r_mat, self.yy
        if k == m:
            slot = self.oldest
            self.oldest = (slot + 1) % m
            k -= 1
            r_mat[:-1, :-1] = r_mat[1:, 1:].copy()
            yy[:-1, :-1] = yy[1:, 1:].copy()
        else:
            slot = k
        new = self.slots[slot]
        torch.mul(self.d, t, out=new[0])
        torch.sub(self.grad, self.g0, out=new[1])
        torch.mm(new, self.pairs_t, out=self.cross)
        q = self.cross_row
        y_y_new = q[self.y_idx[-k:]] if k else q[:0]
        r_mat[:k, k] = q[self.s_idx[-k:]] if k else q[:0]
        r_mat[k, :k] = 0.0
        r_mat[k, k] = ys
        yy[:k, k] = y_y_new
        yy[k, :k] = y_y_new
        yy_new = yy[k, k] = q[2 * slot + 1]
        self.k = k + 1
        self._index()
        return ys / yy_new


def _fit(driver_class, sizes, members, n, history, iterations, dtype, seed):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(n, sizes[0], generator=g, dtype=torch.float64).to(dtype)
    y = torch.rand(n, sizes[-1], generator=g, dtype=torch.float64).to(dtype)
    flat = FlatMLP.batched(sizes, members, x, y, weight_decay=1e-4, dtype=dtype)
    flat.initialise(0.5, torch.Generator().manual_seed(seed + 1))
    losses = []
    drv = driver_class(flat.theta, flat.grad, flat.loss_and_grad, history)
    res = drv.minimize(iterations, check_every=1, check=lambda _i, f: losses.append(f))
    return res, losses, flat.theta.clone(), drv


@pytest.mark.parametrize(
    "sizes,members,n,history,iterations,dtype",
    [
        ([30, 9, 24], 1, 40, 20, 150, torch.float64),  # the task's shape: the history fills, then wraps
        ([30, 9, 24], 1, 40, 20, 12, torch.float64),  # a fit shorter than the history: fill only
        ([6, 5, 4], 3, 16, 3, 80, torch.float64),  # a committee, a short history wrapping many times
        ([6, 7, 4], 1, 16, 5, 60, torch.float32),  # float32 buffers
    ],
)
def test_the_iterates_are_the_reference_arithmetic_s_bit_for_bit(sizes, members, n, history, iterations, dtype):
    ref, ref_losses, ref_theta, _ = _fit(Reference, sizes, members, n, history, iterations, dtype, seed=3)
    res, losses, theta, drv = _fit(LBFGS, sizes, members, n, history, iterations, dtype, seed=3)
    assert ref.iterations > min(history, iterations) // 2  # the fit moved through the history
    assert res == ref
    assert losses == ref_losses  # F at every iteration, exactly
    assert torch.equal(theta, ref_theta)
    assert drv.order == [(drv.oldest + i) % drv.m for i in range(drv.k)]


@pytest.mark.parametrize("dtype", [torch.float64, torch.float32])
def test_a_history_forgotten_midway_refills_as_the_reference_s(dtype):
    """A restart from steepest descent (γ kept, stale rows in R, YY and the coefficients) stays bit-identical."""
    out = []
    for cls in (Reference, LBFGS):
        held = []

        def check(i, _f, held=held):
            if i in (9, 23, 31):  # mid-fill, just after a wrap, and again
                held[0]._forget()

        g = torch.Generator().manual_seed(5)
        x = torch.rand(24, 6, generator=g, dtype=torch.float64).to(dtype)
        y = torch.rand(24, 4, generator=g, dtype=torch.float64).to(dtype)
        flat = FlatMLP.batched([6, 8, 4], 1, x, y, weight_decay=1e-4, dtype=dtype)
        flat.initialise(0.5, torch.Generator().manual_seed(6))
        held.append(cls(flat.theta, flat.grad, flat.loss_and_grad, 6))
        res = held[0].minimize(60, check_every=1, check=check)
        out.append((res, flat.theta.clone()))
    (ref, ref_theta), (res, theta) = out
    assert ref.iterations == 60
    assert res == ref and torch.equal(theta, ref_theta)
