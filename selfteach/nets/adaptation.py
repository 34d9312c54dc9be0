"""Adaptation: training the network on D (eq. 6, 8), by momentum SGD (the paper), Adam, L-BFGS or Levenberg-Marquardt."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch
from torch import Tensor

from ..config.ranges import require
from .backprop import FlatMLP
from .development import Development
from .ensemble import GrowingEnsemble
from .lbfgs import LBFGS
from .lm import LevenbergMarquardt
from .network import GrowingMLP

__all__ = [
    "Adaptation",
    "AdaptationResult",
    "NonFiniteLossError",
    "OPTIMIZERS",
    "CONVERGED_OPTIMIZERS",
    "NoOptimizerState",
]

OPTIMIZERS = ("sgd", "adam", "lbfgs", "lm")
CONVERGED_OPTIMIZERS = ("lbfgs", "lm")  # full batch, run to convergence on the hand-written pass


class NoOptimizerState:
    """What the learner holds for an optimiser that keeps nothing between adaptation phases (L-BFGS).

    L-BFGS starts every phase with an empty curvature history (D has changed since the last one),
    warm-started from the weights alone, so there is nothing to carry, checkpoint or pad on growth.
    """

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        if state:
            raise ValueError(
                "an L-BFGS learner keeps no optimizer state, but the checkpoint holds some: "
                "it was written by another adaptation.optimizer"
            )


class NonFiniteLossError(FloatingPointError):
    """The training error became NaN or infinite; the weights are no longer usable."""


@dataclass
class AdaptationResult:
    """What one adaptation phase did."""

    epochs: int = 0  # SGD/Adam: epochs; L-BFGS: function evaluations (each a full pass over D)
    weight_updates: int = 0  # T: weights x presentations (METHOD.md 5.6)
    error: float = math.nan  # E, eq. 6 summed over the training set, at the last epoch
    max_unit_error: float = math.nan
    reached: bool = False  # every unit of every example within the desired precision
    grown: list = field(default_factory=list)  # (epoch, hidden sizes after growth) per development stage
    iterations: int = 0  # L-BFGS iterations (epochs counts its function evaluations, each a full pass)
    converged: bool = False  # L-BFGS: the objective stopped falling (stop_reason fitted, converged or no_descent)
    stop_reason: str = ""  # L-BFGS: why the last sub-phase ended (selfteach.nets.lbfgs.STOP_REASONS)


class Adaptation:
    """Trains the network on D until every example is within the desired precision or the epoch budget is spent.

    eq. 8: Δw(t) = −ε ∂E_p/∂w + η Δw(t−1) (the paper prints "+ε"; descent is meant), on the
    sum-of-squares error e_p of eq. 6. ``batch_size`` 1 is the paper's per-pattern rule; larger
    batches (0: the whole set) average e_p over the batch, so ε keeps its meaning per pattern.
    Every Δt epochs the development test (eq. 9) may grow the hidden layer; the optimizer keeps
    its momentum for the old weights.
    """

    def __init__(
        self,
        learning_rate: float = 0.1,
        momentum: float = 0.9,
        batch_size: int = 0,
        precision: float = 0.1,
        max_epochs: int = 2000,
        generator: torch.Generator | None = None,
        optimizer: str = "sgd",
        weight_decay: float = 0.0,
        rtol: float = 1e-4,
        check_every: int = 25,
        history_size: int = 20,
        stop_at_precision: bool = True,
        atol: float = 1e-4,
    ) -> None:
        for key, value in (
            ("optimizer", optimizer),
            ("learning_rate", learning_rate),
            ("momentum", momentum),
            ("batch_size", batch_size),
            ("precision", precision),
            ("max_epochs", max_epochs),
            ("weight_decay", weight_decay),
            ("rtol", rtol),
            ("check_every", check_every),
            ("history_size", history_size),
            ("atol", atol),
            ("stop_at_precision", stop_at_precision),
        ):
            require(f"adaptation.{key}", value)  # the ranges of selfteach.config.ranges, as validation checks them
        self.atol = float(atol)
        self.weight_decay = float(weight_decay)
        self.rtol = float(rtol)
        self.check_every = int(check_every)
        self.history_size = int(history_size)
        self.stop_at_precision = bool(stop_at_precision)
        self.learning_rate = float(learning_rate)
        self.momentum = float(momentum)
        self.batch_size = int(batch_size)
        self.precision = float(precision)
        self.max_epochs = int(max_epochs)
        self.generator = generator
        self.optimizer = optimizer

    def make_optimizer(self, network: GrowingMLP | GrowingEnsemble) -> torch.optim.Optimizer | NoOptimizerState:
        """SGD with momentum is eq. 8; Adam (β1 = η) is offered beyond the paper: it fits far faster.
        L-BFGS and Levenberg-Marquardt keep nothing between phases (:class:`NoOptimizerState`). An
        ensemble trains on the batched hand-written pass (lbfgs or lm) only."""
        if self.optimizer in CONVERGED_OPTIMIZERS:
            return NoOptimizerState()
        if isinstance(network, GrowingEnsemble):
            raise ValueError(
                f"network.members={network.size}: an ensemble trains as one batched model on the hand-written pass; "
                f"set adaptation.optimizer=lbfgs or lm (got {self.optimizer})"
            )
        if self.optimizer == "adam":
            return torch.optim.Adam(network.parameters(), lr=self.learning_rate, betas=(self.momentum, 0.999))
        return torch.optim.SGD(network.parameters(), lr=self.learning_rate, momentum=self.momentum)

    def train(
        self,
        network: GrowingMLP,
        optimizer: torch.optim.Optimizer,
        inputs: Tensor,
        targets: Tensor,
        development: Development | None = None,
        max_epochs: int | None = None,
        example_weights: Tensor | None = None,
        precision: float | None = None,
    ) -> AdaptationResult:
        """One adaptation phase on (inputs, targets); grows ``network`` in place when development says so.

        ``example_weights`` (members, N): each member's weight on each example (an ensemble's bootstrap;
        L-BFGS only); None weighs every example 1. ``precision``: this phase's tolerance in the units of
        ``targets`` (scaled targets: ``Scaling.precision``); None: ``self.precision``."""
        precision = self.precision if precision is None else float(precision)
        n = inputs.shape[0]
        if n == 0:
            raise ValueError("adaptation needs at least one training example")
        if self.optimizer in CONVERGED_OPTIMIZERS:
            return self._train_lbfgs(network, inputs, targets, development, max_epochs, example_weights, precision)
        if example_weights is not None:
            raise ValueError(f"example weights need adaptation.optimizer=lbfgs or lm, got {self.optimizer}")
        result = AdaptationResult()
        if development is not None:
            development.reset()
        budget = self.max_epochs if max_epochs is None else max_epochs
        batch = n if self.batch_size == 0 else min(self.batch_size, n)
        full_batch = batch == n
        for epoch in range(budget + 1):
            if full_batch:
                out = network(inputs)
                per_pattern = ((targets - out) ** 2).sum(dim=1)
                loss = per_pattern.mean()
                with torch.no_grad():
                    error = float(per_pattern.sum())
                    worst = float((targets - out).abs().max())
            else:
                with torch.no_grad():
                    out = network(inputs)
                    error = float(((targets - out) ** 2).sum())
                    worst = float((targets - out).abs().max())
            if not math.isfinite(error):
                raise NonFiniteLossError(
                    f"the training error became {error} at epoch {epoch} of this adaptation phase "
                    f"(learning rate ε={self.learning_rate}, momentum η={self.momentum}); lower ε"
                )
            result.error, result.max_unit_error = error, worst
            if worst <= precision:
                result.reached = True
                break
            if epoch == budget:
                break
            if (
                development is not None
                and development.due(epoch)
                and network.can_grow(development.layer)
                and (development.max_stages_per_step is None or len(result.grown) < development.max_stages_per_step)
            ):
                if development.observe(error, n, targets.shape[1]):
                    if network.grow(development.nu, development.layer, optimizer):
                        result.grown.append((epoch, network.hidden_sizes))
                        if full_batch:  # the old graph holds the replaced Parameters
                            loss = ((targets - network(inputs)) ** 2).sum(dim=1).mean()
                    development.reset()
                    development.observe(error, n, targets.shape[1])
            if full_batch:
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                optimizer.step()
            else:
                order = torch.randperm(n, generator=self.generator)
                for start in range(0, n, batch):
                    idx = order[start : start + batch]
                    optimizer.zero_grad(set_to_none=True)
                    ((targets[idx] - network(inputs[idx])) ** 2).sum(dim=1).mean().backward()
                    optimizer.step()
            result.epochs += 1
            result.weight_updates += n * network.num_weights
        return result

    # --------------------------------------------------------------------------------- L-BFGS
    def _train_lbfgs(
        self,
        network: GrowingMLP,
        inputs: Tensor,
        targets: Tensor,
        development: Development | None,
        max_epochs: int | None,
        example_weights: Tensor | None = None,
        precision: float | None = None,
    ) -> AdaptationResult:
        """Full-batch L-BFGS (:class:`selfteach.nets.lbfgs.LBFGS`, strong-Wolfe line search), run until the phase is done.

        The objective is eq. 6 summed over D plus α‖W‖² (``weight_decay``), its gradient the
        hand-written pass of :class:`FlatMLP` (no autograd). Every ``check_every`` iterations the
        phase ends (``stop_reason``) when

        - every output unit of every example is within ``precision`` (``precision``, ``reached``;
          only with ``stop_at_precision``, the paper's rule), or
        - the root mean square unit error is at most ``atol`` (``fitted``: D is fitted exactly;
          without weight decay the objective then keeps halving forever), the objective fell by less
          than ``rtol`` of itself over those iterations (``converged``), or the line search found
          no lower point (``no_descent``): all three are convergence, or
        - ``max_epochs`` L-BFGS iterations (``iterations``) or ten times as many function
          evaluations (``evaluations``) were spent: a budget, not convergence.

        Growth follows convergence only (eq. 9 read for a converged optimiser, docs/METHOD.md §5.1):
        a phase that converged with some unit still farther than ``precision`` from its target asks
        ``development.after_convergence`` whether to add ν units; if so the net grows and the phase
        goes on with a fresh L-BFGS history. A spent budget never grows the net. T counts weights ×
        patterns for every function evaluation, line-search evaluations included, the same unit as
        an SGD epoch.

        ``optimizer="lm"`` runs :class:`selfteach.nets.lm.LevenbergMarquardt` instead, with the same stop
        rules (its iterations are LM steps) and growth; T then also counts each step's Jacobian as one
        pass over D (its normal equations, N·O·n² multiply-adds, are not weight modifications).

        An ensemble (:class:`GrowingEnsemble`) is one model of K members here: the objective is the
        sum of theirs, precision and ``atol`` are judged on every member's units (every member within
        the precision puts their mean within it too; with bootstrap weights, on the examples each member
        trains on), growth widens every member, and T counts every member's weights.
        """
        precision = self.precision if precision is None else precision
        result = AdaptationResult()
        if development is not None:
            development.reset()
        budget = self.max_epochs if max_epochs is None else max_epochs
        n = inputs.shape[0]
        targets = targets.to(network.dtype)
        iterations = 0
        while True:  # one sub-phase per network size
            flat = FlatMLP(network, inputs, targets, self.weight_decay, example_weights=example_weights)
            if self.optimizer == "lm":
                driver = LevenbergMarquardt(flat)
            else:
                driver = LBFGS(flat.theta, flat.grad, flat.loss_and_grad, self.history_size)
            worst = math.nan

            def check(_iteration: int, loss: float, flat: FlatMLP = flat) -> str | None:
                nonlocal worst
                if not math.isfinite(loss):
                    raise NonFiniteLossError(
                        f"the training error became {loss} in an L-BFGS phase (weight decay "
                        f"α={self.weight_decay}); the weights are unusable"
                    )
                worst, rms = flat.unit_errors()
                if worst <= precision and self.stop_at_precision:
                    return "precision"
                if rms <= self.atol:
                    return "fitted"
                return None

            remaining = max(budget - iterations, 0)
            with torch.inference_mode():  # the pass needs no autograd: the dispatcher skips its keys (bit-identical)
                run = driver.minimize(remaining, 10 * remaining, self.check_every, self.rtol, check)
            if not math.isfinite(run.loss):
                check(run.iterations, run.loss)
            iterations += run.iterations
            worst = flat.unit_errors()[0]
            flat.write_back()
            result.epochs += run.evaluations
            # LM: each iteration's Jacobian is one more pass over D (its normal equations are not counted)
            passes = run.evaluations + (run.iterations if self.optimizer == "lm" else 0)
            result.weight_updates += passes * n * flat.num_weights
            result.iterations = iterations
            result.max_unit_error = worst
            result.reached = worst <= precision
            result.converged = run.converged
            result.stop_reason = run.reason
            if not run.converged or result.reached or development is None:
                break
            if not development.after_convergence(run.loss, network, len(result.grown)):
                break
            if network.grow(development.nu, development.layer) == 0:
                break
            result.grown.append((iterations, network.hidden_sizes))
        with torch.no_grad():
            out = network(inputs)
            result.error = float(((targets - out) ** 2).sum())
        return result
