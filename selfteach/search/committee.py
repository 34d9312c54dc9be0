"""Label-free criticality: a committee of K networks trained as one batched model (issue 11).

eq. 10 needs a candidate's label y_p, so every bred child costs a teacher query before criticality
can judge it. A committee of K one-hidden-layer nets, each fitted to a bootstrap of D from its own
initial weights, estimates it without the label: where the members disagree with each other (or
with the learner's network), the learner's error is probably large.

The K nets are one model: weights of shape (K, out, in), a forward and backward pass of batched
matrix products (``torch.baddbmm``/``torch.bmm``) on one flat float64 parameter vector, minimised by
full-batch L-BFGS like :class:`selfteach.nets.backprop.FlatMLP`. The objective is the sum over members of
eq. 6 weighted by the member's bootstrap counts plus α‖W‖², so the members do not interact except
through the shared line search. ``tests/test_committee.py`` checks the gradient against autograd's.
"""

from __future__ import annotations

import torch
from torch import Tensor

from ..config.ranges import require

__all__ = ["BatchedMLP", "Committee", "spearman", "SCORES"]

SCORES = ("deviation", "variance")


class BatchedMLP:
    """K sigmoid-hidden MLPs (in → hidden → out) on one flat θ; outputs identity or sigmoid.

    ``weights`` (K, N) are per-member example weights (bootstrap counts); None: every example once.
    """

    def __init__(
        self,
        size: int,
        in_features: int,
        hidden: int,
        out_features: int,
        inputs: Tensor,
        targets: Tensor,
        weights: Tensor | None = None,
        weight_decay: float = 0.0,
        identity_output: bool = True,
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.size, self.hidden = int(size), int(hidden)
        self.in_features, self.out_features = int(in_features), int(out_features)
        k, h, i, o = self.size, self.hidden, self.in_features, self.out_features
        self.dtype = dtype
        self.weight_decay = float(weight_decay)
        self.identity_output = bool(identity_output)
        self.shapes = [(k, h, i), (k, h), (k, o, h), (k, o)]
        numel = sum(torch.Size(s).numel() for s in self.shapes)
        self.theta = torch.zeros(numel, dtype=dtype)
        self.grad = torch.zeros(numel, dtype=dtype)
        self.w1, self.b1, self.w2, self.b2 = self._views(self.theta)
        self.g_w1, self.g_b1, self.g_w2, self.g_b2 = self._views(self.grad)
        self.set_data(inputs, targets, weights)
        self.evaluations = 0

    def _views(self, flat: Tensor) -> list[Tensor]:
        views, offset = [], 0
        for s in self.shapes:
            n = torch.Size(s).numel()
            views.append(flat[offset : offset + n].view(s))
            offset += n
        return views

    def set_data(self, inputs: Tensor, targets: Tensor, weights: Tensor | None = None) -> None:
        self.inputs = inputs.to(self.dtype)
        self.targets = targets.to(self.dtype)
        n = self.inputs.shape[0]
        if weights is None:
            weights = torch.ones(self.size, n, dtype=self.dtype)
        self.example_weights = weights.to(self.dtype).reshape(self.size, n, 1)

    def initialise(self, scale: float, generator: torch.Generator | None) -> None:
        """Every weight and bias uniform in [-scale, scale], one draw for all members."""
        draw = torch.rand(self.theta.shape, generator=generator, dtype=torch.float64)
        self.theta.copy_(((2.0 * draw - 1.0) * scale).to(self.dtype))

    @property
    def num_weights(self) -> int:
        return self.theta.numel()

    def _forward(self, inputs: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        x = inputs.to(self.dtype).unsqueeze(0).expand(self.size, -1, -1)  # (K, N, in), no copy
        a1 = torch.sigmoid(torch.baddbmm(self.b1.unsqueeze(1), x, self.w1.transpose(1, 2)))  # (K, N, h)
        out = torch.baddbmm(self.b2.unsqueeze(1), a1, self.w2.transpose(1, 2))  # (K, N, out)
        if not self.identity_output:
            out = torch.sigmoid(out)
        return x, a1, out

    @torch.no_grad()
    def predict(self, inputs: Tensor) -> Tensor:
        """Every member's outputs on ``inputs``: (K, M, out)."""
        return self._forward(inputs)[2]

    @torch.no_grad()
    def loss_and_grad(self) -> Tensor:
        """Σ_k Σ_p c_kp ‖y_p − f_k(x_p)‖² + α Σ_k ‖W_k‖²; the gradient lands in ``self.grad``."""
        self.evaluations += 1
        x, a1, out = self._forward(self.inputs)
        diff = out - self.targets.unsqueeze(0)
        wdiff = diff * self.example_weights
        loss = (wdiff * diff).sum()
        d2 = 2.0 * wdiff
        if not self.identity_output:
            d2 = d2 * out * (1.0 - out)
        torch.bmm(d2.transpose(1, 2), a1, out=self.g_w2)
        torch.sum(d2, dim=1, out=self.g_b2)
        d1 = torch.bmm(d2, self.w2) * a1 * (1.0 - a1)
        torch.bmm(d1.transpose(1, 2), x, out=self.g_w1)
        torch.sum(d1, dim=1, out=self.g_b1)
        if self.weight_decay:
            a = self.weight_decay
            self.g_w1.add_(self.w1, alpha=2.0 * a)
            self.g_w2.add_(self.w2, alpha=2.0 * a)
            loss = loss + a * ((self.w1 * self.w1).sum() + (self.w2 * self.w2).sum())
        return loss

    def fit(self, max_iter: int, history_size: int = 20) -> int:
        """Full-batch L-BFGS (strong Wolfe) on the stacked θ for at most ``max_iter`` iterations."""
        theta = self.theta
        theta.grad = self.grad
        opt = torch.optim.LBFGS(
            [theta],
            lr=1.0,
            max_iter=int(max_iter),
            max_eval=10 * int(max_iter),
            history_size=history_size,
            line_search_fn="strong_wolfe",
            tolerance_grad=1e-10,
            tolerance_change=1e-12,
        )
        opt.step(self.loss_and_grad)
        return int(opt.state[theta].get("n_iter", 0))


def spearman(a: Tensor, b: Tensor) -> float:
    """Spearman's rank correlation of two 1-D tensors (NaN below 3 pairs or for a constant one)."""
    if a.numel() < 3 or a.numel() != b.numel():
        return float("nan")

    def ranks(v: Tensor) -> Tensor:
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
        if size < 2:
            raise ValueError(f"creation.committee.size must be 0 (off) or >= 2 networks, got {size}")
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
    ) -> BatchedMLP:
        """A fitted committee on (inputs, targets); every draw (bootstraps, weights) from ``generator``."""
        n = inputs.shape[0]
        h = self.hidden or int(hidden)
        weights = None
        if self.bootstrap:
            picks = torch.randint(n, (self.size, n), generator=generator)
            weights = torch.zeros(self.size, n, dtype=torch.float64).scatter_add_(
                1, picks, torch.ones(self.size, n, dtype=torch.float64)
            )
        model = BatchedMLP(
            self.size,
            inputs.shape[1],
            h,
            targets.shape[1],
            inputs,
            targets,
            weights,
            self.weight_decay,
            identity_output,
        )
        model.initialise(self.init_scale, generator)
        model.fit(self.max_iter)
        return model

    @torch.no_grad()
    def estimate(self, model: BatchedMLP, inputs: Tensor, reference: Tensor | None = None) -> Tensor:
        """Estimated criticality of every input, (M,), from the members' disagreement."""
        pred = model.predict(inputs)  # (K, M, O)
        if self.score == "deviation" and reference is not None:
            return ((pred - reference.to(pred.dtype).unsqueeze(0)) ** 2).mean(dim=(0, 2))
        return pred.var(dim=0, unbiased=False).mean(dim=1)
