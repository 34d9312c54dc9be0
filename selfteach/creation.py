"""Creation: breeding new candidate inputs from the training set and having the teacher label them."""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from torch import Tensor

from .ranges import require
from .genetics import (breeder_mutation, class_balanced_reproductivity, flip_bits, reproductivity, rows_in,
                       sample_parents, two_point_crossover, unique_rows)
from .selection import farthest_first
from .task import Examples, GridTask

__all__ = ["Creation", "CreationCounts", "SCHEDULES", "REPRODUCTIVITIES", "most_novel", "most_critical_novel",
           "Reachability"]

SCHEDULES = ("when_needed", "every_step")
REPRODUCTIVITIES = ("general", "class_balanced")
REACHABILITY_METHODS = ("knn", "logistic", "shadow")


@dataclass
class CreationCounts:
    """What creation rounds made and threw away."""

    bred: int = 0  # offspring produced by crossover and mutation
    invalid: int = 0  # bit strings that decode to no valid input
    duplicates: int = 0  # already in D, in C, already rejected, or twice in one brood
    queries: int = 0  # offspring sent to the teacher
    unreachable: int = 0  # queried, but the teacher could not reach or solve them
    labelled: int = 0  # queried and labelled: they joined C
    skipped: int = 0  # not queried: judged probably unreachable by creation.reachability

    def add(self, other: "CreationCounts") -> None:
        for k in self.__dataclass_fields__:
            setattr(self, k, getattr(self, k) + getattr(other, k))


def most_novel(candidates: Tensor, known: Tensor, k: int, low: Tensor, high: Tensor) -> Tensor:
    """Indices of ``k`` candidate positions far from the known ones and from each other (farthest-point).

    Distances are Euclidean in the workspace box scaled to the unit cube, so no coordinate dominates.
    Greedy: each pick maximises the distance to its nearest known or already picked position; ties go
    to the earlier candidate. Beyond the paper: genetic creation alone spreads from the seed example
    one mutation step at a time, which leaves most of the work space untaught for many steps.
    """
    k = min(int(k), candidates.shape[0])
    scale = (high - low).to(torch.float64).clamp_min(1e-12)
    cand = (candidates.to(torch.float64) - low.to(torch.float64)) / scale
    nearest = torch.full((cand.shape[0],), float("inf"), dtype=torch.float64)
    if known.shape[0]:
        ref = (known.to(torch.float64) - low.to(torch.float64)) / scale
        nearest = torch.cdist(cand, ref).min(dim=1).values
    return farthest_first(nearest, lambda i: (cand - cand[i]).norm(dim=1), k)


def _unit(positions: Tensor, low: Tensor, high: Tensor) -> Tensor:
    scale = (high - low).to(torch.float64).clamp_min(1e-12)
    return (positions.to(torch.float64) - low.to(torch.float64)) / scale


def most_critical_novel(candidates: Tensor, known: Tensor, estimate: Tensor, k: int, low: Tensor, high: Tensor,
                        power: float = 1.0) -> Tensor:
    """Indices of ``k`` candidates by farthest-first on distance × (estimate / max estimate)^power.

    Each pick maximises its weighted distance to the nearest known or already picked position, the
    weight being the candidate's estimated criticality relative to the brood's largest: power 0 is
    :func:`most_novel`, a large power follows the estimate alone.
    """
    k = min(int(k), candidates.shape[0])
    cand = _unit(candidates, low, high)
    top = float(estimate.max()) if estimate.numel() else 0.0
    weight = (estimate.to(torch.float64) / top).clamp_min(0.0) ** float(power) if top > 0 \
        else torch.ones(cand.shape[0], dtype=torch.float64)
    nearest = torch.full((cand.shape[0],), float("inf"), dtype=torch.float64)
    if known.shape[0]:
        nearest = torch.cdist(cand, _unit(known, low, high)).min(dim=1).values
    # inf * 0 would be NaN: without known positions the first pick is the most critical one
    score = torch.where(torch.isinf(nearest), weight * 1e12, nearest * weight)
    return farthest_first(score, lambda i: (cand - cand[i]).norm(dim=1) * weight, k)


