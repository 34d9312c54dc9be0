"""The L-BFGS driver (selfteach.nets.lbfgs) computes the iterates of a frozen reference bit for bit.

``Reference`` is a frozen copy of the driver in its plainest form (compact directions over a
(2m, n) history by plain torch calls, products over the whole history, the strong-Wolfe search, the
loop): a faster bookkeeping, or the driver reshaped (one driver per member over a batched pass), must
keep every rounding, trial and stop, and any that does not shows here as a θ, an F or a FitResult
that is not exactly equal.
"""

import math
from collections.abc import Callable

import numpy as np
import pytest
import torch
from scipy.linalg.blas import dtrsv as _dtrsv
from torch import Tensor

from selfteach.nets.backprop import FlatMLP
from selfteach.nets.lbfgs import LBFGS
from selfteach.nets.stopping import FitResult, StopRules


def _cubic_min(x1: float, f1: float, g1: float, x2: float, f2: float, g2: float, lo: float, hi: float) -> float:
    """The minimiser of the cubic through (x1, f1, g1) and (x2, f2, g2), clipped to [lo, hi]."""
    d1 = g1 + g2 - 3.0 * (f1 - f2) / (x1 - x2)
    d2_square = d1 * d1 - g1 * g2
    if d2_square >= 0.0:
        d2 = math.sqrt(d2_square)
        if x1 <= x2:
            t = x2 - (x2 - x1) * ((g2 + d2 - d1) / (g2 - g1 + 2.0 * d2))
        else:
            t = x1 - (x1 - x2) * ((g1 + d2 - d1) / (g1 - g2 + 2.0 * d2))
        if math.isfinite(t):
            return min(max(t, lo), hi)
    return 0.5 * (lo + hi)


