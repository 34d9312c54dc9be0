"""The committee's label-free estimate of a child's criticality, as one creation phase asks it (METHOD.md §5.8).

eq. 10 needs a child's label; creation scores a brood before it asks the teacher, so it asks an
estimator instead: a callable from input codes (M, units) to estimated criticality (M,). Two kinds:

- :class:`MemberDisagreement`: the learner's network is an ensemble (METHOD.md §11), and its own members
  are the committee; nothing is fitted.
- :class:`FittedCommittee`: a :class:`~selfteach.search.committee.Committee` of K nets fitted to D in the
  net's own units (METHOD.md §9), scored against the learner's network.

Both are rebuilt from D for every creation phase (neither w nor D changes within one), so they hold no
state across steps and a resumed run draws what a straight one draws.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import Tensor

from ..nets.scaling import ScaledNetwork
from ..tasks.examples import Examples
from .committee import Committee

__all__ = ["Estimate", "MemberDisagreement", "FittedCommittee", "committee_estimate"]

Estimate = Callable[[Tensor], Tensor]  # input codes (M, units) -> estimated criticality (M,)


class MemberDisagreement:
    """An ensemble network's members as the committee: their disagreement around their mean, per input."""

    def __init__(self, committee: Committee, model: ScaledNetwork) -> None:
        self.committee = committee
        self.model = model

    @torch.no_grad()
    def __call__(self, inputs: Tensor) -> Tensor:
        members = self.model.member_outputs(inputs)
        return self.committee.disagreement(members, members.mean(dim=0))


class FittedCommittee:
    """A committee fitted to D on what the net reads and its scaled targets, scored against the learner's net.

    Fitting draws the bootstraps and initial weights from ``generator`` (the run's)."""

    def __init__(self, committee: Committee, model: ScaledNetwork, train: Examples, generator: torch.Generator) -> None:
        self.committee = committee
        self.model = model
        scaling, core = model.scaling, model.core
        self.fitted = committee.fit(
            scaling.features(train.inputs),
            scaling.scale_targets(train.targets),
            generator,
            core.hidden_sizes[0],
            identity_output=core.output_activation == "identity",
        )

    @torch.no_grad()
    def __call__(self, inputs: Tensor) -> Tensor:
        core = self.model.core
        x = self.model.scaling.features(inputs)
        return self.committee.estimate(self.fitted, x, core(x.to(core.dtype)))


def committee_estimate(
    committee: Committee | None, model: ScaledNetwork, train: Examples, generator: torch.Generator, may_fit: bool
) -> Estimate | None:
    """The estimator of one creation phase, or None where there is none.

    None without a committee; an ensemble's members where the network is one; else a committee fitted to
    ``train`` (D) when it holds at least two examples and ``may_fit`` (False once a budget is spent: no
    round will ask it, and a fit would draw from the run's generator for nothing)."""
    if committee is None:
        return None
    if model.members > 1:
        return MemberDisagreement(committee, model)
    if len(train) >= 2 and may_fit:
        return FittedCommittee(committee, model, train, generator)
    return None