class Reachability:
    """A rule on the positions the teacher did and did not reach (issue 11, item 2).

    ``knn``: a child is judged probably unreachable when, among its ``k`` nearest labelled positions
    within ``radius`` (in the workspace box scaled to the unit cube), more than ``threshold`` of them
    were rejected by the teacher. A child with no labelled neighbour that close is asked: nothing is
    known. ``logistic``: a logistic regression on the position's quadratic features. ``shadow``: the
    knn rule, and besides it a child in the shadow of a rejected position is skipped: seen from the
    centroid of the reachable positions, it lies within ``shadow_angle`` degrees of the ray through a
    rejected position and no nearer to the centroid than it (a work space that is star-shaped about
    its reachable centroid, a box cut by a shell, has nothing reachable behind an unreachable target
    on that ray). With ``trust`` > 0 (knn, shadow), once something was rejected, a child farther than
    ``trust`` from every reachable position is flagged too, and with ``margin`` > 0 one whose nearest
    rejected position is nearer than ``margin`` times its nearest reachable one. Every rule uses only what the teacher said: labelled and rejected queries. The rule
    holds no state: it is rebuilt from D, C and the rejected queries every round.
    """

    def __init__(self, k: int = 3, radius: float = 1.0, threshold: float = 0.3, method: str = "knn",
                 l2: float = 1e-3, shadow_angle: float = 20.0, batch: int = 0, trust: float = 0.0,
                 margin: float = 0.0, weight: float = 0.0) -> None:
        for key, value in (("method", method), ("l2", l2), ("k", k), ("radius", radius), ("threshold", threshold),
                           ("shadow_angle", shadow_angle), ("batch", batch), ("trust", trust), ("margin", margin),
                           ("weight", weight)):
            require(f"creation.reachability.{key}", value)  # selfteach.ranges, as validation checks them
        self.method, self.l2 = method, float(l2)
        self.k, self.radius, self.threshold = int(k), float(radius), float(threshold)
        self.shadow_angle = float(shadow_angle)
        self.batch = int(batch)  # > 0: a round asks in sub-batches of this many, the rule refitted between them
        self.trust = float(trust)  # > 0 (knn, shadow): flag children farther than this from every reachable position
        self.weight = float(weight)  # > 0: novelty times P(reachable)^weight of the logistic rule
        self.margin = float(margin)  # > 0 (knn, shadow): flag children nearer a rejected position than margin x a reachable

    def risk(self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor, high: Tensor) -> Tensor:
        """(N,) float64 in [0, 1]: how unreachable each position looks (it is skipped above ``threshold``).

        knn: the share of rejected positions among the near neighbours (0 with none near); logistic:
        P(unreachable); shadow: 1 in a rejected position's shadow, else the knn share.
        """
        n = positions.shape[0]
        if n == 0 or unreachable.shape[0] == 0:
            return torch.zeros(n, dtype=torch.float64)
        if self.method == "logistic":
            if reachable.shape[0] == 0:
                return torch.zeros(n, dtype=torch.float64)
            return self.unreachable_probability(positions, reachable, unreachable, low, high)
        ref = torch.cat([_unit(reachable, low, high), _unit(unreachable, low, high)])
        bad = torch.cat([torch.zeros(reachable.shape[0]), torch.ones(unreachable.shape[0])]).to(torch.float64)
        cand = _unit(positions, low, high)
        dist = torch.cdist(cand, ref)
        k = min(self.k, ref.shape[0])
        near, idx = dist.topk(k, dim=1, largest=False)
        inside = (near <= self.radius).to(torch.float64)
        share = (bad[idx] * inside).sum(dim=1) / inside.sum(dim=1).clamp_min(1.0)
        if self.method == "shadow" and reachable.shape[0]:
            share = torch.where(self.in_shadow(cand, _unit(reachable, low, high), _unit(unreachable, low, high)),
                                torch.ones_like(share), share)
        if self.margin and reachable.shape[0]:
            # Asked only when clearly on the reachable side: its nearest rejected position at least
            # `margin` times as far as its nearest reachable one; the closer the rejected, the riskier.
            d_reach = dist[:, :reachable.shape[0]].min(dim=1).values
            d_rej = dist[:, reachable.shape[0]:].min(dim=1).values
            ratio = self.margin * d_reach / d_rej.clamp_min(1e-12)
            share = torch.where(ratio > 1.0, torch.maximum(share, (self.threshold + 1e-6 + 0.1 * (ratio - 1.0))
                                                          .clamp(max=1.0)), share)
        if self.trust and reachable.shape[0]:
            # Far from every reachable position (once the teacher has rejected something) is unknown
            # ground: flagged, the farther the riskier (keep_at_least asks the nearest first).
            gap = dist[:, :reachable.shape[0]].min(dim=1).values - self.trust
            share = torch.where(gap > 0, torch.maximum(share, (self.threshold + 1e-6 + gap).clamp(max=1.0)), share)
        return share

    def in_shadow(self, cand: Tensor, reachable: Tensor, unreachable: Tensor) -> Tensor:
        """(N,) bool: candidates (unit-cube positions) behind a rejected one as seen from the reachable centroid."""
        centre = reachable.mean(dim=0)
        c, u = cand - centre, unreachable - centre
        cn, un = c.norm(dim=1, keepdim=True), u.norm(dim=1, keepdim=True)
        cos = (c / cn.clamp_min(1e-12)) @ (u / un.clamp_min(1e-12)).t()  # (N, U)
        behind = cn >= un.t() - 1e-9
        return ((cos >= math.cos(math.radians(self.shadow_angle))) & behind & (un.t() > 1e-9)).any(dim=1)

    def probably_unreachable(self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor,
                             high: Tensor) -> Tensor:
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

    @staticmethod
    def _features(unit: Tensor) -> Tensor:
        """1, the coordinates and their products of degree two: a quadric boundary (a shell) is linear in them."""
        x = unit * 2.0 - 1.0
        i, j = torch.triu_indices(x.shape[1], x.shape[1])
        return torch.cat([torch.ones(x.shape[0], 1, dtype=x.dtype), x, x[:, i] * x[:, j]], dim=1)

    def unreachable_probability(self, positions: Tensor, reachable: Tensor, unreachable: Tensor, low: Tensor,
                                high: Tensor) -> Tensor:
        """P(unreachable) of every position by L2-regularised logistic regression on quadratic features,
        fitted (deterministically, Newton's method) to the labelled and rejected positions, classes
        weighted to equal mass."""
        feats = self._features(torch.cat([_unit(reachable, low, high), _unit(unreachable, low, high)]))
        y = torch.cat([torch.zeros(reachable.shape[0]), torch.ones(unreachable.shape[0])]).to(torch.float64)
        w = torch.where(y > 0, 0.5 / unreachable.shape[0], 0.5 / reachable.shape[0]).to(torch.float64)
        beta = torch.zeros(feats.shape[1], dtype=torch.float64)
        reg = self.l2 * torch.eye(feats.shape[1], dtype=torch.float64)
        reg[0, 0] = 0.0  # no penalty on the intercept
        for _ in range(25):
            p = torch.sigmoid(feats @ beta)
            grad = feats.t() @ (w * (p - y)) + reg @ beta
            hess = feats.t() @ (feats * (w * p * (1 - p)).unsqueeze(1)) + reg + 1e-9 * torch.eye(feats.shape[1],
                                                                                                 dtype=torch.float64)
            step = torch.linalg.solve(hess, grad)
            beta = beta - step
            if float(step.abs().max()) < 1e-8:
                break
        return torch.sigmoid(self._features(_unit(positions, low, high)) @ beta)


