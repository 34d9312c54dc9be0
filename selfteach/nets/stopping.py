"""How a fit to convergence ends: the stop rules of docs/METHOD.md §3 and the result every driver returns.

The drivers that run a net's objective to convergence (:class:`selfteach.nets.lbfgs.LBFGS`,
:class:`selfteach.nets.lm.LevenbergMarquardt`) ask :class:`StopRules` once an iteration and return a
:class:`FitResult`. The reasons, in the order the rules are asked:

- ``precision``, ``fitted``: the caller's test at the accepted point (every unit within the desired
  precision; the root mean square unit error at most ``atol``),
- ``converged``: F fell by less than ``rtol`` of itself over the last ``check_every`` iterations,
- ``no_descent``: the driver found no lower point (the line search, or every damping),
- ``iterations``, ``evaluations``: a budget spent, not convergence.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["FitResult", "StopRules", "FIT_STOP_REASONS", "CONVERGED_REASONS", "BUDGET_REASONS"]

FIT_STOP_REASONS = ("precision", "fitted", "converged", "no_descent", "iterations", "evaluations")
CONVERGED_REASONS = ("fitted", "converged", "no_descent")  # the objective will not fall any further
BUDGET_REASONS = ("iterations", "evaluations")  # a budget spent: not convergence


@dataclass
class FitResult:
    """How a minimisation ended."""

    reason: str  # one of FIT_STOP_REASONS
    iterations: int
    evaluations: int
    loss: float  # F at the accepted θ

    @property
    def converged(self) -> bool:
        return self.reason in CONVERGED_REASONS


class StopRules:
    """The stop rules of docs/METHOD.md §3 for a minimisation from F = ``f``, asked once an iteration.

    Every ``check_every`` iterations ``check(iterations, F)`` (the caller's test at the accepted point)
    and then the relative fall of F over those iterations against ``rtol`` (``converged``); then the
    budgets, ``max_iter`` iterations and ``max_eval`` evaluations.
    """

    def __init__(
        self,
        f: float,
        max_iter: int,
        max_eval: int,
        check_every: int,
        rtol: float,
        check: Callable[[int, float], str | None] | None,
    ) -> None:
        self.window_f, self.max_iter, self.max_eval = f, max_iter, max_eval
        self.check_every, self.rtol, self.check = check_every, rtol, check

    def __call__(self, it: int, f: float, evaluations: int) -> str | None:
        """The reason to stop after ``it`` iterations at F = ``f``, or None."""
        if it % self.check_every == 0:
            if self.check is not None:
                reason = self.check(it, f)
                if reason is not None:
                    return reason
            if it > 0:
                if self.window_f - f <= self.rtol * abs(self.window_f):
                    return "converged"
                self.window_f = f
        if it >= self.max_iter:
            return "iterations"
        if evaluations >= self.max_eval:
            return "evaluations"
        return None
