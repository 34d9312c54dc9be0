"""Selection: which candidates join the training set (eq. 10), and the baselines' alternatives."""

from __future__ import annotations

import torch
from torch import Tensor

from ..config.settings import SelectionSettings

__all__ = [
    "criticality",
    "select_most_critical",
    "select_random",
    "greedy_sampling",
    "farthest_first",
    "Selection",
]


@torch.no_grad()
def criticality(network: torch.nn.Module, inputs: Tensor, targets: Tensor) -> Tensor:
    """eq. 10: e_p = ‖y_p − f(x_p; w)‖² / dim(y_p) for every example, in one batched pass."""
    if inputs.shape[0] == 0:
        return torch.zeros(0, dtype=targets.dtype)
    return ((targets - network(inputs)) ** 2).mean(dim=1)


def select_most_critical(scores: Tensor, lam: int) -> Tensor:
    """Indices of the λ highest scores; ties go to the earlier candidate, so runs are reproducible."""
    lam = min(int(lam), scores.shape[0])
    order = torch.sort(scores, descending=True, stable=True).indices
    return order[:lam]


def select_random(num_candidates: int, lam: int, generator: torch.Generator) -> Tensor:
    """λ candidates drawn uniformly without replacement: no criticality (the random baseline)."""
    lam = min(int(lam), num_candidates)
    return torch.randperm(num_candidates, generator=generator)[:lam]


@torch.no_grad()
def greedy_sampling(
    cand_inputs: Tensor, cand_predictions: Tensor, train_inputs: Tensor, train_targets: Tensor, lam: int
) -> Tensor:
    """Improved greedy sampling, iGS (Wu, Lin & Huang 2019): λ candidates far from D in input and output.

    Each pick maximises min over labelled q of ‖x − x_q‖ · ‖f(x) − y_q‖, with the network's
    prediction f(x) standing in for the unknown output; the picked point then counts as labelled
    (with its prediction) for the next pick. It needs no labels of the candidates.
    """
    lam = min(int(lam), cand_inputs.shape[0])
    dx = torch.cdist(cand_inputs, train_inputs)
    dy = torch.cdist(cand_predictions, train_targets)
    score = (dx * dy).min(dim=1).values

    def distance_to(i: int) -> Tensor:
        return (
            torch.cdist(cand_inputs, cand_inputs[i : i + 1])
            * torch.cdist(cand_predictions, cand_predictions[i : i + 1])
        )[:, 0]

    return farthest_first(score, distance_to, lam)


def farthest_first(score: Tensor, distance_to, k: int) -> Tensor:
    """Greedy max-min picks: each takes the highest score (ties: the earlier one), then every score
    becomes the smaller of itself and its distance to the pick, ``distance_to(i)`` (N,)."""
    score = score.clone()
    chosen: list[int] = []
    for _ in range(min(int(k), score.shape[0])):
        i = int(torch.argmax(score))
        chosen.append(i)
        score = torch.minimum(score, distance_to(i))
        score[chosen] = -1.0
    return torch.tensor(chosen, dtype=torch.long)


class Selection:
    """Chooses λ candidates of C for D by one strategy: criticality (the paper), random, or iGS."""

    def __init__(self, settings: SelectionSettings) -> None:
        self.lam = int(settings.lam)
        self.strategy = settings.strategy

    @property
    def needs_labels(self) -> bool:
        """Whether every candidate must be labelled before selection (eq. 10 needs y_p)."""
        return self.strategy == "criticality"

    def choose(
        self,
        network: torch.nn.Module,
        cand_inputs: Tensor,
        cand_targets: Tensor,
        train_inputs: Tensor,
        train_targets: Tensor,
        generator: torch.Generator,
        count: int | None = None,
    ) -> Tensor:
        """Indices of the candidates for D: λ of them, or ``count`` (what a budget has left)."""
        lam = self.lam if count is None else int(count)
        if self.strategy == "criticality":
            return select_most_critical(criticality(network, cand_inputs, cand_targets), lam)
        if self.strategy == "random":
            return select_random(cand_inputs.shape[0], lam, generator)
        with torch.no_grad():
            predictions = network(cand_inputs)
        return greedy_sampling(cand_inputs, predictions, train_inputs, train_targets, lam)
