"""One full-batch L-BFGS driver: compact-form two-loop-free directions over preallocated buffers.

Everything that trains a net to convergence (the learner's adaptation, the committee) minimises a
smooth objective F(θ) whose value and gradient come from one hand-written pass
(:class:`selfteach.nets.backprop.FlatMLP`). This module is the optimiser around that pass.

Why not ``torch.optim.LBFGS`` or ``scipy.optimize.minimize(method="L-BFGS-B")`` (docs/BENCHMARKS.md
measures all three at (N, h) = (250, 61), n = 3,379 weights, m = 20 pairs): torch's LBFGS runs the
two-loop recursion as 4m tiny tensor calls per iteration and its strong-Wolfe search clones the
gradient at every trial, several times the pass's own time; scipy's compiled L-BFGS-B (the C code
since 1.15) spends about 0.5 ms of its own per iteration at these sizes (its generalised Cauchy
point and subspace minimisation are O(m n) loops written for bounds this problem does not have),
again more than the pass. Here an iteration is two matrix-vector products with the (2m, n)
history buffer (the compact representation of Byrd, Nocedal & Schnabel 1994 for H_k: S^T g and
Y^T g in one product, the direction in another), a few m x m solves, and a strong-Wolfe line search
(the bracketing and cubic zoom of torch.optim.lbfgs, on Python floats: a trial point needs only
F and the slope gᵀd, so no gradient is copied). The bookkeeping allocates nothing per iteration
(the history's rows for every oldest slot and the views of R and YY for every history length are
made once): between two passes every call counts, because the pass leaves the caches cold
(docs/BENCHMARKS.md, "Driver").

The stop rules are those of docs/METHOD.md §3 (:class:`selfteach.nets.stopping.StopRules`), asked
once an iteration; ``no_descent`` here means the line search found no lower point along a descent
direction (or none exists).

Every stop leaves θ at the accepted point with the pass's buffers (its outputs, ``grad``) holding
that point's evaluation. Deterministic: the same θ and data give the same iterates.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator

import numpy as np
import torch
from scipy.linalg.blas import dtrsv as _dtrsv  # R^{-1} v (trans=1: R^{-T} v), R upper triangular
from torch import Tensor

from ..config.settings import HISTORY_SIZE
from .stopping import FitResult, StopRules

__all__ = ["LBFGS"]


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


class LBFGS:
    """Minimises ``objective`` over the flat vector ``theta`` in place, with ``m = history`` curvature pairs.

    ``objective()`` evaluates F at the current ``theta``, writes ∇F into ``grad`` and returns F
    (a float or a 0-d tensor). The buffers (history, the last point and gradient, the direction)
    are allocated once here; :meth:`minimize` may be called many times (a fresh history each call).
    """

    # Passes over the data an iteration makes beyond its evaluations of F (T counts both): none.
    passes_per_iteration = 0

    def __init__(
        self, theta: Tensor, grad: Tensor, objective: Callable[[], Tensor | float], history: int = HISTORY_SIZE
    ) -> None:
        if theta.dim() != 1 or grad.shape != theta.shape:
            raise ValueError(f"theta and grad must be flat vectors of one size, got {theta.shape} and {grad.shape}")
        if history < 1:
            raise ValueError(f"history must be >= 1 curvature pairs, got {history}")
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

    @property
    def order(self) -> list[int]:
        """The slot of every kept pair, oldest first."""
        return [(self.oldest + i) % self.m for i in range(self.k)]

    # ------------------------------------------------------------------ pieces
    def _evaluated(self):
        """F at the current θ: yields to whoever evaluates it (``grad`` filled) and is sent F."""
        self.evaluations += 1
        return float((yield))

    def _set_point(self, t: float) -> None:
        torch.add(self.x0, self.d, alpha=t, out=self.theta)

    def _forget(self) -> None:
        """An empty history (steepest descent next)."""
        self.oldest = self.k = 0
        self._index()
        self.slots.zero_()

    def _direction(self, gamma: float) -> None:
        """d = −H g by the compact representation of the kept pairs (Byrd, Nocedal & Schnabel 1994, eq. 3.13)."""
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
        """Store s = t d, y = g_new − g_old (overwriting the oldest pair when m are kept); returns γ."""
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
        """The rows of the kept s_i and y_i in ``pairs``, oldest first."""
        self.s_idx = self._s_rows[self.oldest][: self.k]
        self.y_idx = self._y_rows[self.oldest][: self.k]

    def _line_search(self, f: float, gtd: float, t: float, max_eval: int):
        """Strong-Wolfe search along d from x0 (F = f, slope gtd < 0), first trial step t.

        A generator of :meth:`steps` (``yield from``): it yields at every point it needs evaluated and
        returns (accepted t, F there, the slope gᵀd there, found); θ, ``grad`` and the pass hold the
        accepted point.
        ``found`` is False when no point lower than x0 was found (t = 0: θ is x0 again).
        """
        c1, c2, tol = 1e-4, 0.9, 1e-9
        budget = max_eval - self.evaluations
        self._set_point(t)
        f_new = yield from self._evaluated()
        gtd_new = float(self.grad.dot(self.d))
        last_t = t
        t_prev, f_prev, gtd_prev = 0.0, f, gtd
        done = False
        trials = 1
        # the bracketing points' steps, F and slopes: set together, two points or (done) the accepted one
        bracket: list[float] | None = None
        bracket_f: list[float] | None = None
        bracket_g: list[float] | None = None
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
            f_new = yield from self._evaluated()
            gtd_new = float(self.grad.dot(self.d))
            last_t = t
            trials += 1
        if bracket is None or bracket_f is None or bracket_g is None:  # budget spent while still extrapolating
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
                f_new = yield from self._evaluated()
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
            yield from self._evaluated()
            return 0.0, f, gtd, False
        if t != last_t:  # the pass holds another trial: evaluate the accepted point again
            self._set_point(t)
            f_new = yield from self._evaluated()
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
        """Run from the current ``theta`` with an empty history until a stop rule holds (:meth:`steps`,
        every point evaluated by ``objective``)."""
        run = self.steps(max_iter, max_eval, check_every, rtol, check)
        try:
            next(run)
            while True:
                run.send(self.objective())
        except StopIteration as stop:
            return stop.value

    def steps(
        self,
        max_iter: int,
        max_eval: int | None = None,
        check_every: int = 25,
        rtol: float = 0.0,
        check: Callable[[int, float], str | None] | None = None,
    ) -> Generator[None, Tensor | float, FitResult]:
        """:meth:`minimize` as a generator: it yields each time ``theta`` holds a point to evaluate, is sent
        F there (with ∇F written into ``grad``), and returns the :class:`FitResult`.

        This is how K members run K drivers over one batched pass (:mod:`selfteach.nets.members`): each
        driver keeps its own history, line search and stop, and one pass evaluates every member's point.

        ``check(iterations, F)`` is called at the start and every ``check_every`` iterations, at the
        accepted point (the pass's buffers hold it); a string it returns is the stop reason. Then
        the relative fall of F over those iterations is tested against ``rtol``.
        """
        max_eval = 10 * max(int(max_iter), 1) if max_eval is None else int(max_eval)
        self.evaluations = 0
        theta, grad, d = self.theta, self.grad, self.d
        f = yield from self._evaluated()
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
            t, f_new, gtd_new, found = yield from self._line_search(f, gtd, t0, max_eval)
            if not found:
                reason = "no_descent" if self.evaluations < max_eval else "evaluations"
                break
            it += 1
            ys = t * (gtd_new - gtd)  # s . y
            if ys > 1e-10:  # else the pair is dropped (curvature too small to keep)
                gamma = self._keep_pair(t, ys)
            f = f_new
        return FitResult(reason, it, self.evaluations, f)
