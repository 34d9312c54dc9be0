"""Where a run's candidates come from: the candidate sources, each one class behind one protocol.

The loop (``selfteach.learner``) keeps D and C (:class:`Sets`) and the order of a step; a candidate source
says how D begins, how C is filled before a selection, and what a pick costs:

- :class:`Breeding`: the paper's genetic creation (eq. 11-15, ``creation.source: genetic``): children bred
  from D, asked of the lesson source, join C labelled.
- :class:`GridPool`: selection from a fixed pool, the task's grid (``creation.source: pool``): the
  reachable grid points (``creation.pool: reachable``), or every grid point (``box``: an unreachable one,
  picked, is a wasted query). A pick costs a query; with eq. 10 the whole grid is labelled up front.
- :class:`BoxSamples`: the pool of a task without a grid: random points of its domain, ``pool_samples`` at a
  time; the box's join unasked (a pick asks the teacher), the oracle's (``reachable``) asked free.
- :class:`Passive`: conventional training on every reachable grid example at once (``method: passive``):
  D is fixed, nothing is created or selected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import torch
from torch import Tensor

from ..tasks.examples import Examples
from ..tasks.interface import Task
from ..tasks.metrics import spearman
from .counts import CreationCounts
from .creation import Creation
from .estimate import committee_estimate
from .genetics import rows_in
from .lessons import LessonSource
from .selection import criticality

__all__ = ["Sets", "Step", "CandidateSource", "Breeding", "GridPool", "BoxSamples", "Passive", "unlabelled"]


@dataclass
class Sets:
    """The learner's sets: D (``training``), C (``candidates``), the inputs the teacher could not answer
    (``rejected``) and what was asked so far (``counts``)."""

    training: Examples
    candidates: Examples
    rejected: Tensor
    counts: CreationCounts


class Spending(Protocol):
    """What a candidate source asks of the run's budget (``selfteach.loop.budget.Budget``)."""

    def spent(self, counts: CreationCounts) -> str | None: ...

    def left(self, counts: CreationCounts) -> int: ...


@dataclass
class Step:
    """What a candidate source reads of the step it fills C in: the net as the loop sees it, the run's
    generator, the step's number, λ, the picks the coming selection makes, and the run's budget."""

    model: Any
    generator: torch.Generator
    step: int
    lam: int
    count: int
    budget: Spending


class CandidateSource(Protocol):
    """One way of proposing candidates (module docstring); the loop never asks which one it holds.

    ``selects``: D grows by selection (False: a fixed D, nothing created, the net trained as it is);
    ``labelled``: C's candidates are labelled when they join it (the final fit may move them into D);
    ``pays_when_picked``: a pick costs a query (C's candidates were not counted when they joined);
    ``up_front``: what of it labels the whole grid before the first step (None: nothing).
    """

    @property
    def name(self) -> str: ...

    @property
    def selects(self) -> bool: ...

    @property
    def labelled(self) -> bool: ...

    @property
    def pays_when_picked(self) -> bool: ...

    @property
    def up_front(self) -> str | None: ...

    def start(self, seed_examples: int, generator: torch.Generator) -> Sets: ...

    def picks(self, lam: int, left: int) -> int:
        """How many candidates the coming selection takes: λ, or (a pick costs a query) no more than ``left``."""
        ...

    def fill(self, sets: Sets, step: Step) -> float: ...

    def picked(self, sets: Sets, chosen: Tensor) -> Examples: ...


def unlabelled(task: Task, positions: Tensor) -> Examples:
    """Positions (N, D) as Examples with NaN values and targets: candidates the teacher has not answered."""
    like = task.space.examples
    positions = positions.to(like.positions.dtype)
    n = positions.shape[0]
    return Examples(
        positions,
        torch.full((n, like.values.shape[1]), math.nan, dtype=like.values.dtype),
        task.encode_positions(positions).to(like.inputs.dtype),
        torch.full((n, like.targets.shape[1]), math.nan, dtype=like.targets.dtype),
    )


