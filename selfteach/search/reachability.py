"""Reachability: which children of a creation round are probably out of the teacher's reach (METHOD.md §5.8).

Only what the teacher said is used: the positions it labelled and the ones it rejected.
"""

from __future__ import annotations

import math
from itertools import combinations_with_replacement

import torch
from torch import Tensor

from ..config.settings import ReachabilitySettings

__all__ = ["Reachability", "unit_cube"]

# A length below which a scale or a distance counts as zero (a fixed axis of the box, a child on a rejected
# position): divisions are clamped to it.
TINY = 1e-12
# Two distances from the reachable centroid this close are equal (in_shadow's "no nearer than").
SAME_DISTANCE = 1e-9
# The margin and trust rules flag a child with a risk just above the threshold (risk > threshold is skipped),
# rising with how far past the rule's line it is: keep_at_least, short of children, asks the least risky first.
JUST_ABOVE = 1e-6
MARGIN_RISK_PER_RATIO = 0.1  # margin: the risk's rise per unit of (margin x d_reachable / d_rejected) above 1
# The logistic rule's Newton iterations: at most NEWTON_STEPS, stopping when no coefficient moves NEWTON_TOLERANCE;
# HESSIAN_JITTER keeps the Hessian invertible where a feature is constant (a fixed axis).
NEWTON_STEPS = 25
NEWTON_TOLERANCE = 1e-8
HESSIAN_JITTER = 1e-9


def unit_cube(positions: Tensor, low: Tensor, high: Tensor) -> Tensor:
    """Positions in the box [low, high] scaled to the unit cube, in float64 (a fixed axis stays 0)."""
    scale = (high - low).to(torch.float64).clamp_min(TINY)
    return (positions.to(torch.float64) - low.to(torch.float64)) / scale


