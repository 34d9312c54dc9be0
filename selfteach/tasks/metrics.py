"""Generalization measures of a network on a set of labelled examples (METHOD.md 5.5).

:func:`grid_scores` is what every task measures (G and the unit error); a task's ``metrics`` adds its own
(an arm's angle and position errors, a classifier's accuracy); :func:`evaluate` asks a task for them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import torch
from torch import Tensor

from .codes import VectorCode
from .examples import Examples

__all__ = ["evaluate", "metric_names", "grid_scores", "HALF_LEVEL", "spearman"]

# G's tolerance: a decoded value counts as right within half an output level of the teacher's (plus rounding).
HALF_LEVEL = 0.5 + 1e-9


def grid_scores(code: VectorCode, outputs: Tensor, values: Tensor, examples: Examples) -> dict[str, float]:
    """G (the share of examples whose every decoded value lies within half a level of the teacher's) and
    ``error``, the mean over examples of the squared unit errors summed over output units (eq. 7)."""
    true_levels = code.value_to_level(examples.values.to(torch.float64))
    levels = code.value_to_level(values.to(torch.float64))
    correct = ((levels - true_levels).abs() <= HALF_LEVEL).all(dim=1)
    return {
        "G": float(correct.float().mean()),
        "error": float(((examples.targets.to(outputs.dtype) - outputs) ** 2).sum(dim=1).mean()),
    }


def metric_names(task) -> tuple[str, ...]:
    """The keys ``evaluate`` returns for ``task`` (without prefix): its ``metric_names``, G and error at least."""
    return tuple(getattr(task, "metric_names", ("G", "error")))


@torch.no_grad()
def evaluate(network: Callable[[Tensor], Tensor], examples: Examples, task, prefix: str = "") -> dict[str, float]:
    """The task's metrics of ``network`` (a net, or any map from inputs to outputs) on ``examples``, each key
    prefixed by ``prefix``.

    Every task reports G, the fraction of examples whose every decoded value lies within half an
    output level of the teacher's (docs/METHOD.md §5.5; the same question for every output code: for
    a binary or Gray code "every unit on the right side of 0.5", for a thermometer or real unit "the
    decoded level within ±0.5 of the true one"), and ``error``, the mean squared error of the output
    units. The arm (:class:`~selfteach.tasks.task.IKTask`) adds the mean joint-angle error in degrees and the
    mean position error in mm of the decoded angles through forward kinematics; a classifier adds its
    accuracy. An empty set gives NaN for every metric.
    """
    if len(examples) == 0:
        return {f"{prefix}{k}": math.nan for k in metric_names(task)}
    out = task.metrics(network(examples.inputs), examples)
    return {f"{prefix}{k}": out[k] for k in metric_names(task)}


def spearman(a: torch.Tensor, b: torch.Tensor) -> float:
    """Spearman's rank correlation of two 1-D tensors (NaN below 3 pairs or for a constant one)."""
    if a.numel() < 3 or a.numel() != b.numel():
        return float("nan")

    def ranks(v: torch.Tensor) -> torch.Tensor:
        v = v.to(torch.float64).flatten()
        order = torch.argsort(v, stable=True)
        r = torch.empty_like(v)
        r[order] = torch.arange(v.numel(), dtype=torch.float64)
        # ties share their mean rank
        uniq, inverse = torch.unique(v, return_inverse=True)
        if uniq.numel() < v.numel():
            sums = torch.zeros(uniq.numel(), dtype=torch.float64).index_add_(0, inverse, r)
            counts = torch.zeros(uniq.numel(), dtype=torch.float64).index_add_(0, inverse, torch.ones_like(r))
            r = (sums / counts)[inverse]
        return r

    ra, rb = ranks(a), ranks(b)
    ra, rb = ra - ra.mean(), rb - rb.mean()
    denom = float(ra.norm() * rb.norm())
    return float((ra * rb).sum()) / denom if denom > 0 else float("nan")
