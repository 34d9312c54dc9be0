"""Adaptation: backpropagation with momentum on the training set (eq. 6, 8)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch
from torch import Tensor

from .development import Development
from .network import GrowingMLP

__all__ = ["Adaptation", "AdaptationResult", "NonFiniteLossError", "OPTIMIZERS"]

OPTIMIZERS = ("sgd", "adam")


class NonFiniteLossError(FloatingPointError):
    """The training error became NaN or infinite; the weights are no longer usable."""


@dataclass
class AdaptationResult:
    """What one adaptation phase did."""

    epochs: int = 0
    presentations: int = 0  # pattern presentations
    weight_updates: int = 0  # T: weights x presentations (METHOD.md 5.6)
    error: float = math.nan  # E, eq. 6 summed over the training set, at the last epoch
    max_unit_error: float = math.nan
    reached: bool = False  # every unit of every example within the desired precision
    grown: list = field(default_factory=list)  # (epoch, hidden sizes after growth) per development stage


class Adaptation:
    """Trains the network on D until every example is within the desired precision or the epoch budget is spent.

    eq. 8: Δw(t) = −ε ∂E_p/∂w + η Δw(t−1) (the paper prints "+ε"; descent is meant), on the
    sum-of-squares error e_p of eq. 6. ``batch_size`` 1 is the paper's per-pattern rule; larger
    batches (0: the whole set) average e_p over the batch, so ε keeps its meaning per pattern.
    Every Δt epochs the development test (eq. 9) may grow the hidden layer; the optimizer keeps
    its momentum for the old weights.
    """

    def __init__(self, learning_rate: float = 2.0, momentum: float = 0.9, batch_size: int = 0,
                 precision: float = 0.1, max_epochs: int = 2000, generator: torch.Generator | None = None,
                 optimizer: str = "sgd") -> None:
        if optimizer not in OPTIMIZERS:
            raise ValueError(f"adaptation.optimizer must be one of {OPTIMIZERS}, got '{optimizer}'")
        if not (learning_rate > 0 and math.isfinite(learning_rate)):
            raise ValueError(f"adaptation.learning_rate (ε) must be > 0, got {learning_rate}")
        if not 0 <= momentum < 1:
            raise ValueError(f"adaptation.momentum (η) must be in [0, 1), got {momentum}")
        if batch_size < 0:
            raise ValueError(f"adaptation.batch_size must be >= 0 (0: full batch), got {batch_size}")
        if not 0 < precision < 1:
            raise ValueError(f"adaptation.precision must be in (0, 1), got {precision}")
        if max_epochs < 1:
            raise ValueError(f"adaptation.max_epochs must be >= 1, got {max_epochs}")
        self.learning_rate = float(learning_rate)
        self.momentum = float(momentum)
        self.batch_size = int(batch_size)
        self.precision = float(precision)
        self.max_epochs = int(max_epochs)
        self.generator = generator
        self.optimizer = optimizer

    def make_optimizer(self, network: GrowingMLP) -> torch.optim.Optimizer:
        """SGD with momentum is eq. 8; Adam (β1 = η) is offered beyond the paper: it fits far faster."""
        if self.optimizer == "adam":
            return torch.optim.Adam(network.parameters(), lr=self.learning_rate, betas=(self.momentum, 0.999))
        return torch.optim.SGD(network.parameters(), lr=self.learning_rate, momentum=self.momentum)

    def train(self, network: GrowingMLP, optimizer: torch.optim.Optimizer, inputs: Tensor, targets: Tensor,
              development: Development | None = None, max_epochs: int | None = None) -> AdaptationResult:
        """One adaptation phase on (inputs, targets); grows ``network`` in place when development says so."""
        n = inputs.shape[0]
        if n == 0:
            raise ValueError("adaptation needs at least one training example")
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
            if worst <= self.precision:
                result.reached = True
                break
            if epoch == budget:
                break
            if (development is not None and development.due(epoch) and network.can_grow(development.layer)
                    and (development.max_stages_per_step is None or len(result.grown) < development.max_stages_per_step)):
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
                    idx = order[start:start + batch]
                    optimizer.zero_grad(set_to_none=True)
                    ((targets[idx] - network(inputs[idx])) ** 2).sum(dim=1).mean().backward()
                    optimizer.step()
            result.epochs += 1
            result.presentations += n
            result.weight_updates += n * network.num_weights
        return result
