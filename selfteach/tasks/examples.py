"""Labelled examples: a batch of them (``Examples``) and a task's grid of every possible input (``ExampleSpace``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import torch
from torch import Tensor

__all__ = ["Examples", "ExampleSpace", "EXAMPLE_FIELDS"]

EXAMPLE_FIELDS = ("positions", "values", "inputs", "targets")


@dataclass
class Examples:
    """A batch of labelled examples: the teacher's inputs (positions) and answers (values), and their unit codes.

    ``values`` are the teacher's answers in the task's own terms: an arm's joint angles (radians; also
    readable as ``angles``), a classifier's class.
    """

    positions: Tensor  # (N, 3): the teacher's inputs (an arm's flange targets, metres)
    values: Tensor  # (N, A): the teacher's answers (an arm's joint angles, radians; the spirals' class)
    inputs: Tensor  # (N, input units)
    targets: Tensor  # (N, output units): the values in the output code

    @property
    def angles(self) -> Tensor:
        """The values under the arm's name for them (joint angles)."""
        return self.values

    def __len__(self) -> int:
        return self.positions.shape[0]

    def take(self, index: Tensor) -> Examples:
        return Examples(self.positions[index], self.values[index], self.inputs[index], self.targets[index])

    def empty(self) -> Examples:
        """No examples, with this batch's dtypes and widths."""
        return self.take(torch.zeros(0, dtype=torch.long))

    @staticmethod
    def cat(parts: list[Examples]) -> Examples:
        """One batch of the given batches, in order."""
        return Examples(*(torch.cat([getattr(p, f) for p in parts]) for f in EXAMPLE_FIELDS))

    def as_dict(self) -> dict[str, Tensor]:
        return {f: getattr(self, f) for f in EXAMPLE_FIELDS}

    @staticmethod
    def from_dict(data: Mapping[str, Tensor]) -> Examples:
        """The batch :meth:`as_dict` gave; also from a checkpoint written before ``values`` was called ``angles``."""
        data = dict(data)
        if "values" not in data and "angles" in data:
            data["values"] = data.pop("angles")
        return Examples(**data)


@dataclass
class ExampleSpace:
    """Every possible input of the task's grid with the teacher's labels (the paper's "all possible examples")."""

    levels: Tensor  # (G, coded axes) integer grid levels of every grid point
    reachable: Tensor  # (G,) bool
    examples: Examples  # the reachable grid points, labelled

    @property
    def num_points(self) -> int:
        return self.levels.shape[0]

    @property
    def num_reachable(self) -> int:
        return len(self.examples)
