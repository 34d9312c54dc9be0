"""Label-free criticality: a committee of K networks trained as one batched model (METHOD.md §5.8).

eq. 10 needs a candidate's label y_p, so every bred child costs a teacher query before criticality
can judge it. A committee of K one-hidden-layer nets, each fitted to a bootstrap of D from its own
initial weights, estimates it without the label: where the members disagree with each other (or
with the learner's network), the learner's error is probably large.

The K nets are one model: the learner's own pass (:class:`selfteach.nets.backprop.FlatMLP` with
K members: weights of shape (K, out, in), batched matrix products on one flat float64 parameter
vector) minimised by the learner's own driver (:class:`selfteach.nets.lbfgs.LBFGS`, with the
learner's default history of ``HISTORY_SIZE`` curvature pairs). The objective is the sum over
members of eq. 6 weighted by the member's bootstrap counts plus α‖W‖², so the members do not
interact except through the shared line search.

With an ensemble as the network (``network.members`` > 1, :mod:`selfteach.nets.ensemble`) the
committee's nets are not built: the network's own members are the committee and
:meth:`Committee.disagreement` scores them (``size``, ``hidden``, ``bootstrap``, ``max_iter`` and
``init_scale`` then go unused).
"""

from __future__ import annotations

import torch
from torch import Tensor

from ..config.settings import HISTORY_SIZE, CommitteeSettings
from ..nets.backprop import FlatMLP
from ..nets.lbfgs import LBFGS

__all__ = ["Committee"]


class Committee:
    """K networks fitted to bootstraps of D from different initial weights, as one batched :class:`FlatMLP`.

    ``estimate`` scores inputs by how much the members disagree: ``variance`` is the members'
    variance around their mean, ``deviation`` the mean squared distance of the members from a
    reference prediction (the learner's own network: its variance plus the squared gap between the
    committee's mean and the network), both averaged over the output units like eq. 10.
    """

    def __init__(self, settings: CommitteeSettings) -> None:
        self.size, self.hidden, self.bootstrap = int(settings.size), int(settings.hidden), bool(settings.bootstrap)
        self.weight_decay, self.max_iter = float(settings.weight_decay), int(settings.max_iter)
        self.init_scale = float(settings.init_scale)
        self.score = settings.score

    def fit(
        self, inputs: Tensor, targets: Tensor, generator: torch.Generator, hidden: int, identity_output: bool = True
    ) -> FlatMLP:
        """A fitted committee on (inputs, targets); every draw (bootstraps, weights) from ``generator``.

        L-BFGS runs for ``max_iter`` iterations unless its line search finds no lower point first."""
        n = inputs.shape[0]
        h = self.hidden or int(hidden)
        weights = None
        if self.bootstrap:
            picks = torch.randint(n, (self.size, n), generator=generator)
            weights = torch.zeros(self.size, n, dtype=torch.float64).scatter_add_(
                1, picks, torch.ones(self.size, n, dtype=torch.float64)
            )
        model = FlatMLP.batched(
            [inputs.shape[1], h, targets.shape[1]],
            self.size,
            inputs,
            targets,
            self.weight_decay,
            weights,
            identity_output,
        )
        model.initialise(self.init_scale, generator)
        with torch.inference_mode():  # no autograd in the hand-written pass (bit-identical, fewer dispatch keys)
            LBFGS(model.theta, model.grad, model.loss_and_grad, HISTORY_SIZE).minimize(
                self.max_iter, 10 * self.max_iter, check_every=self.max_iter
            )
        return model

    @torch.no_grad()
    def estimate(self, model: FlatMLP, inputs: Tensor, reference: Tensor | None = None) -> Tensor:
        """Estimated criticality of every input, (M,), from the members' disagreement."""
        return self.disagreement(model.predict(inputs), reference)

    def disagreement(self, predictions: Tensor, reference: Tensor | None = None) -> Tensor:
        """The score of members' predictions (K, M, O) per input, (M,): ``variance`` around their mean, or
        ``deviation`` from ``reference`` (M, O); an ensemble network passes its own members and their mean,
        where the two scores are the same."""
        if self.score == "deviation" and reference is not None:
            return ((predictions - reference.to(predictions.dtype).unsqueeze(0)) ** 2).mean(dim=(0, 2))
        return predictions.var(dim=0, unbiased=False).mean(dim=1)
