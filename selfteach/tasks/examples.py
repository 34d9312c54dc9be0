"""Labelled examples: a batch of them (``Examples``) and a task's grid of every possible input (``ExampleSpace``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import torch
from torch import Tensor

__all__ = ["Examples", "ExampleSpace", "EXAMPLE_FIELDS"]

EXAMPLE_FIELDS = ("positions", "values", "inputs", "targets", "generation", "weight")


@dataclass(init=False)
class Examples:
    """A batch of labelled examples: the teacher's inputs (positions) and answers (values), their unit codes,
    and the selection step each example was made or chosen in.

    ``values`` are the teacher's answers in the task's own terms: an arm's joint angles (radians; also
    readable as ``angles``), a classifier's class. ``generation`` is the step s an example joined the
    learner's sets (METHOD.md §2): 0 for the seed examples, a pool and the grid, s for a child bred in
    step s (in C) or a candidate selected into D in step s; the run's figures and training_set.json
    read it from D. ``weight`` is the example's weight in adaptation where its lesson source weighs its
    lessons (goal babbling's w_dir · w_eff, :mod:`selfteach.search.lessons`); 1 otherwise.
    """

    positions: Tensor  # (N, D): the teacher's inputs (an arm's flange targets, metres)
    values: Tensor  # (N, A): the teacher's answers (an arm's joint angles, radians; the spirals' class)
    inputs: Tensor  # (N, input units)
    targets: Tensor  # (N, output units): the values in the output code
    generation: Tensor  # (N,) long; not given: every example of generation 0
    weight: Tensor  # (N,) float64; not given: every example weighs 1

    def __init__(
        self,
        positions: Tensor,
        values: Tensor,
        inputs: Tensor,
        targets: Tensor,
        generation: Tensor | None = None,
        weight: Tensor | None = None,
    ) -> None:
        self.positions, self.values, self.inputs, self.targets = positions, values, inputs, targets
        n = positions.shape[0]
        self.generation = torch.zeros(n, dtype=torch.long) if generation is None else generation
        self.weight = torch.ones(n, dtype=torch.float64) if weight is None else weight

    @property
    def angles(self) -> Tensor:
        """The values under the arm's name for them (joint angles)."""
        return self.values

    def __len__(self) -> int:
        return self.positions.shape[0]

    def take(self, index: Tensor) -> Examples:
        return Examples(*(getattr(self, f)[index] for f in EXAMPLE_FIELDS))

    def empty(self) -> Examples:
        """No examples, with this batch's dtypes and widths."""
        return self.take(torch.zeros(0, dtype=torch.long))

    def of_generation(self, step: int) -> Examples:
        """These examples, all of generation ``step`` (made or chosen in that selection step)."""
        return Examples(
            self.positions,
            self.values,
            self.inputs,
            self.targets,
            torch.full((len(self),), int(step), dtype=torch.long),
            self.weight,
        )

    def weighted(self, weight: Tensor) -> Examples:
        """These examples with weights ``weight`` (N,)."""
        return Examples(
            self.positions, self.values, self.inputs, self.targets, self.generation, weight.to(torch.float64)
        )

    @staticmethod
    def cat(parts: list[Examples]) -> Examples:
        """One batch of the given batches, in order."""
        return Examples(*(torch.cat([getattr(p, f) for p in parts]) for f in EXAMPLE_FIELDS))

    def as_dict(self) -> dict[str, Tensor]:
        return {f: getattr(self, f) for f in EXAMPLE_FIELDS}

    @staticmethod
    def from_dict(data: Mapping[str, Tensor]) -> Examples:
        """The batch :meth:`as_dict` gave; ValueError unless it holds exactly ``EXAMPLE_FIELDS`` (a batch saved
        before examples carried weights, without ``weight``, weighs 1 each)."""
        if set(data) - {"weight"} != set(EXAMPLE_FIELDS) - {"weight"} or not set(data) <= set(EXAMPLE_FIELDS):
            raise ValueError(f"Examples are {', '.join(EXAMPLE_FIELDS)}; got {', '.join(sorted(data))}")
        return Examples(**data)


@dataclass
class ExampleSpace:
    """Every possible input of the task's grid with the teacher's labels (the paper's "all possible examples").

    A task without a grid (``GridTask(grid=False)``) has its reference set here: ``levels`` None,
    every point answered."""

    levels: Tensor | None  # (G, coded axes) integer grid levels of every grid point; None: no grid
    reachable: Tensor  # (G,) bool
    examples: Examples  # the reachable grid points, labelled

    @property
    def num_points(self) -> int:
        return self.reachable.shape[0]

    @property
    def num_reachable(self) -> int:
        return len(self.examples)
