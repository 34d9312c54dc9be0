"""Creation: breeding new candidate inputs from the training set and having the teacher label them."""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor

from .genetics import (breeder_mutation, class_balanced_reproductivity, flip_bits, reproductivity, rows_in,
                       sample_parents, two_point_crossover, unique_rows)
from .selection import farthest_first
from .task import Examples, IKTask

__all__ = ["Creation", "CreationCounts", "SCHEDULES", "REPRODUCTIVITIES", "most_novel"]

SCHEDULES = ("when_needed", "every_step")
REPRODUCTIVITIES = ("general", "class_balanced")


@dataclass
class CreationCounts:
    """What creation rounds made and threw away."""

    bred: int = 0  # offspring produced by crossover and mutation
    invalid: int = 0  # bit strings that decode to no valid input
    duplicates: int = 0  # already in D, in C, already rejected, or twice in one brood
    queries: int = 0  # offspring sent to the teacher
    unreachable: int = 0  # queried, but the teacher could not reach or solve them
    labelled: int = 0  # queried and labelled: they joined C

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


class Creation:
    """Breeds offspring from D (eq. 11-13, 15): parents by reproductivity, two-point crossover, mutation.

    Offspring are turned into canonical codes (decoded and encoded again, so a thermometer string
    with scattered ones becomes the grid point it decodes to), then those already known (in D, in C,
    or rejected before) and invalid codes are dropped, and the rest go to the teacher in one batch.
    Unreachable targets are remembered so that they are never asked again.
    """

    def __init__(self, task: IKTask, mu: float = 0.05, offspring: int = 20, reproductivity: str = "general",
                 max_rounds: int = 20, categories=None, brood: int = 0) -> None:
        if not 0.0 <= mu <= 1.0:
            raise ValueError(f"creation.mu (μ) must be in [0, 1], got {mu}")
        if offspring < 2:
            raise ValueError(f"creation.offspring must be >= 2 (crossover breeds pairs), got {offspring}")
        if reproductivity not in REPRODUCTIVITIES:
            raise ValueError(f"creation.reproductivity must be one of {REPRODUCTIVITIES}, got '{reproductivity}'")
        if reproductivity == "class_balanced" and categories is None:
            raise ValueError("creation.reproductivity 'class_balanced' (eq. 11) needs a task with categories; "
                             "the IK task defines none: use 'general' (eq. 15)")
        if max_rounds < 1:
            raise ValueError(f"creation.max_rounds must be >= 1, got {max_rounds}")
        self.task = task
        self.mu = float(mu)
        self.offspring = int(offspring)
        self.reproductivity = reproductivity
        self.max_rounds = int(max_rounds)
        self.categories = categories  # callable: Examples -> (N,) long category per example
        if brood < 0:
            raise ValueError(f"creation.brood must be >= 0 (0: query every child), got {brood}")
        self.brood = int(brood)  # > offspring: novelty pre-selection before the teacher (most_novel)

    def parent_probabilities(self, train: Examples, scores: Tensor) -> Tensor:
        if self.reproductivity == "class_balanced":
            return class_balanced_reproductivity(scores, self.categories(train))
        return reproductivity(scores)

    def breed(self, train: Examples, scores: Tensor, generator: torch.Generator, count: int | None = None) -> Tensor:
        """Offspring genomes (count, units), default ``offspring`` of them, from D, parents drawn with probability r_p."""
        count = self.offspring if count is None else int(count)
        probs = self.parent_probabilities(train, scores)
        a, b = sample_parents(probs, (count + 1) // 2, generator)
        code = self.task.input_code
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

    def round(self, train: Examples, scores: Tensor, known: Tensor, generator: torch.Generator
              ) -> tuple[Examples, Tensor, CreationCounts]:
        """One creation round: (new labelled candidates, newly rejected inputs, counts)."""
        counts = CreationCounts()
        genomes = self.breed(train, scores, generator, max(self.offspring, self.brood))
        counts.bred = genomes.shape[0]
        positions, valid = self.task.genomes_to_positions(genomes)
        counts.invalid = int((~valid).sum())
        positions = positions[valid]
        inputs = self.task.encode_positions(positions)
        fresh = unique_rows(inputs) & ~rows_in(inputs, known)
        counts.duplicates = int((~fresh).sum())
        positions, inputs = positions[fresh], inputs[fresh]
        if self.brood > self.offspring and positions.shape[0] > self.offspring:
            known_positions = self.task.genomes_to_positions(known)[0] if known.shape[0] else positions[:0]
            keep = most_novel(positions, known_positions, self.offspring, self.task.low, self.task.high)
            positions, inputs = positions[keep], inputs[keep]
        counts.queries = positions.shape[0]
        if counts.queries == 0:
            return train.empty(), inputs, counts
        examples, reachable = self.task.label(positions)
        counts.unreachable = int((~reachable).sum())
        counts.labelled = len(examples)
        return examples, inputs[~reachable], counts
