"""Label-free criticality: a committee of K networks trained as one batched model (issue 11).

eq. 10 needs a candidate's label y_p, so every bred child costs a teacher query before criticality
can judge it. A committee of K one-hidden-layer nets, each fitted to a bootstrap of D from its own
initial weights, estimates it without the label: where the members disagree with each other (or
with the learner's network), the learner's error is probably large.

The K nets are one model: the learner's own pass (:class:`selfteach.nets.backprop.FlatMLP` with
K members: weights of shape (K, out, in), batched matrix products on one flat float64 parameter
vector) minimised by the learner's own driver (:class:`selfteach.nets.lbfgs.LBFGS`). The objective is
the sum over members of eq. 6 weighted by the member's bootstrap counts plus α‖W‖², so the members
do not interact except through the shared line search.

With an ensemble as the network (``network.members`` > 1, :mod:`selfteach.nets.ensemble`) the
committee's nets are not built: the network's own members are the committee and
:meth:`Committee.disagreement` scores them (``size``, ``hidden``, ``bootstrap``, ``max_iter`` and
``init_scale`` then go unused).
"""

from __future__ import annotations

import torch
from torch import Tensor

from ..config.ranges import require
from ..nets.backprop import FlatMLP
from ..nets.lbfgs import LBFGS

__all__ = ["Committee", "SCORES"]

SCORES = ("deviation", "variance")
HISTORY = 20  # L-BFGS curvature pairs, as the learner's adaptation.history_size


class Committee:
    """K networks fitted to bootstraps of D from different initial weights, as one :class:`BatchedMLP`.

    ``estimate`` scores inputs by how much the members disagree: ``variance`` is the members'
    variance around their mean, ``deviation`` the mean squared distance of the members from a
    reference prediction (the learner's own network: its variance plus the squared gap between the
    committee's mean and the network), both averaged over the output units like eq. 10.
    """

    def __init__(
        self,
        size: int = 8,
        hidden: int = 0,
        bootstrap: bool = True,
        weight_decay: float = 1e-4,
        max_iter: int = 200,
        init_scale: float = 0.5,
        score: str = "deviation",
    ) -> None:
        require("creation.committee.size", size)  # selfteach.config.ranges: 0 (off) or >= 2
        if size == 0:
            raise ValueError("creation.committee.size: 0 is off; a Committee needs >= 2 networks")
        for key, value in (
            ("hidden", hidden),
            ("max_iter", max_iter),
            ("weight_decay", weight_decay),
            ("init_scale", init_scale),
            ("score", score),
        ):
            require(f"creation.committee.{key}", value)  # selfteach.config.ranges, as validation checks them
        self.size, self.hidden, self.bootstrap = int(size), int(hidden), bool(bootstrap)
        self.weight_decay, self.max_iter, self.init_scale = float(weight_decay), int(max_iter), float(init_scale)
        self.score = score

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
            LBFGS(model.theta, model.grad, model.loss_and_grad, HISTORY).minimize(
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
