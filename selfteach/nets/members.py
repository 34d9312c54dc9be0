"""K L-BFGS drivers over one batched pass: an ensemble whose members each keep their own history.

An ensemble's objective is the sum of its members' (:mod:`selfteach.nets.backprop`: they interact
only through that sum), so one L-BFGS over the concatenated θ couples members that have nothing to do
with each other: one line search, one step length, one stop for all, and a curvature history mixed
across members. Under that shared history the members of ``rvm1_random_k5`` need 1.2-1.7× the
evaluations a single net needs (docs/BENCHMARKS.md, "Ensemble"). Here each member runs its own
:class:`~selfteach.nets.lbfgs.LBFGS` (its own history, line search and stop rules: block-diagonal
L-BFGS) as a generator (:meth:`LBFGS.steps`), and every round one batched pass evaluates the point each
still-running member asked for. A member that has stopped sits at its accepted point; the pass still
computes it (its arithmetic is the batched product's, not a call of its own).

Each member's iterates are those of a single-net fit of that member (up to the rounding of the
batched products): ``tests/nets/test_members.py`` checks it against K separate fits. It is not the
default (``adaptation.member_histories: false``): each member's driver adds its own bookkeeping to
every pass, and the slowest member sets the number of passes, so at equal labels it measured slower
than one shared driver (docs/BENCHMARKS.md, "Ensemble").
"""

from __future__ import annotations

from collections.abc import Callable

import torch

from ..config.settings import HISTORY_SIZE
from .backprop import FlatMLP
from .lbfgs import LBFGS
from .stopping import FitResult

__all__ = ["MemberLBFGS", "MemberFit", "combined_reason"]

BUDGET_REASONS = ("iterations", "evaluations")


def combined_reason(reasons: list[str]) -> str:
    """The phase's stop reason from its members': a spent budget if any member spent one (the phase did
    not converge), ``precision`` if every member stopped there, else the reason of a member that
    converged (the first such in member order)."""
    for budget in BUDGET_REASONS:
        if budget in reasons:
            return budget
    if all(r == "precision" for r in reasons):
        return "precision"
    return next(r for r in reasons if r != "precision")


class MemberFit(FitResult):
    """A :class:`FitResult` for K members: ``iterations`` the most any member ran, ``evaluations`` the
    batched passes, ``loss`` the members' sum; ``members`` each member's own result."""

    def __init__(self, members: list[FitResult], passes: int) -> None:
        super().__init__(
            combined_reason([m.reason for m in members]),
            max(m.iterations for m in members),
            passes,
            sum(m.loss for m in members),
        )
        self.members = members


class MemberLBFGS:
    """Minimises each member's objective of a K-member :class:`FlatMLP` by its own L-BFGS, in place.

    θ is gathered into a member-major copy (K, n_k), each row a driver's own vector; before every
    pass the rows are scattered back into the pass's θ, after it each member's gradient is gathered
    from the pass's and its own objective read from the pass's buffers.
    """

    # Passes over the data an iteration makes beyond its evaluations of F (T counts both): none.
    passes_per_iteration = 0

    def __init__(self, flat: FlatMLP, history: int = HISTORY_SIZE) -> None:
        if flat.members < 2:
            raise ValueError(f"MemberLBFGS needs K >= 2 members, got {flat.members}: use LBFGS for one net")
        self.flat = flat
        index = flat.member_index()  # (K, n_k)
        self.members, self.n = index.shape
        self.gather = index.reshape(-1)  # member-major position -> θ position
        self.scatter = torch.empty_like(self.gather)  # θ position -> member-major position
        self.scatter[self.gather] = torch.arange(self.gather.numel())
        self.theta = flat.theta[self.gather].view(self.members, self.n)
        self.grad = torch.zeros_like(self.theta)
        self.num_weight_entries = flat.member_weight_entries  # per member: the decayed part of a row
        self.drivers = [LBFGS(self.theta[k], self.grad[k], _never, history) for k in range(self.members)]
        self.evaluations = 0

    def _evaluate(self) -> list[float]:
        """One batched pass at every member's row of θ: each member's F, its gradient into its row."""
        flat = self.flat
        torch.index_select(self.theta.view(-1), 0, self.scatter, out=flat.theta)
        flat.loss_and_grad()
        torch.index_select(flat.grad, 0, self.gather, out=self.grad.view(-1))
        k = self.members
        losses = torch.bmm(flat.weighted.view(k, 1, -1), flat.residual.view(k, -1, 1)).view(k)
        if flat.weight_decay:
            w = self.theta[:, : self.num_weight_entries]
            losses = losses + flat.weight_decay * torch.bmm(w.unsqueeze(1), w.unsqueeze(2)).view(k)
        self.evaluations += 1
        return losses.tolist()

    def minimize(
        self,
        max_iter: int,
        max_eval: int | None = None,
        check_every: int = 25,
        rtol: float = 0.0,
        check: Callable[[int, int, float], str | None] | None = None,
    ) -> MemberFit:
        """Every member from its current θ with an empty history until its own stop rule holds.

        ``check(member, iterations, F)`` is member ``member``'s test at its accepted point (the pass's
        buffers hold every member's current point when it is called); the rest as :meth:`LBFGS.minimize`,
        per member. θ of the pass and its buffers end at every member's accepted point."""
        self.evaluations = 0
        runs = []
        for k, driver in enumerate(self.drivers):
            member_check = None if check is None else (lambda it, f, k=k: check(k, it, f))
            runs.append(driver.steps(max_iter, max_eval, check_every, rtol, member_check))
        results: dict[int, FitResult] = {}  # member k's, when its driver has stopped
        for run in runs:
            next(run)  # a driver's first act is to ask for its starting point's F
        active = list(range(self.members))
        while active:
            losses = self._evaluate()
            running = []
            for k in active:
                try:
                    runs[k].send(losses[k])
                    running.append(k)
                except StopIteration as stop:
                    results[k] = stop.value
            active = running
        return MemberFit([results[k] for k in range(self.members)], self.evaluations)


def _never() -> float:
    raise RuntimeError("a member's driver is evaluated by MemberLBFGS, never by itself")
