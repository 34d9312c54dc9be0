"""Levenberg-Marquardt for the learner's nets: Gauss-Newton steps on the sum of squares, damped.

The objective of :class:`selfteach.nets.backprop.FlatMLP` is a sum of squares plus an L2 penalty,

    F(θ) = Σ_k [ Σ_p c_kp Σ_i (f_ki(x_p; θ_k) − y_pi)² + α ‖W_k‖² ],

and at the sizes of this task (a few hundred examples, a few hundred to a few thousand weights) its
Jacobian fits in memory. Levenberg-Marquardt uses it: with J_k the Jacobian of member k's weighted
residuals √c_kp (f_ki − y_pi) and g_k = J_kᵀ r_k + α W_k (half the gradient), a step δ_k solves

    (J_kᵀ J_k + α I_W + λ_k D_k) δ_k = −g_k,     D_k = diag(J_kᵀ J_k) + ε   (Marquardt's scaling)

and is taken when it lowers F_k; λ_k follows Nielsen's rule (1999): after a step with gain ratio
ρ > 0, λ ← λ · max(1/3, 1 − (2ρ − 1)³); after a rejected one λ ← λ ν, ν ← 2ν. Measured on the
bench's scikit-learn cases (docs/BENCHMARKS.md) it reaches scikit-learn's final objective in 12-35
iterations where L-BFGS needs 1,000-2,400. The members of an ensemble are independent problems
(F is a sum of theirs): each has its own λ and takes its own steps, all solved in one batched call.

The linear algebra takes the cheaper side: with more residuals than weights (N·O ≥ n) the n × n
normal matrix JᵀJ and a Cholesky solve; with fewer, the N·O × N·O matrix J D⁻¹ Jᵀ and the
Woodbury identity (JᵀJ + D)⁻¹ = D⁻¹ − D⁻¹Jᵀ (I + J D⁻¹ Jᵀ)⁻¹ J D⁻¹, which gives the same step.

The stop rules are the L-BFGS driver's (:mod:`selfteach.nets.stopping`, docs/METHOD.md §3): the
caller's ``check`` and the relative fall of F over ``check_every`` iterations, ``no_descent`` when
no member finds a lower point at any damping, and the ``iterations``/``evaluations`` budgets. An
iteration is one Jacobian and one or more trial evaluations. Every stop leaves θ at the accepted
point and the pass's buffers (outputs, residuals) holding it. Deterministic on the CPU.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import torch
from torch import Tensor

from .backprop import FlatMLP
from .stopping import FitResult, StopRules

__all__ = ["LevenbergMarquardt"]

_MAX_DAMPING = 1e16  # a member whose λ passes this found no lower point: it stays where it is
_DIAG_FLOOR = 1e-10  # ε of D = diag(JᵀJ) + ε: a unit with no curvature still gets a damped, finite step
MAX_JACOBIAN_BYTES = 2 * 1024**3  # a larger Jacobian is refused: LM is for small nets (L-BFGS needs no J)


class LevenbergMarquardt:
    """Minimises a :class:`FlatMLP`'s objective over its θ in place by Levenberg-Marquardt steps.

    Buffers (the Jacobian, the normal matrices) are sized for the pass's batch once; :meth:`minimize`
    may be called many times (λ starts at ``damping`` each call).
    """

    # Passes over the data an iteration makes beyond its evaluations of F (T counts both): its Jacobian.
    # The normal equations (N·O·n² multiply-adds) are not weight modifications and are not counted.
    passes_per_iteration = 1

    def __init__(self, flat: FlatMLP, damping: float = 1e-3) -> None:
        if not damping > 0.0:
            raise ValueError(f"the initial damping must be > 0, got {damping}")
        self.flat = flat
        self.damping = float(damping)
        k, dtype = flat.members, flat.dtype
        self.index = flat.member_index()  # (K, n_k): member k's entries of θ
        self.n = n = self.index.shape[1]
        self.num_weight_entries = flat.member_weight_entries  # per member (skip readouts included)
        self.decay = torch.zeros(n, dtype=dtype)
        self.decay[: self.num_weight_entries] = flat.weight_decay
        self.theta_k = torch.empty(k, n, dtype=dtype)  # member-major copy of θ
        self.evaluations = 0
        self._size_buffers()

    def _size_buffers(self) -> None:
        flat, k, n = self.flat, self.flat.members, self.n
        rows = flat.num_examples * flat.sizes[-1]
        size = k * rows * n * flat.theta.element_size()
        if size > MAX_JACOBIAN_BYTES:
            raise ValueError(
                f"adaptation.optimizer=lm: this phase's Jacobian would take {size / 1024**3:.1f} GiB "
                f"({k} member(s) x {flat.num_examples} examples x {flat.sizes[-1]} outputs x {n} weights; "
                f"at most {MAX_JACOBIAN_BYTES / 1024**3:.0f} GiB): use adaptation.optimizer=lbfgs, which needs none"
            )
        self.rows = rows
        self.jac = torch.empty(k, flat.num_examples, flat.sizes[-1], n, dtype=flat.dtype)
        self.jac2 = self.jac.view(k, rows, n)
        self.dual = rows < n  # solve in the smaller space (same step)
        self.root_weights = (
            None if flat.example_weights is None else flat.example_weights.sqrt().view(k, flat.num_examples, 1, 1)
        )
        out = flat.sizes[-1]
        self.eye_out = torch.eye(out, dtype=flat.dtype).view(1, out, 1, out)
        self.eye_rows = torch.eye(rows, dtype=flat.dtype).expand(k, -1, -1) if self.dual else None

    # ------------------------------------------------------------------ pieces
    def _evaluate(self) -> Tensor:
        """Forward at θ, residuals into the pass's buffers; returns each member's F (K,)."""
        flat = self.flat
        self.evaluations += 1
        out = flat.forward()
        torch.sub(out, flat.targets_k, out=flat.residual)
        if flat.example_weights is not None:
            torch.mul(flat.residual, flat.example_weights, out=flat.weighted)
        f = (flat.weighted * flat.residual).sum(dim=(1, 2))
        if flat.weight_decay:
            weights = torch.cat([w.reshape(flat.members, -1) for w in flat.weights + flat.skips], dim=1)
            f += flat.weight_decay * (weights * weights).sum(dim=1)
        return f

    def _jacobian(self) -> None:
        """J (K, N, O, n) of the residuals at the last evaluated θ (times √c with example weights)."""
        flat, k = self.flat, self.flat.members
        n_ex, n_out = flat.num_examples, flat.sizes[-1]
        last = len(flat.shapes) - 1
        # delta[k, o, p, j] = ∂ f_ko(x_p) / ∂ (pre-activation j of the layer): output units first
        delta = self.eye_out.expand(k, n_out, n_ex, n_out)
        if not flat.identity_output:
            out = flat.acts[-1]
            delta = delta * (out - out * out).unsqueeze(1)
        w_off = sum(o * i for o, i in flat.shapes)
        b_off = flat.member_weight_entries + sum(o for o, _ in flat.shapes)
        w_end = w_off
        out_delta = delta.permute(0, 2, 1, 3)  # (K, N, O, O): the output pre-activations'
        skip_start = w_off
        for layer, (o, i) in zip(flat.skip_layers, flat.skip_shapes):  # the skip readouts: out_delta ⊗ a_l
            torch.mul(
                out_delta.unsqueeze(-1),
                flat.acts[layer + 1].view(k, n_ex, 1, 1, i),
                out=self.jac[..., skip_start : skip_start + o * i].view(k, n_ex, n_out, o, i),
            )
            skip_start += o * i
        skip_of = {layer: j for j, layer in enumerate(flat.skip_layers)}
        output_delta = delta
        for layer in range(last, -1, -1):
            o, i = flat.shapes[layer]
            w_start, b_start = w_end - o * i, b_off - o
            d = delta.permute(0, 2, 1, 3)  # (K, N, O, o)
            torch.mul(
                d.unsqueeze(-1),
                flat.acts[layer].view(k, n_ex, 1, 1, i),
                out=self.jac[..., w_start:w_end].view(k, n_ex, n_out, o, i),
            )
            self.jac[..., b_start:b_off].copy_(d)
            if layer > 0:
                delta = torch.matmul(delta, flat.weights[layer].unsqueeze(1))
                if layer - 1 in skip_of:  # hidden layer layer-1 feeds the output through its skip readout too
                    delta = delta + torch.matmul(output_delta, flat.skips[skip_of[layer - 1]].unsqueeze(1))
                delta = delta * flat.slopes[layer - 1].unsqueeze(1)
            w_end, b_off = w_start, b_start
        if self.root_weights is not None:
            self.jac.mul_(self.root_weights)

    def _gather(self) -> None:
        torch.index_select(self.flat.theta, 0, self.index.view(-1), out=self.theta_k.view(-1))

    def _scatter(self, theta_k: Tensor) -> None:
        self.flat.theta.index_copy_(0, self.index.view(-1), theta_k.reshape(-1))

    # ------------------------------------------------------------------ driver
    def minimize(
        self,
        max_iter: int,
        max_eval: int | None = None,
        check_every: int = 5,
        rtol: float = 0.0,
        check: Callable[[int, float], str | None] | None = None,
    ) -> FitResult:
        """Run from the current θ until a stop rule holds (the rules of :meth:`LBFGS.minimize`)."""
        flat, k, n = self.flat, self.flat.members, self.n
        max_eval = 10 * max(int(max_iter), 1) if max_eval is None else int(max_eval)
        self.evaluations = 0
        f_k = self._evaluate()
        f = float(f_k.sum())
        if not math.isfinite(f):
            return FitResult("no_descent", 0, self.evaluations, f)
        damping = torch.full((k,), self.damping, dtype=flat.dtype)
        growth = torch.full((k,), 2.0, dtype=flat.dtype)
        decay = self.decay
        stop = StopRules(f, max_iter, max_eval, check_every, rtol, check)
        it = 0
        while True:
            reason = stop(it, f, self.evaluations)
            if reason is not None:
                break
            self._jacobian()
            self._gather()
            jac, r = self.jac2, flat.weighted.view(k, self.rows, 1)
            if self.root_weights is not None:  # J's rows carry √c: so must the residuals
                r = (flat.residual * self.root_weights.view(k, flat.num_examples, 1)).view(k, self.rows, 1)
            g = (jac.transpose(1, 2) @ r).squeeze(-1) + decay * self.theta_k  # (K, n)
            diag = (jac * jac).sum(dim=1) + _DIAG_FLOOR  # (K, n)
            if not self.dual:  # (the Woodbury form needs J D⁻¹ Jᵀ, which changes with λ: made per trial)
                normal = jac.transpose(1, 2) @ jac
                normal.diagonal(dim1=1, dim2=2).add_(decay)
            start, f_start = self.theta_k.clone(), f_k
            pending = torch.ones(k, dtype=torch.bool)
            stuck = torch.zeros(k, dtype=torch.bool)
            step = torch.zeros(k, n, dtype=flat.dtype)
            while True:
                d = decay + damping.unsqueeze(1) * diag  # (K, n) > 0
                if self.eye_rows is not None:  # the dual form (self.dual), whose identity is made once
                    d_inv = 1.0 / d
                    gd = g * d_inv
                    inner = torch.baddbmm(
                        self.eye_rows,
                        jac * d_inv.unsqueeze(1),
                        jac.transpose(1, 2),
                    )
                    chol, info = torch.linalg.cholesky_ex(inner)
                    sol = torch.cholesky_solve(jac @ gd.unsqueeze(-1), chol)
                    trial_step = -(gd - d_inv * (jac.transpose(1, 2) @ sol).squeeze(-1))
                else:
                    system = normal.clone()
                    system.diagonal(dim1=1, dim2=2).add_(damping.unsqueeze(1) * diag)
                    chol, info = torch.linalg.cholesky_ex(system)
                    trial_step = -torch.cholesky_solve(g.unsqueeze(-1), chol).squeeze(-1)
                ok = info == 0
                trial_step = torch.where((pending & ok).unsqueeze(1), trial_step, step)
                step = trial_step
                self._scatter(start + step)
                f_trial = self._evaluate()
                predicted = (step * (damping.unsqueeze(1) * diag * step - g)).sum(dim=1)
                gain = (f_start - f_trial) / predicted  # F's Gauss-Newton model falls by δᵀ(λDδ − g)
                better = pending & ok & torch.isfinite(f_trial) & (f_trial < f_start)
                worse = pending & ~better
                rho = torch.where(better, gain, torch.zeros_like(gain))
                shrink = torch.clamp(1.0 - (2.0 * rho - 1.0) ** 3, min=1.0 / 3.0)
                damping = torch.where(better, damping * shrink, damping)
                growth = torch.where(better, torch.full_like(growth, 2.0), growth)
                damping = torch.where(worse, damping * growth, damping)
                growth = torch.where(worse, growth * 2.0, growth)
                step = torch.where(worse.unsqueeze(1), torch.zeros_like(step), step)
                stuck |= worse & (damping > _MAX_DAMPING)
                pending = worse & ~stuck
                if not bool(pending.any()) or self.evaluations >= max_eval:
                    break
            moved = bool((step != 0).any())
            if bool(worse.any()):  # the last pass evaluated rejected trials: evaluate the kept point
                self._scatter(start + step)
                f_trial = self._evaluate()
            f_k = f_trial  # every member at its kept point (its step, or none)
            f = float(f_k.sum())
            if not moved:
                reason = "no_descent" if bool(stuck.all()) else "evaluations"
                break
            it += 1
        return FitResult(reason, it, self.evaluations, f)