class Reference:
    """The driver's arithmetic, frozen: the iterates every faster or reshaped driver must reproduce."""

    def __init__(self, theta: Tensor, grad: Tensor, objective: Callable[[], Tensor | float], history: int) -> None:
        self.theta, self.grad, self.objective = theta, grad, objective
        self.m = m = int(history)
        n, dtype = theta.numel(), theta.dtype
        self.slots = torch.zeros(m, 2, n, dtype=dtype)  # slot j: s_j, y_j (rows 2j, 2j + 1 of pairs)
        self.pairs = self.slots.view(2 * m, n)
        self.pairs_t = self.pairs.t()
        self.x0 = torch.empty(n, dtype=dtype)  # the last accepted point
        self.g0 = torch.empty(n, dtype=dtype)  # its gradient
        self.d = torch.empty(n, dtype=dtype)  # the search direction
        self.proj = torch.zeros(2 * m, dtype=dtype)  # [S; Y] g
        self.coef = torch.zeros(2 * m, dtype=dtype)  # the direction's coefficients on [S; Y]
        self.proj_np, self.coef_np = self.proj.numpy(), self.coef.numpy()
        self.cross = torch.empty(2, 2 * m, dtype=dtype)  # [s; y] [S; Y]^T
        self.cross_row = self.cross.numpy()[1]  # y . [S; Y]: the only row the history needs
        # In chronological order (0 = oldest of the k pairs kept): R[i, j] = s_i . y_j for i <= j
        # (upper triangular, Fortran order for BLAS trsv) and YY[i, j] = y_i . y_j.
        self.r_mat = np.zeros((m, m), order="F")
        self.yy = np.zeros((m, m))
        # The kept pairs are slots oldest, oldest + 1, ... (mod m): for every oldest slot and count k
        # the rows of their s_i and y_i in ``pairs``, and the views of R and YY for k pairs, made once.
        chrono = [(start + np.arange(m)) % m for start in range(m)]
        self._s_rows = [2 * c for c in chrono]
        self._y_rows = [2 * c + 1 for c in chrono]
        self._r_views = [self.r_mat[:k, :k] for k in range(m + 1)]
        self._yy_views = [self.yy[:k, :k] for k in range(m + 1)]
        self._diag_views = [np.diagonal(v) for v in self._r_views]
        self.oldest = 0  # the slot of the oldest kept pair
        self.k = 0  # how many pairs are kept
        self._index()
        self.evaluations = 0

    # ------------------------------------------------------------------ pieces
    def _evaluate(self) -> float:
        self.evaluations += 1
        return float(self.objective())

    def _set_point(self, t: float) -> None:
        torch.add(self.x0, self.d, alpha=t, out=self.theta)

    def _forget(self) -> None:
        self.oldest = self.k = 0
        self._index()
        self.slots.zero_()

    def _direction(self, gamma: float) -> None:
        k = self.k
        if k == 0:
            torch.mul(self.grad, -gamma, out=self.d)
            return
        torch.mv(self.pairs, self.grad, out=self.proj)  # [S; Y]^T g, by slot
        p, s_idx, y_idx = self.proj_np, self.s_idx, self.y_idx
        r_mat = self._r_views[k]
        r = _dtrsv(r_mat, p[s_idx])  # R^{-1} S^T g
        inner = self._diag_views[k] * r + gamma * (self._yy_views[k] @ r - p[y_idx])
        c = self.coef_np
        if k < self.m:  # the empty slots' rows of pairs are zero; so are their coefficients
            c[:] = 0.0
        c[s_idx] = _dtrsv(r_mat, inner, trans=1)  # R^{-T} (...)
        c[y_idx] = -gamma * r
        # H g = γ g + S top − γ Y r; d = −H g
        torch.addmv(self.grad, self.pairs_t, self.coef, beta=-gamma, alpha=-1.0, out=self.d)

    def _keep_pair(self, t: float, ys: float) -> float:
        m, k, r_mat, yy = self.m, self.k, self.r_mat, self.yy
        if k == m:  # drop the oldest: its slot takes the new pair
            slot = self.oldest
            self.oldest = (slot + 1) % m
            k -= 1
            r_mat[:-1, :-1] = r_mat[1:, 1:]  # numpy copies overlapping blocks through a buffer
            yy[:-1, :-1] = yy[1:, 1:]
        else:
            slot = k
        new = self.slots[slot]
        torch.mul(self.d, t, out=new[0])
        torch.sub(self.grad, self.g0, out=new[1])
        torch.mm(new, self.pairs_t, out=self.cross)  # the new pair against every slot
        q = self.cross_row
        y_y_new = q[self.y_idx[-k:]] if k else q[:0]  # y_i . y_new
        r_mat[:k, k] = q[self.s_idx[-k:]] if k else q[:0]  # s_i . y_new
        r_mat[k, :k] = 0.0
        r_mat[k, k] = ys
        yy[:k, k] = y_y_new
        yy[k, :k] = y_y_new
        yy_new = yy[k, k] = q[2 * slot + 1]
        self.k = k + 1
        self._index()
        return ys / yy_new

    def _index(self) -> None:
        self.s_idx = self._s_rows[self.oldest][: self.k]
        self.y_idx = self._y_rows[self.oldest][: self.k]

    def _line_search(self, f: float, gtd: float, t: float, max_eval: int) -> tuple[float, float, float, bool]:
        c1, c2, tol = 1e-4, 0.9, 1e-9
        budget = max_eval - self.evaluations
        self._set_point(t)
        f_new = self._evaluate()
        gtd_new = float(self.grad.dot(self.d))
        last_t = t
        t_prev, f_prev, gtd_prev = 0.0, f, gtd
        done = False
        trials = 1
        bracket = bracket_f = bracket_g = None
        while trials < budget:
            if not math.isfinite(f_new) or f_new > f + c1 * t * gtd or (trials > 2 and f_new >= f_prev):
                bracket, bracket_f, bracket_g = [t_prev, t], [f_prev, f_new], [gtd_prev, gtd_new]
                break
            if abs(gtd_new) <= -c2 * gtd:
                bracket, bracket_f, bracket_g, done = [t], [f_new], [gtd_new], True
                break
            if gtd_new >= 0:
                bracket, bracket_f, bracket_g = [t_prev, t], [f_prev, f_new], [gtd_prev, gtd_new]
                break
            lo, hi = t + 0.01 * (t - t_prev), t * 10.0
            t_next = _cubic_min(t_prev, f_prev, gtd_prev, t, f_new, gtd_new, lo, hi)
            t_prev, f_prev, gtd_prev = t, f_new, gtd_new
            t = t_next
            t = lo if not math.isfinite(t) else t
            self._set_point(t)
            f_new = self._evaluate()
            gtd_new = float(self.grad.dot(self.d))
            last_t = t
            trials += 1
        if bracket is None:  # budget spent while still extrapolating
            bracket, bracket_f, bracket_g = [t_prev, t], [f_prev, f_new], [gtd_prev, gtd_new]
        if not done:
            d_norm = float(self.d.abs().max())
            insufficient = False
            low, high = (0, 1) if bracket_f[0] <= bracket_f[1] else (1, 0)
            while trials < budget:
                if abs(bracket[1] - bracket[0]) * d_norm < tol:
                    break
                bmin, bmax = min(bracket), max(bracket)
                f0, f1 = bracket_f
                if not math.isfinite(f0) or not math.isfinite(f1):
                    t = 0.5 * (bmin + bmax)
                else:
                    t = _cubic_min(bracket[0], f0, bracket_g[0], bracket[1], f1, bracket_g[1], bmin, bmax)
                eps = 0.1 * (bmax - bmin)
                if min(bmax - t, t - bmin) < eps:
                    if insufficient or t >= bmax or t <= bmin:
                        t = bmax - eps if abs(t - bmax) < abs(t - bmin) else bmin + eps
                        insufficient = False
                    else:
                        insufficient = True
                else:
                    insufficient = False
                self._set_point(t)
                f_new = self._evaluate()
                gtd_new = float(self.grad.dot(self.d))
                last_t = t
                trials += 1
                if not math.isfinite(f_new) or f_new > f + c1 * t * gtd or f_new >= bracket_f[low]:
                    bracket[high], bracket_f[high], bracket_g[high] = t, f_new, gtd_new
                    low, high = (0, 1) if bracket_f[0] <= bracket_f[1] else (1, 0)
                else:
                    if abs(gtd_new) <= -c2 * gtd:
                        done = True
                    elif gtd_new * (bracket[high] - bracket[low]) >= 0:
                        bracket[high], bracket_f[high], bracket_g[high] = bracket[low], bracket_f[low], bracket_g[low]
                    bracket[low], bracket_f[low], bracket_g[low] = t, f_new, gtd_new
                    if done:
                        break
            t, f_new = bracket[low], bracket_f[low]
        else:
            t, f_new = bracket[0], bracket_f[0]
        if not (math.isfinite(f_new) and f_new < f) or t == 0.0:
            self.theta.copy_(self.x0)  # nothing lower: back to x0, evaluated again so that the pass holds it
            self._evaluate()
            return 0.0, f, gtd, False
        if t != last_t:  # the pass holds another trial: evaluate the accepted point again
            self._set_point(t)
            f_new = self._evaluate()
            gtd_new = float(self.grad.dot(self.d))
        return t, f_new, gtd_new, True

    # ------------------------------------------------------------------ driver
    def minimize(
        self,
        max_iter: int,
        max_eval: int | None = None,
        check_every: int = 25,
        rtol: float = 0.0,
        check: Callable[[int, float], str | None] | None = None,
    ) -> FitResult:
        max_eval = 10 * max(int(max_iter), 1) if max_eval is None else int(max_eval)
        self.evaluations = 0
        theta, grad, d = self.theta, self.grad, self.d
        f = self._evaluate()
        if not math.isfinite(f):
            return FitResult("no_descent", 0, self.evaluations, f)
        gamma = 1.0
        self._forget()
        stop = StopRules(f, max_iter, max_eval, check_every, rtol, check)
        it = 0
        while True:
            reason = stop(it, f, self.evaluations)
            if reason is not None:
                break
            self._direction(gamma)
            gtd = float(grad.dot(d))
            if not gtd < 0.0:  # not a descent direction: restart from steepest descent
                if not self.k:
                    reason = "no_descent"
                    break
                gamma = 1.0
                self._forget()
                self._direction(gamma)
                gtd = float(grad.dot(d))
                if not gtd < 0.0:
                    reason = "no_descent"
                    break
            t0 = min(1.0, 1.0 / float(grad.abs().sum())) if not self.k else 1.0
            self.x0.copy_(theta)
            self.g0.copy_(grad)
            t, f_new, gtd_new, found = self._line_search(f, gtd, t0, max_eval)
            if not found:
                reason = "no_descent" if self.evaluations < max_eval else "evaluations"
                break
            it += 1
            ys = t * (gtd_new - gtd)  # s . y
            if ys > 1e-10:  # else the pair is dropped (curvature too small to keep)
                gamma = self._keep_pair(t, ys)
            f = f_new
        return FitResult(reason, it, self.evaluations, f)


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
        ([30, 61, 24], 1, 100, 20, 60, torch.float64),  # the benchmark's net: the history fills, then wraps
        ([30, 9, 24], 1, 40, 20, 150, torch.float64),
        ([30, 9, 24], 1, 40, 20, 12, torch.float64),  # a fit shorter than the history: fill only
        ([6, 5, 4], 3, 16, 3, 80, torch.float64),  # a committee, a short history wrapping many times
        ([6, 7, 4], 1, 16, 5, 60, torch.float32),  # float32 buffers
    ],
)
def test_the_driver_s_iterates_are_the_frozen_reference_s_bit_for_bit(sizes, members, n, history, iterations, dtype):
    ref, ref_losses, ref_theta, _ = _fit(Reference, sizes, members, n, history, iterations, dtype, seed=3)
    res, losses, theta, _ = _fit(LBFGS, sizes, members, n, history, iterations, dtype, seed=3)
    assert ref.iterations > min(history, iterations) // 2  # the fit moved through the history
    assert res == ref
    assert losses == ref_losses  # F at every iteration, exactly
    assert torch.equal(theta, ref_theta)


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