class Reachability:
    """A rule on the positions the teacher did and did not reach.

    ``knn``: a child is judged probably unreachable when, among its ``k`` nearest labelled positions
    within ``radius`` (in the workspace box scaled to the unit cube), more than ``threshold`` of them
    were rejected by the teacher. A child with no labelled neighbour that close is asked: nothing is
    known. ``logistic``: a logistic regression on the position's monomials up to ``degree`` (2: a
    quadric), the classes weighted to equal mass or (``balanced`` off) every answer the same, which
    makes P(unreachable) the share of such queries the teacher rejects. ``shadow``: the
    knn rule, and besides it a child in the shadow of a rejected position is skipped: seen from the
    centroid of the reachable positions, it lies within ``shadow_angle`` degrees of the ray through a
    rejected position and no nearer to the centroid than it (a work space that is star-shaped about
    its reachable centroid, a box cut by a shell, has nothing reachable behind an unreachable target
    on that ray). With ``trust`` > 0 (any rule), once something was rejected, a child farther than
    ``trust`` from every reachable position is flagged too, and with ``margin`` > 0 one whose nearest
    rejected position is nearer than ``margin`` times its nearest reachable one. Every rule uses only
    what the teacher said: labelled and rejected queries. The rule holds no state: it is rebuilt from
    D, C and the rejected queries every round.
    """

    def __init__(self, settings: ReachabilitySettings) -> None:
        self.method, self.l2 = settings.method, float(settings.l2)
        self.degree, self.balanced = int(settings.degree), bool(settings.balanced)
        self.k, self.radius, self.threshold = int(settings.k), float(settings.radius), float(settings.threshold)
        self.shadow_angle = float(settings.shadow_angle)
        # batch > 0: a round asks in sub-batches of this many, the rule refitted between them; trust > 0:
        # flag children farther than this from every reachable position; margin > 0:
        # flag children nearer a rejected position than margin x a reachable one; weight > 0: novelty times
        # P(reachable)^weight of the logistic rule
        self.batch, self.trust = int(settings.batch), float(settings.trust)
        self.margin, self.weight = float(settings.margin), float(settings.weight)

    def risk(self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor, high: Tensor) -> Tensor:
        """(N,) float64 in [0, 1]: how unreachable each position looks (it is skipped above ``threshold``).

        knn: the share of rejected positions among the near neighbours (0 with none near); logistic:
        P(unreachable); shadow: 1 in a rejected position's shadow, else the knn share.
        """
        n = positions.shape[0]
        if n == 0 or unreachable.shape[0] == 0:
            return torch.zeros(n, dtype=torch.float64)
        if self.method == "logistic" and reachable.shape[0] == 0:
            return torch.zeros(n, dtype=torch.float64)
        if self.method == "logistic":
            share = self.unreachable_probability(positions, reachable, unreachable, low, high)
            if not (self.margin or self.trust):
                return share  # the distances below serve only the knn share, margin and trust
        ref = torch.cat([unit_cube(reachable, low, high), unit_cube(unreachable, low, high)])
        cand = unit_cube(positions, low, high)
        dist = torch.cdist(cand, ref)
        if self.method != "logistic":
            bad = torch.cat([torch.zeros(reachable.shape[0]), torch.ones(unreachable.shape[0])]).to(torch.float64)
            k = min(self.k, ref.shape[0])
            near, idx = dist.topk(k, dim=1, largest=False)
            inside = (near <= self.radius).to(torch.float64)
            share = (bad[idx] * inside).sum(dim=1) / inside.sum(dim=1).clamp_min(1.0)
        if self.method == "shadow" and reachable.shape[0]:
            share = torch.where(
                self.in_shadow(cand, unit_cube(reachable, low, high), unit_cube(unreachable, low, high)),
                torch.ones_like(share),
                share,
            )
        if self.margin and reachable.shape[0]:
            # Asked only when clearly on the reachable side: its nearest rejected position at least
            # `margin` times as far as its nearest reachable one; the closer the rejected, the riskier.
            d_reach = dist[:, : reachable.shape[0]].min(dim=1).values
            d_rej = dist[:, reachable.shape[0] :].min(dim=1).values
            ratio = self.margin * d_reach / d_rej.clamp_min(TINY)
            flagged = (self.threshold + JUST_ABOVE + MARGIN_RISK_PER_RATIO * (ratio - 1.0)).clamp(max=1.0)
            share = torch.where(ratio > 1.0, torch.maximum(share, flagged), share)
        if self.trust and reachable.shape[0]:
            # Far from every reachable position (once the teacher has rejected something) is unknown
            # ground: flagged, the farther the riskier (keep_at_least asks the nearest first).
            gap = dist[:, : reachable.shape[0]].min(dim=1).values - self.trust
            share = torch.where(
                gap > 0, torch.maximum(share, (self.threshold + JUST_ABOVE + gap).clamp(max=1.0)), share
            )
        return share

    def in_shadow(self, cand: Tensor, reachable: Tensor, unreachable: Tensor) -> Tensor:
        """(N,) bool: candidates (unit-cube positions) behind a rejected one as seen from the reachable centroid."""
        centre = reachable.mean(dim=0)
        c, u = cand - centre, unreachable - centre
        cn, un = c.norm(dim=1, keepdim=True), u.norm(dim=1, keepdim=True)
        cos = (c / cn.clamp_min(TINY)) @ (u / un.clamp_min(TINY)).t()  # (N, U)
        behind = cn >= un.t() - SAME_DISTANCE
        return ((cos >= math.cos(math.radians(self.shadow_angle))) & behind & (un.t() > SAME_DISTANCE)).any(dim=1)

    def probably_unreachable(
        self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor, high: Tensor
    ) -> Tensor:
        """(N,) bool: which ``positions`` to skip, from labelled ``reachable`` and ``unreachable`` positions."""
        return self.risk(positions, reachable, unreachable, low, high) > self.threshold

    def keep_at_least(self, risk: Tensor, count: int) -> Tensor:
        """(N,) bool skip mask of ``risk > threshold``, but never fewer than ``count`` kept: the rule cannot
        starve creation; when it would, the least risky of the flagged children are asked after all."""
        skip = risk > self.threshold
        need = min(int(count), risk.shape[0]) - int((~skip).sum())
        if need > 0:
            flagged = skip.nonzero().flatten()
            order = torch.sort(risk[flagged], stable=True).indices[:need]
            skip[flagged[order]] = False
        return skip

    def _features(self, unit: Tensor) -> Tensor:
        """1 and the coordinates' monomials up to ``degree``: at degree two a quadric boundary (a shell) is
        linear in them."""
        x = unit * 2.0 - 1.0
        columns = [torch.ones(x.shape[0], 1, dtype=x.dtype), x]
        if self.degree >= 2:
            i, j = torch.triu_indices(x.shape[1], x.shape[1])
            columns.append(x[:, i] * x[:, j])  # degree two in the order the quadric rule always had
        for d in range(3, self.degree + 1):
            terms = torch.tensor(list(combinations_with_replacement(range(x.shape[1]), d)), dtype=torch.long)
            columns.append(x[:, terms].prod(dim=2))
        return torch.cat(columns, dim=1)

    def unreachable_probability(
        self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor, high: Tensor
    ) -> Tensor:
        """P(unreachable) of every position by L2-regularised logistic regression on the monomials up to
        ``degree``, fitted (deterministically, Newton's method) to the labelled and rejected positions,
        the classes weighted to equal mass (``balanced``) or every answer the same."""
        feats = self._features(torch.cat([unit_cube(reachable, low, high), unit_cube(unreachable, low, high)]))
        y = torch.cat([torch.zeros(reachable.shape[0]), torch.ones(unreachable.shape[0])]).to(torch.float64)
        if self.balanced:
            w = torch.where(y > 0, 0.5 / unreachable.shape[0], 0.5 / reachable.shape[0]).to(torch.float64)
        else:
            w = torch.full_like(y, 1.0 / y.shape[0])
        beta = torch.zeros(feats.shape[1], dtype=torch.float64)
        reg = self.l2 * torch.eye(feats.shape[1], dtype=torch.float64)
        reg[0, 0] = 0.0  # no penalty on the intercept
        for _ in range(NEWTON_STEPS):
            p = torch.sigmoid(feats @ beta)
            grad = feats.t() @ (w * (p - y)) + reg @ beta
            hess = (
                feats.t() @ (feats * (w * p * (1 - p)).unsqueeze(1))
                + reg
                + HESSIAN_JITTER * torch.eye(feats.shape[1], dtype=torch.float64)
            )
            step = torch.linalg.solve(hess, grad)
            beta = beta - step
            if float(step.abs().max()) < NEWTON_TOLERANCE:
                break
        return torch.sigmoid(self._features(unit_cube(positions, low, high)) @ beta)