def _count_the_grid_asked(task: Task, counts: CreationCounts) -> None:
    """Every grid point is asked; only the reachable ones come back labelled (as in creation)."""
    space = task.space
    counts.queries = space.num_points
    counts.labelled = space.num_reachable
    counts.unreachable = space.num_points - space.num_reachable


class Breeding:
    """The paper's creation (eq. 11-15): a creation phase breeds until C holds λ candidates (or, with
    ``creation.schedule: every_step``, at least one round every step), each child answered by the lesson source."""

    name = "genetic"
    selects = True
    labelled = True
    pays_when_picked = False
    up_front = None

    def __init__(self, task: Task, creation: Creation, lessons: LessonSource, every_step: bool = False) -> None:
        self.task, self.creation, self.lessons, self.every_step = task, creation, lessons, every_step

    def picks(self, lam: int, left: int) -> int:
        return lam  # C's children were asked (and counted) when they were bred

    def start(self, seed_examples: int, generator: torch.Generator) -> Sets:
        counts = CreationCounts()
        training = self.lessons.seed(seed_examples, counts, generator)
        return Sets(training, training.empty(), self.task.space.examples.inputs[:0], counts)

    def fill(self, sets: Sets, step: Step) -> float:
        """Breed until C holds at least λ candidates, or nothing new can be made. Returns how well the committee's
        label-free estimate ranked the children labelled in this phase against their criticality (eq. 10):
        Spearman's rho, NaN without a committee or children."""
        creation, train = self.creation, sets.training
        # Neither w nor D changes during creation: the parents' criticality and the estimator are made once.
        scores = criticality(step.model, train.inputs, train.targets)
        budget = step.budget
        may_fit = budget.spent(sets.counts) is None
        estimate = committee_estimate(creation.committee, step.model, train, step.generator, may_fit)
        estimated, true = [], []
        rounds = 0
        while (len(sets.candidates) < step.lam or (self.every_step and rounds == 0)) and rounds < creation.max_rounds:
            if budget.spent(sets.counts) is not None:
                break
            made = creation.round(
                train,
                scores,
                torch.cat([train.inputs, sets.candidates.inputs, sets.rejected]),
                step.generator,
                estimate=estimate,
                reachable=torch.cat([train.inputs, sets.candidates.inputs]),
                unreachable=sets.rejected,
                limit=budget.left(sets.counts),
                model=step.model,
            )
            if made.estimates is not None and len(made.examples):
                estimated.append(made.estimates)
                true.append(criticality(step.model, made.examples.inputs, made.examples.targets))
            sets.counts.add(made.counts)
            sets.candidates = Examples.cat([sets.candidates, made.examples.of_generation(step.step)])
            sets.rejected = torch.cat([sets.rejected, made.rejected])
            rounds += 1
        return spearman(torch.cat(estimated), torch.cat(true)) if estimated else math.nan

    def picked(self, sets: Sets, chosen: Tensor) -> Examples:
        return sets.candidates.take(chosen)


class _Pool:
    """What the pools share: a pick costs a query (unless eq. 10 labelled the pool up front), and a pick the
    teacher cannot answer (NaN: off the box pool's reach) is a wasted query, rejected."""

    selects = True
    labelled = False

    def __init__(self, task: Task, lessons: LessonSource, kind: str, needs_labels: bool) -> None:
        self.task, self.lessons, self.kind = task, lessons, kind
        self.pays_when_picked = not needs_labels

    def picks(self, lam: int, left: int) -> int:
        return min(lam, left) if self.pays_when_picked else lam

    def answer(self, sets: Sets, chosen: Tensor) -> tuple[Examples | None, Tensor]:
        """The teacher's answers to the picks (None: they are C's own rows) and the (len(chosen),) answered mask."""
        return None, torch.isfinite(sets.candidates.targets[chosen]).all(dim=1)

    def picked(self, sets: Sets, chosen: Tensor) -> Examples:
        if not self.pays_when_picked:
            return sets.candidates.take(chosen)
        asked, answered = self.answer(sets, chosen)
        counts = sets.counts
        counts.queries += len(chosen)
        counts.labelled += int(answered.sum())
        counts.unreachable += int((~answered).sum())
        rejected = sets.candidates.inputs[chosen[~answered]].to(sets.rejected.dtype)
        sets.rejected = torch.cat([sets.rejected, rejected])
        return sets.candidates.take(chosen[answered]) if asked is None else asked


