"""Adaptation: training the network on D (eq. 6, 8), by momentum SGD (the paper), Adam, L-BFGS or Levenberg-Marquardt.

Two kinds of trainer, built from :class:`~selfteach.config.settings.AdaptationSettings` by
:func:`make_adaptation`: :class:`SGDAdaptation` (``sgd``, ``adam``) runs epochs of eq. 8 on autograd
and grows the net by the development test of eq. 9; :class:`ConvergedAdaptation` (``lbfgs``, ``lm``)
runs each phase to convergence on the hand-written pass and grows the net when a phase converged
above the desired precision (docs/METHOD.md §5.1). Both trust their settings: the validator has
checked them (an ensemble needs a converged trainer, which is full batch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch
from torch import Tensor

from ..config.settings import CONVERGED_OPTIMIZERS, OPTIMIZERS, AdaptationSettings
from .backprop import FlatMLP
from .development import Development
from .ensemble import GrowingEnsemble
from .lbfgs import LBFGS
from .lm import LevenbergMarquardt
from .members import MemberLBFGS
from .network import GrowingMLP
from .stopping import BUDGET_REASONS, FitResult

__all__ = [
    "Adaptation",
    "SGDAdaptation",
    "ConvergedAdaptation",
    "make_adaptation",
    "AdaptationResult",
    "NonFiniteLossError",
    "OPTIMIZERS",
    "CONVERGED_OPTIMIZERS",
    "NoOptimizerState",
]


class NoOptimizerState:
    """What the learner holds for an optimiser that keeps nothing between adaptation phases (L-BFGS, LM).

    L-BFGS starts every phase with an empty curvature history (D has changed since the last one),
    warm-started from the weights alone, so there is nothing to carry, checkpoint or pad on growth.
    """

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        if state:
            raise ValueError(
                "an L-BFGS or LM learner keeps no optimizer state, but the checkpoint holds some: "
                "it was written by another adaptation.optimizer"
            )


class NonFiniteLossError(FloatingPointError):
    """The training error became NaN or infinite; the weights are no longer usable."""


@dataclass
class AdaptationResult:
    """What one adaptation phase did."""

    epochs: int = 0  # SGD/Adam: epochs; L-BFGS, LM: function evaluations (each a full pass over D)
    weight_updates: int = 0  # T: weights x presentations (METHOD.md 5.6)
    error: float = math.nan  # E, eq. 6 summed over the training set, at the last epoch
    max_unit_error: float = math.nan
    reached: bool = False  # every unit of every example within the desired precision
    grown: list = field(default_factory=list)  # (epoch, hidden sizes after growth) per development stage
    iterations: int = 0  # L-BFGS, LM: iterations (epochs counts their function evaluations, each a full pass)
    converged: bool = False  # L-BFGS, LM: the objective stopped falling (stop_reason fitted, converged or no_descent)
    stop_reason: str = ""  # L-BFGS, LM: why the last sub-phase ended (selfteach.nets.stopping.FIT_STOP_REASONS)


class Adaptation:
    """Trains the network on D until every example is within the desired precision or the phase's budget is spent.

    The shared part of the two trainers: ``precision`` is the desired precision in the units the net
    is trained in (the learner sets it each step when the targets are scaled; ``train(...,
    precision=p)`` gives it for one phase instead), ``budget`` what a phase may spend: epochs (SGD,
    Adam) or iterations (L-BFGS, LM), ``adaptation.max_iterations`` either way.
    """

    def __init__(self, settings: AdaptationSettings) -> None:
        self.settings = settings
        self.precision = float(settings.precision)
        self.budget = int(settings.max_iterations)
        # a phase between selection steps (adaptation.step_iterations); the step a run stops on gets ``budget``
        # (a cap above max_iterations is max_iterations: lowering max_iterations needs no second change)
        self.step_budget = (
            self.budget if settings.step_iterations is None else min(int(settings.step_iterations), self.budget)
        )
        # rounds of max_iterations the fit a run stops on may spend to converge (adaptation.final_rounds)
        self.final_rounds = int(settings.final_rounds)
        # labels between the full fits that the learner reads (adaptation.full_fit_every); None: off
        self.full_fit_every = None if settings.full_fit_every is None else int(settings.full_fit_every)

    def make_optimizer(self, network: GrowingMLP | GrowingEnsemble) -> torch.optim.Optimizer | NoOptimizerState:
        """What the learner keeps between phases for ``network`` (checkpointed, padded on growth)."""
        raise NotImplementedError

    def train(
        self,
        network: GrowingMLP | GrowingEnsemble,
        optimizer: torch.optim.Optimizer | NoOptimizerState,
        inputs: Tensor,
        targets: Tensor,
        development: Development | None = None,
        budget: int | None = None,
        example_weights: Tensor | None = None,
        precision: float | None = None,
        steps: int = 1,
    ) -> AdaptationResult:
        """One adaptation phase on (inputs, targets); grows ``network`` in place when development says so.

        ``budget``: the phase's epochs (SGD, Adam) or iterations (L-BFGS, LM); None: :attr:`budget`.
        ``example_weights`` (members, N): each member's weight on each example (an ensemble's bootstrap;
        L-BFGS and LM only); None weighs every example 1. ``precision``: None is :attr:`precision`.
        ``steps``: the selection steps this phase stands for (a full fit after capped phases that did not
        grow): it may take ``development.max_stages_per_step`` stages for each."""
        if inputs.shape[0] == 0:
            raise ValueError("adaptation needs at least one training example")
        return self._phase(
            network,
            optimizer,
            inputs,
            targets,
            development,
            self.budget if budget is None else int(budget),
            example_weights,
            self.precision if precision is None else float(precision),
            int(steps),
        )

    def _phase(self, network, optimizer, inputs, targets, development, budget, example_weights, precision, steps):
        raise NotImplementedError


class SGDAdaptation(Adaptation):
    """Epochs of backpropagation with momentum (eq. 8), or Adam, on autograd.

    eq. 8: Δw(t) = −ε ∂E_p/∂w + η Δw(t−1) (the paper prints "+ε"; descent is meant), on the
    sum-of-squares error e_p of eq. 6. ``batch_size`` 1 is the paper's per-pattern rule; larger
    batches (0: the whole set) average e_p over the batch, so ε keeps its meaning per pattern; the
    mini-batches are drawn from ``generator``. Every Δt epochs the development test (eq. 9) may grow
    the hidden layer; the optimizer keeps its momentum for the old weights.
    """

    def __init__(self, settings: AdaptationSettings, generator: torch.Generator | None = None) -> None:
        super().__init__(settings)
        self.learning_rate = float(settings.learning_rate)
        self.momentum = float(settings.momentum)
        self.batch_size = int(settings.batch_size)
        self.generator = generator

    def make_optimizer(self, network: GrowingMLP | GrowingEnsemble) -> torch.optim.Optimizer:
        """SGD with momentum is eq. 8; Adam (β1 = η) is offered beyond the paper: it fits far faster."""
        if self.settings.optimizer == "adam":
            return torch.optim.Adam(network.parameters(), lr=self.learning_rate, betas=(self.momentum, 0.999))
        return torch.optim.SGD(network.parameters(), lr=self.learning_rate, momentum=self.momentum)

    def _phase(
        self,
        network: GrowingMLP,
        optimizer: torch.optim.Optimizer,
        inputs: Tensor,
        targets: Tensor,
        development: Development | None,
        budget: int,
        example_weights: Tensor | None,
        precision: float,
        steps: int = 1,
    ) -> AdaptationResult:
        if example_weights is not None:
            raise ValueError(f"example weights need adaptation.optimizer=lbfgs or lm, got {self.settings.optimizer}")
        n = inputs.shape[0]
        result = AdaptationResult()
        if development is not None:
            development.reset()
        batch = n if self.batch_size == 0 else min(self.batch_size, n)
        full_batch = batch == n
        weights = network.num_weights  # counted again when the net grows
        step, clear = _optimizer_step(optimizer)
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
                and development.can_grow(network)
                and (
                    development.max_stages_per_step is None
                    or len(result.grown) < development.max_stages_per_step * steps
                )
            ):
                if development.observe(error, n, targets.shape[1]):
                    if development.grow(network, optimizer):
                        result.grown.append((epoch, network.hidden_sizes))
                        weights = network.num_weights
                        if full_batch:  # the old graph holds the replaced Parameters
                            loss = ((targets - network(inputs)) ** 2).sum(dim=1).mean()
                    development.reset()
                    development.observe(error, n, targets.shape[1])
            if full_batch:
                clear()
                loss.backward()
                step()
            else:
                order = torch.randperm(n, generator=self.generator)
                for start in range(0, n, batch):
                    idx = order[start : start + batch]
                    clear()
                    ((targets[idx] - network(inputs[idx])) ** 2).sum(dim=1).mean().backward()
                    step()
            result.epochs += 1
            result.weight_updates += n * weights
        return result


def _optimizer_step(optimizer: torch.optim.Optimizer):
    """The optimizer's step and its ``zero_grad(set_to_none=True)``, as two functions of no arguments.

    For momentum SGD on the CPU (the paper's eq. 8, what ``torch.optim.SGD`` runs there: its single-tensor
    path without weight decay, dampening or Nesterov) they are the same tensor operations in the same
    order, without torch's per-call machinery around them (argument checks, the profiler's and dynamo's
    wrappers), which cost a full-batch epoch of a small net more than its arithmetic. The momentum
    buffers stay in ``optimizer.state``, where growth pads them and the checkpoint keeps them. Any other
    optimizer runs its own step."""
    plain = isinstance(optimizer, torch.optim.SGD) and all(
        group["weight_decay"] == 0
        and group["dampening"] == 0
        and not group["nesterov"]
        and not group["maximize"]
        and not group.get("foreach")
        and not group.get("fused")
        and not group.get("differentiable")
        and all(p.device.type == "cpu" for p in group["params"])
        for group in optimizer.param_groups
    )
    if not plain:
        return optimizer.step, lambda: optimizer.zero_grad(set_to_none=True)
    groups, state = optimizer.param_groups, optimizer.state

    def step() -> None:
        with torch.no_grad():
            for group in groups:
                lr, momentum = group["lr"], group["momentum"]
                for p in group["params"]:
                    grad = p.grad
                    if grad is None:
                        continue
                    if momentum != 0:
                        buf = state[p].get("momentum_buffer")
                        if buf is None:
                            buf = state[p]["momentum_buffer"] = grad.detach().clone()
                        else:
                            buf.mul_(momentum).add_(grad, alpha=1)
                        grad = buf
                    p.add_(grad, alpha=-lr)

    def clear() -> None:
        for group in groups:
            for p in group["params"]:
                p.grad = None

    return step, clear


class ConvergedAdaptation(Adaptation):
    """Full-batch L-BFGS (:class:`~selfteach.nets.lbfgs.LBFGS`, strong-Wolfe line search) or Levenberg-Marquardt
    (:class:`~selfteach.nets.lm.LevenbergMarquardt`), each phase run until it is done.

    The objective is eq. 6 summed over D plus α‖W‖² (``weight_decay``), its gradient the
    hand-written pass of :class:`FlatMLP` (no autograd). Every ``check_every`` iterations the
    phase ends (``stop_reason``, :mod:`selfteach.nets.stopping`) when

    - every output unit of every example is within ``precision`` (``precision``, ``reached``;
      only with ``stop_at_precision``, the paper's rule), or
    - the root mean square unit error is at most ``atol`` (``fitted``: D is fitted exactly;
      without weight decay the objective then keeps halving forever), the objective fell by less
      than ``rtol`` of itself over those iterations (``converged``), or the driver found no lower
      point (``no_descent``): all three are convergence, or
    - the phase's iterations (``adaptation.max_iterations``; ``iterations``) or ten times as many function
      evaluations (``evaluations``) were spent: a budget, not convergence.

    Growth follows convergence only (eq. 9 read for a converged optimiser, docs/METHOD.md §5.1):
    a phase that converged with some unit still farther than ``precision`` from its target asks
    ``development.after_convergence`` whether to grow; if so the net grows by development's rule
    (``Development.grow``: ν units in width, or with growth in depth a new layer, docs/METHOD.md §13)
    and the phase goes on with a fresh driver. A spent budget never grows the net. T counts weights × patterns
    for every function evaluation, line-search evaluations included, the same unit as an SGD
    epoch, and for LM also each step's Jacobian as one pass over D (the driver's
    ``passes_per_iteration``).

    An ensemble (:class:`GrowingEnsemble`) is K members in one batched pass: the objective is the
    sum of theirs; with ``member_histories`` each member runs its own L-BFGS
    (:class:`~selfteach.nets.members.MemberLBFGS`) and is judged on its own units, else one driver
    minimises the sum and precision and ``atol`` are judged on every member's units together (every
    member within the precision puts their mean within it too; with bootstrap weights, on the
    examples each member trains on). Growth widens (or deepens) every member, and T counts every member's weights.
    """

    def __init__(self, settings: AdaptationSettings) -> None:
        super().__init__(settings)
        self.weight_decay = float(settings.weight_decay)
        self.rtol = float(settings.rtol)
        self.atol = float(settings.atol)
        self.check_every = int(settings.check_every)
        self.history_size = int(settings.history_size)
        self.stop_at_precision = bool(settings.stop_at_precision)

    def make_optimizer(self, network: GrowingMLP | GrowingEnsemble) -> NoOptimizerState:
        """Nothing: every phase starts a fresh driver, warm-started from the weights alone."""
        return NoOptimizerState()

    def _finite(self, loss: float) -> None:
        if not math.isfinite(loss):
            raise NonFiniteLossError(
                f"the training error became {loss} in an {self.settings.optimizer} phase (weight decay "
                f"α={self.weight_decay}); the weights are unusable"
            )

    def _stop(self, worst: float, rms: float, precision: float) -> str | None:
        """The caller's stop test at an accepted point, from its largest and root mean square unit error."""
        if worst <= precision and self.stop_at_precision:
            return "precision"
        if rms <= self.atol:
            return "fitted"
        return None

    def driver(self, flat: FlatMLP) -> LBFGS | MemberLBFGS | LevenbergMarquardt:
        """The minimiser of one sub-phase over ``flat``'s θ (with ``member_histories`` an ensemble's
        members each their own L-BFGS)."""
        if self.settings.optimizer == "lm":
            return LevenbergMarquardt(flat)
        if flat.members > 1 and self.settings.member_histories:
            return MemberLBFGS(flat, self.history_size)
        return LBFGS(flat.theta, flat.grad, flat.loss_and_grad, self.history_size)

    def _phase(
        self,
        network: GrowingMLP | GrowingEnsemble,
        optimizer: NoOptimizerState,
        inputs: Tensor,
        targets: Tensor,
        development: Development | None,
        budget: int,
        example_weights: Tensor | None,
        precision: float,
        steps: int = 1,
    ) -> AdaptationResult:
        result = AdaptationResult()
        if development is not None:
            development.reset()
        n = inputs.shape[0]
        targets = targets.to(network.dtype)
        iterations = 0
        while True:  # one sub-phase per network size
            flat = FlatMLP(network, inputs, targets, self.weight_decay, example_weights=example_weights)
            driver = self.driver(flat)

            def check(_iteration: int, loss: float, flat: FlatMLP = flat) -> str | None:
                self._finite(loss)
                return self._stop(*flat.unit_errors(), precision)

            def member_check(member: int, _iteration: int, loss: float, flat: FlatMLP = flat) -> str | None:
                self._finite(loss)
                return self._stop(*flat.member_unit_errors(member), precision)

            remaining = max(budget - iterations, 0)
            with torch.inference_mode():  # the pass needs no autograd: the dispatcher skips its keys (bit-identical)
                run: FitResult
                if isinstance(driver, MemberLBFGS):  # each member its own stop rule
                    run = driver.minimize(remaining, 10 * remaining, self.check_every, self.rtol, member_check)
                else:
                    run = driver.minimize(remaining, 10 * remaining, self.check_every, self.rtol, check)
            self._finite(run.loss)
            iterations += run.iterations
            worst = flat.unit_errors()[0]
            flat.write_back()
            result.epochs += run.evaluations
            passes = run.evaluations + run.iterations * driver.passes_per_iteration
            result.weight_updates += passes * n * flat.num_weights
            result.iterations = iterations
            result.max_unit_error = worst
            result.reached = worst <= precision
            result.converged = run.converged
            result.stop_reason = run.reason
            # a spent budget grows only with development.after_budget, and then ends the phase: no iterations are
            # left to train the new units (the next phase trains them)
            spent = run.reason in BUDGET_REASONS and development is not None and development.after_budget
            if not (run.converged or spent) or result.reached or development is None:
                break
            if not development.after_convergence(run.loss, network, len(result.grown), steps):
                break
            if development.grow(network) == 0:
                break
            result.grown.append((iterations, network.hidden_sizes))
            if spent:
                break
        with torch.no_grad():
            out = network(inputs)
            result.error = float(((targets - out) ** 2).sum())
        return result


def make_adaptation(settings: AdaptationSettings, generator: torch.Generator | None = None) -> Adaptation:
    """The trainer ``settings.optimizer`` names; SGD's mini-batches draw from ``generator``."""
    if settings.optimizer in CONVERGED_OPTIMIZERS:
        return ConvergedAdaptation(settings)
    return SGDAdaptation(settings, generator)