class Creation:
    """Breeds offspring from D (eq. 11-13, 15): parents by reproductivity, two-point crossover, mutation.

    Offspring are turned into canonical codes (decoded and encoded again, so a thermometer string
    with scattered ones becomes the grid point it decodes to), then those already known (in D, in C,
    or rejected before) and invalid codes are dropped, and the rest go to the teacher in one batch.
    Unreachable targets are remembered so that they are never asked again.
    """

    def __init__(self, task: GridTask, mu: float = 0.05, offspring: int = 20, reproductivity: str = "general",
                 max_rounds: int = 20, categories=None, brood: int = 0, reachability: Reachability | None = None,
                 power: float = 1.0, novelty: bool = True, committee=None, immigrants: int = 0,
                 genes: str = "code") -> None:
        for key, value in (("mu", mu), ("offspring", offspring), ("reproductivity", reproductivity),
                           ("max_rounds", max_rounds), ("brood", brood), ("immigrants", immigrants),
                           ("genes", genes)):
            require(f"creation.{key}", value)  # selfteach.ranges, as validation checks them
        require("creation.committee.power", power)
        if reproductivity == "class_balanced" and categories is None:
            raise ValueError(f"creation.reproductivity 'class_balanced' (eq. 11) needs a task with categories; "
                             f"the task '{getattr(task, 'name', task)}' defines none: use 'general' (eq. 15)")
        self.task = task
        self.mu = float(mu)
        self.offspring = int(offspring)
        self.reproductivity = reproductivity
        self.max_rounds = int(max_rounds)
        self.categories = categories  # callable: Examples -> (N,) long category per example
        self.brood = int(brood)  # > offspring: novelty pre-selection before the teacher (most_novel)
        self.reachability = reachability  # None: every fresh child may be asked
        self.power = float(power)  # with an estimate: most_critical_novel's weight exponent
        self.novelty = bool(novelty)  # with an estimate: False ranks by the estimate alone
        self.immigrants = int(immigrants)  # children per round drawn uniformly in the box, not bred
        self.committee = committee  # a selfteach.committee.Committee: label-free criticality, or None
        # real: genomes are the coded coordinates scaled to [0, 1] (CreationSettings.genes), not input units
        self.genes = genes
        self.last_estimates: Tensor | None = None  # estimated criticality of the last round's labelled children

    def parent_probabilities(self, train: Examples, scores: Tensor) -> Tensor:
        if self.reproductivity == "class_balanced":
            return class_balanced_reproductivity(scores, self.categories(train),
                                                 num_categories=getattr(self.task, "num_categories", None))
        return reproductivity(scores)

    def breed(self, train: Examples, scores: Tensor, generator: torch.Generator, count: int | None = None) -> Tensor:
        """Offspring genomes (count, units), default ``offspring`` of them, from D, parents drawn with probability r_p."""
        count = self.offspring if count is None else int(count)
        probs = self.parent_probabilities(train, scores)
        a, b = sample_parents(probs, (count + 1) // 2, generator)
        code = self.task.input_code
        if self.genes == "real":  # one real gene per coded coordinate, whatever the input code
            parents = self.positions_to_genes(train.positions)
            child_a, child_b = two_point_crossover(parents[a], parents[b], generator)
            children = torch.cat([child_a, child_b])[:count]
            ones = torch.ones(children.shape[1], dtype=children.dtype)
            return breeder_mutation(children, self.mu, torch.zeros_like(ones), ones, generator)
        parents = train.inputs
        # Bit strings breed as bool tensors (a quarter of the memory traffic, mutation a plain xor) and
        # become the inputs' dtype at the end; the draws and so the children are those of the float path.
        # Below a few hundred children the conversions cost more than they save.
        bits = not code.continuous and count >= 256 and bool(((parents == 0) | (parents == 1)).all())
        if bits:
            parents = parents.bool()
        child_a, child_b = two_point_crossover(parents[a], parents[b], generator)
        children = torch.cat([child_a, child_b])[:count]
        if code.continuous:
            low = torch.zeros(code.units, dtype=children.dtype)
            high = torch.ones(code.units, dtype=children.dtype)
            return breeder_mutation(children, self.mu, low, high, generator)
        children = flip_bits(children, self.mu, generator)
        return children.to(train.inputs.dtype) if bits else children

    def random_genomes(self, count: int, generator: torch.Generator) -> Tensor:
        """``count`` random immigrants: the genomes of grid points drawn uniformly (with replacement)."""
        code = self.task.input_code
        levels = code.grid_levels()
        pick = torch.randint(levels.shape[0], (int(count),), generator=generator)
        coordinates = code.level_to_value(levels[pick].to(torch.float64))
        if self.genes == "real":
            return self.positions_to_genes(self.task.positions_of(coordinates))
        return self.task.encode_positions(coordinates.to(self.task.dtype))

    def positions_to_genes(self, positions: Tensor) -> Tensor:
        """Real genes (N, coded axes) in [0, 1] of positions (N, 3): each coded coordinate scaled to the box."""
        axes = self.task.axes
        low, high = self.task.low[axes], self.task.high[axes]
        return ((positions[:, axes].to(torch.float64) - low) / (high - low)).clamp(0.0, 1.0)

    def genes_to_positions(self, genomes: Tensor) -> tuple[Tensor, Tensor]:
        """Positions (N, 3) of genomes (N, genes) and which genomes are valid: input codes, or real genes."""
        if self.genes != "real":
            return self.task.genomes_to_positions(genomes)
        axes = self.task.axes
        low, high = self.task.low[axes], self.task.high[axes]
        coordinates = low + genomes.to(torch.float64).clamp(0.0, 1.0) * (high - low)
        return (self.task.positions_of(coordinates).to(self.task.dtype),
                torch.ones(genomes.shape[0], dtype=torch.bool))

    def round(self, train: Examples, scores: Tensor, known: Tensor, generator: torch.Generator,
              estimate=None, reachable: Tensor | None = None, unreachable: Tensor | None = None
              ) -> tuple[Examples, Tensor, CreationCounts]:
        """One creation round: (new labelled candidates, newly rejected inputs, counts).

        ``estimate`` (inputs -> (N,) estimated criticality, e.g. a committee's) picks the children
        to ask among the brood; ``reachable``/``unreachable`` (input codes of labelled and rejected
        queries) feed the reachability rule when there is one.
        """
        counts = CreationCounts()
        self.last_estimates = None
        genomes = self.breed(train, scores, generator, max(self.offspring, self.brood))
        if self.immigrants:
            genomes = torch.cat([genomes, self.random_genomes(self.immigrants, generator).to(genomes.dtype)])
        counts.bred = genomes.shape[0]
        positions, valid = self.genes_to_positions(genomes)
        counts.invalid = int((~valid).sum())
        positions = positions[valid]
        inputs = self.task.encode_positions(positions)
        fresh = unique_rows(inputs) & ~rows_in(inputs, known)
        counts.duplicates = int((~fresh).sum())
        positions, inputs = positions[fresh], inputs[fresh]
        low, high = self.task.low, self.task.high  # the task's box (a fixed axis included)
        to_positions = lambda x: self.task.genomes_to_positions(x)[0] if x.shape[0] else positions[:0]  # noqa: E731
        rule = self.reachability
        rule_on = rule is not None and unreachable is not None
        reach = to_positions(reachable if reachable is not None else known[:0]) if rule_on else positions[:0]
        rejected_positions = to_positions(unreachable) if rule_on else positions[:0]
        known_positions = to_positions(known)
        estimates = estimate(inputs) if estimate is not None and positions.shape[0] else None
        # One pass asks the whole round at once; with rule.batch, sub-batches of that many, each chosen
        # after the teacher's answers to the last (new rejections shape the rule and the novelty).
        batch = rule.batch if rule_on and rule.batch else 0
        parts, rejected_parts, skipped = [], [], 0
        asked = 0
        while positions.shape[0]:
            take = self.offspring - asked
            if batch:
                take = min(batch, take)
            if take <= 0:
                break
            skip = torch.zeros(positions.shape[0], dtype=torch.bool)
            if rule_on and rejected_positions.shape[0]:
                risk = rule.risk(positions, reach, rejected_positions, low, high)
                skip = rule.keep_at_least(risk, take if (batch or self.brood > self.offspring or estimates is not None)
                                          else 1)
            skipped = int(skip.sum())
            cand_pos, cand_inp = positions[~skip], inputs[~skip]
            cand_est = estimates[~skip] if estimates is not None else None
            label_free = cand_est  # the committee's own estimates (rank correlation), without any weight
            if rule_on and rule.weight and rejected_positions.shape[0] and reach.shape[0] and cand_pos.shape[0]:
                # Novelty weighted by P(reachable)^weight of the logistic rule: far, but not where the
                # teacher's rejections say the work space ends.
                reach_weight = 1.0 - rule.unreachable_probability(cand_pos, reach, rejected_positions, low, high)
                cand_est = reach_weight if cand_est is None else cand_est * reach_weight
                power = rule.weight if estimates is None else self.power
            else:
                power = self.power
            if cand_pos.shape[0] > take and (cand_est is not None or self.brood > self.offspring or batch):
                if cand_est is None:
                    keep = most_novel(cand_pos, known_positions, take, low, high)
                elif self.novelty or estimates is None:
                    keep = most_critical_novel(cand_pos, known_positions, cand_est, take, low, high, power)
                else:
                    keep = torch.sort(cand_est, descending=True, stable=True).indices[:take]
            else:
                keep = torch.arange(cand_pos.shape[0])
            if keep.numel() == 0:
                break
            ask_pos, ask_inp = cand_pos[keep], cand_inp[keep]
            ask_est = label_free[keep] if label_free is not None else None
            examples, reachable_mask = self.task.label(ask_pos)
            counts.queries += ask_pos.shape[0]
            counts.unreachable += int((~reachable_mask).sum())
            counts.labelled += len(examples)
            parts.append(examples)
            rejected_parts.append(ask_inp[~reachable_mask])
            if ask_est is not None:
                self.last_estimates = ask_est[reachable_mask] if self.last_estimates is None else \
                    torch.cat([self.last_estimates, ask_est[reachable_mask]])
            asked += ask_pos.shape[0]
            if not batch:
                break
            # The answers join what the next sub-batch knows; the asked leave the brood.
            reach = torch.cat([reach, ask_pos[reachable_mask].to(reach.dtype)])
            rejected_positions = torch.cat([rejected_positions, ask_pos[~reachable_mask].to(reach.dtype)])
            known_positions = torch.cat([known_positions, ask_pos.to(known_positions.dtype)])
            left = torch.ones(positions.shape[0], dtype=torch.bool)
            left[(~skip).nonzero().flatten()[keep]] = False
            positions, inputs = positions[left], inputs[left]
            estimates = estimates[left] if estimates is not None else None
        counts.skipped = skipped
        if not parts:
            return train.empty(), inputs[:0], counts
        return Examples.cat(parts), torch.cat(rejected_parts), counts
