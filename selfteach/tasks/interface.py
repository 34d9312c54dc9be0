"""What the self-teaching loop needs from a task: the ``Task`` protocol.

A task is an input domain with its code, a teacher that labels a batch and says which inputs it could
not answer, an output code, the metrics that judge a model, optional categories of a labelled example
(eq. 11), and two reference sets (the grid of all possible inputs, and examples off it) on which the
metrics judge it. A task of many coordinates may have no grid (``gridded`` False): its reference
set is then ``space`` too, and G is read on it. The loop (``selfteach.learner``,
``selfteach.search.creation``, ``selfteach.tasks.metrics``) touches a task only through the members below, so this is the checklist for a new one.

:class:`selfteach.tasks.task.GridTask` implements all of them for any teacher on a box of any number
of coordinates; a new task subclasses it and defines ``make_teacher`` (README "Add your own task").
Implementations: :class:`selfteach.tasks.task.IKTask` (any arm given by a URDF: ``task=rvm1``,
``task=planar3``) and :class:`selfteach.tasks.spirals.SpiralsTask` (the two-spirals classifier,
``task=spirals``). ``tests/tasks/test_interface.py`` checks that each provides every member.

Terms: a *genome* is a row of input units as the genetic operators see it (bits or real genes); a
*position* is the teacher's input, a point of D coordinates (an arm's x, y, z; an axis whose box has
low == high is fixed and no input);
the *values* are the teacher's answer (``Examples.values``: joint angles for an arm, the class for a
classifier), coded by ``output_code``; ``decode_angles`` and the teacher's ``angle_low``/``angle_high``
keep the arm's word for them.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import torch
from torch import Tensor

from .codes import VectorCode
from .task import Examples, ExampleSpace

__all__ = ["Task", "Teacher", "missing_members"]


@runtime_checkable
class Teacher(Protocol):
    """The labeller: what the loop and the metrics ask of it.

    An arm's teacher (:class:`~selfteach.tasks.teacher.KinematicTeacher`) also has ``forward(angles)``, the
    positions an answer leads to, which the arm's position error uses.
    """

    joints: list[str]  # names of the labelled output values

    @property
    def angle_low(self) -> Tensor: ...  # (A,) lower bound of each labelled value

    @property
    def angle_high(self) -> Tensor: ...  # (A,) upper bound

    def label(self, positions: Tensor) -> tuple[Tensor, Tensor]:
        """Values (N, A) for positions (N, D) float64, and the (N,) mask of those it could answer."""
        ...


@runtime_checkable
class Task(Protocol):
    """The members of a task that the loop uses, and nothing more."""

    name: str
    dtype: torch.dtype  # of examples' inputs and targets (the network's dtype)
    input_code: VectorCode  # genomes <-> coded coordinates; ``.continuous``: real genes (breeder GA)
    output_code: VectorCode  # answers <-> output units; G asks every decoded value within half a level
    teacher: Teacher
    space: ExampleSpace  # every grid input, which the teacher can answer, and those labelled (G's set)
    offgrid: Examples  # labelled reference inputs off the grid (the off-grid errors)
    gridded: bool  # False: no grid; ``space`` holds the reference set, and G is read on it
    low: Tensor  # (D,) the input box, float64: creation's novelty measure scales by it
    high: Tensor
    axes: list[int]  # the coded axes of the box (low < high): the coordinates the input code covers
    metric_names: tuple[str, ...]  # the keys ``metrics`` returns; "G" and "error" among them
    objective: str  # the metric (of the reference set) a sweep minimises
    has_categories: bool  # True: ``categories`` classes every labelled example (eq. 11)

    @property
    def num_inputs(self) -> int: ...  # input units

    @property
    def num_outputs(self) -> int: ...  # output units

    def label(self, positions: Tensor) -> tuple[Examples, Tensor]:
        """Ask the teacher about positions (N, D): the answered ones as Examples, and the (N,) answered mask."""
        ...

    def genomes_to_positions(self, genomes: Tensor) -> tuple[Tensor, Tensor]:
        """Positions (N, D) of genomes (N, num_inputs), and which genomes are valid codes (N,)."""
        ...

    def encode_positions(self, positions: Tensor) -> Tensor:
        """Input units (N, num_inputs) of positions (N, D): the canonical genome of each."""
        ...

    def positions_of(self, coordinates: Tensor) -> Tensor:
        """Positions (N, D) of coded coordinates (N, len(axes)), a fixed axis at its value (real genes)."""
        ...

    def inside(self, positions: Tensor) -> Tensor:
        """(N,) bool: which positions (N, D) lie in the task's stated input domain (the box, or a part of it
        the task names, as pose6's ball of rotation vectors). Creation and the box pools draw only there."""
        ...

    def decode_angles(self, outputs: Tensor) -> Tensor:
        """Answers (N, A) read from output units (N, num_outputs)."""
        ...

    def grid_positions(self) -> Tensor:
        """Positions (G, D) of every grid input, in the order of ``space.levels`` (without a grid: the reference set's)."""
        ...

    def metrics(self, outputs: Tensor, examples: Examples) -> dict[str, float]:
        """The ``metric_names`` of a model's outputs (N, num_outputs) on labelled examples."""
        ...

    def categories(self, examples: Examples) -> Tensor:
        """(N,) integer class of each labelled example; called only when ``has_categories``."""
        ...


def missing_members(task: object) -> list[str]:
    """The members of :class:`Task` (and of its teacher, :class:`Teacher`) that ``task`` lacks."""

    def lacking(obj: object, proto: type) -> list[str]:
        names = set(getattr(proto, "__annotations__", {})) | {
            n for n in vars(proto) if not n.startswith("_") and n not in ("missing_members",)
        }
        return sorted(n for n in names if not hasattr(obj, n))

    out = lacking(task, Task)
    if hasattr(task, "teacher"):
        out += [f"teacher.{n}" for n in lacking(task.teacher, Teacher)]
    return out