class GridPool(_Pool):
    """Selection from the task's grid: C is every grid example not in D's seed (``reachable``: the reachable
    ones, labelled; ``box``: the unreachable ones too, unlabelled). With eq. 10 (``needs_labels``) every grid
    point is asked before the first step."""

    name = "pool"

    @property
    def up_front(self) -> str | None:
        return None if self.pays_when_picked else "selection by eq. 10 from the pool"

    def start(self, seed_examples: int, generator: torch.Generator) -> Sets:
        counts = CreationCounts()
        space = self.task.space.examples
        training = self.lessons.seed(seed_examples, counts, generator)
        rest = (~rows_in(space.inputs, training.inputs)).nonzero().flatten()  # the grid in its order, less D
        candidates = space.take(rest)
        if not self.pays_when_picked:  # eq. 10 needs every candidate's label before selection
            _count_the_grid_asked(self.task, counts)
        elif self.kind == "box":  # the unreachable grid points join the pool unlabelled (NaN): a pick costs a query
            unreachable = unlabelled(self.task, self.task.grid_positions()[~self.task.space.reachable])
            candidates = Examples.cat([candidates, unreachable])
        return Sets(training, candidates, space.inputs[:0], counts)

    def fill(self, sets: Sets, step: Step) -> float:
        return math.nan  # a fixed pool


class BoxSamples(_Pool):
    """The pool of a task without a grid: while C holds fewer than a selection's picks, ``samples`` more random
    points of the task's domain (drawn by ``draw``, from the run's generator). The box's join unasked (NaN: a
    query when picked); the oracle's (``reachable``) are asked now, free, and only the answered ones join (it
    knows what the arm can reach); a draw the teacher answers none of ends the top-up."""

    name = "pool"
    up_front = None

    def __init__(self, task: Task, lessons: LessonSource, kind: str, samples: int, draw) -> None:
        super().__init__(task, lessons, kind, needs_labels=False)
        self.samples, self.draw = int(samples), draw

    def start(self, seed_examples: int, generator: torch.Generator) -> Sets:
        counts = CreationCounts()
        space = self.task.space.examples
        training = self.lessons.seed(seed_examples, counts, generator)
        sets = Sets(training, space.empty(), space.inputs[:0], counts)
        self._top_up(sets, 0, generator)
        return sets

    def _top_up(self, sets: Sets, count: int, generator: torch.Generator) -> None:
        while len(sets.candidates) < max(1, count):
            positions = self.draw(self.samples, generator)
            drawn = unlabelled(self.task, positions) if self.kind == "box" else self.task.label(positions)[0]
            if not len(drawn):
                break  # nothing of the box answered: the run ends exhausted, not in an endless draw
            sets.candidates = Examples.cat([sets.candidates, drawn])

    def fill(self, sets: Sets, step: Step) -> float:
        if step.count:
            self._top_up(sets, step.count, step.generator)
        return math.nan

    def answer(self, sets: Sets, chosen: Tensor) -> tuple[Examples | None, Tensor]:
        if self.kind == "box":  # asked only now
            return self.task.label(sets.candidates.positions[chosen])
        return super().answer(sets, chosen)


class Passive:
    """Conventional training (``method: passive``): D is every reachable grid example, labelled up front."""

    name = "passive"
    selects = False
    labelled = False
    pays_when_picked = False
    up_front = "passive training"

    def __init__(self, task: Task) -> None:
        self.task = task

    def picks(self, lam: int, left: int) -> int:
        return 0  # D is fixed

    def start(self, seed_examples: int, generator: torch.Generator) -> Sets:
        counts = CreationCounts()
        space = self.task.space.examples
        _count_the_grid_asked(self.task, counts)
        return Sets(space, space.empty(), space.inputs[:0], counts)

    def fill(self, sets: Sets, step: Step) -> float:
        return math.nan

    def picked(self, sets: Sets, chosen: Tensor) -> Examples:
        return sets.candidates.take(chosen)
