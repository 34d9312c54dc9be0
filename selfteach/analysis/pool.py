"""The grid a pool-based reference picks from, what it has labelled and asked in vain, and its hard budgets.

The reference loop's pool (:mod:`selfteach.analysis.loop`, which runs the scikit-activeml peers and the
Gaussian processes): the reachable grid (an oracle's pool) or the box's whole grid, where an unreachable
pick costs a query and brings no label. A task without a grid (``task.grid: false``) cannot list its box:
its pool is ``samples`` random points of the box drawn from the run's generator, the box's asked only
when picked, the oracle's asked as they are drawn (free) until ``samples`` of them are answered.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch
import yaml

from ..run.files import write_run_files
from ..tasks.task import Examples, GridTask, redraw_outside

__all__ = ["Pool"]


class Pool:
    """The pool's rows (``positions``, ``targets`` with NaN where the teacher has no answer), the rows
    ``labelled`` and ``wasted`` so far, and the order and generation in which the labelled ones came."""

    def __init__(
        self, task: GridTask, box: bool, seed_examples: int, rng: np.random.RandomState, samples: int = 1000
    ) -> None:
        self.task = task
        self.values: np.ndarray | None = None  # without a grid: the teacher's answers (angles), NaN where none yet
        if not getattr(task, "gridded", True):
            self._sample_the_box(box, seed_examples, rng, samples)
            return
        grid = task.space.examples
        targets = grid.targets.to(torch.float64).numpy()
        self.positions, self.answered = grid.positions.to(torch.float64), np.ones(len(grid), dtype=bool)
        if box:  # every grid point; the unreachable ones have no label to give
            self.positions, self.answered = task.grid_positions(), task.space.reachable.numpy()
            full = np.full((len(self.answered), targets.shape[1]), np.nan)
            full[self.answered] = targets  # space.examples: the reachable points in grid order
            targets = full
        self.targets = targets
        n = len(self.answered)
        self.labelled = np.zeros(n, dtype=bool)
        seeds = np.flatnonzero(self.answered)  # the seed examples are handed over labelled, as for our methods
        self.labelled[seeds[rng.choice(len(seeds), size=min(seed_examples, len(seeds)), replace=False)]] = True
        self.wasted = np.zeros(n, dtype=bool)  # asked, and the teacher could not answer
        self.order: list[int] = np.flatnonzero(self.labelled).tolist()
        self.generation = [0] * len(self.order)

    def _sample_the_box(self, box: bool, seed_examples: int, rng: np.random.RandomState, samples: int) -> None:
        """The pool of a box that cannot be listed: the seed examples of the reference set (handed over
        labelled, as our methods' are), then ``samples`` random points of the box (the oracle's: answered ones)."""
        reference = self.task.space.examples
        pick = rng.choice(len(reference), size=min(seed_examples, len(reference)), replace=False)
        seeds = reference.take(torch.from_numpy(pick))
        if box:
            drawn, answers = self._random_positions(samples, rng), None
        else:  # the oracle is told what the arm reaches: it asks as it draws, free, and keeps the answered
            parts, answered = [], 0
            while answered < samples:
                got, _ = self.task.label(self._random_positions(samples, rng))
                if not len(got):
                    break  # a draw with nothing answered: the pool is what was found
                parts.append(got)
                answered += len(got)
            samples = min(samples, answered)
            answers = Examples.cat([seeds.empty(), *parts]).take(torch.arange(samples))
            drawn = answers.positions
        first, n = len(seeds), len(seeds) + samples
        self.positions = torch.cat([seeds.positions.to(torch.float64), drawn.to(torch.float64)])
        self.targets = np.full((n, seeds.targets.shape[1]), np.nan)
        self.values = np.full((n, seeds.values.shape[1]), np.nan)
        known = seeds if answers is None else Examples.cat([seeds, answers])
        self.targets[: len(known)] = known.targets.double().numpy()
        self.values[: len(known)] = known.values.double().numpy()
        self.answered = np.zeros(n, dtype=bool)
        self.answered[: len(known)] = True
        self.asked = self.answered.copy()  # the box's samples are asked when picked
        self.labelled = np.zeros(n, dtype=bool)
        self.labelled[:first] = True
        self.wasted = np.zeros(n, dtype=bool)
        self.order = list(range(first))
        self.generation = [0] * first

    def _random_positions(self, count: int, rng: np.random.RandomState) -> torch.Tensor:
        """Positions (count, D) drawn uniformly in the box's coded coordinates."""
        low, high = self.task.low[self.task.axes].numpy(), self.task.high[self.task.axes].numpy()

        def draw(n: int) -> torch.Tensor:
            return self.task.positions_of(torch.from_numpy(low + rng.random_sample((n, len(low))) * (high - low)))

        return redraw_outside(self.task, draw(count), draw)

    @property
    def count(self) -> int:
        return int(self.labelled.sum())

    @property
    def queries(self) -> int:
        return int(self.labelled.sum() + self.wasted.sum())

    def open_rows(self) -> np.ndarray:
        """The rows a strategy may pick from or learn on: all but those asked in vain."""
        return np.flatnonzero(~self.wasted)

    def budget(self, max_labels: int, max_queries: int) -> tuple[int, int, str | None]:
        """(queries the budgets have left, rows not yet asked, the stop reason or None): budgets are hard."""
        count, queries = self.count, self.queries
        left = min(max_labels - count, max_queries - queries)
        unasked = len(self.open_rows()) - count
        if left > 0 and unasked > 0:
            return left, unasked, None
        reason = "max_labels" if count >= max_labels else "max_queries" if queries >= max_queries else "exhausted"
        return max(left, 0), unasked, reason

    def add(self, picks: np.ndarray, step: int) -> None:
        """The teacher's answers to ``picks`` (pool rows): the answered are labelled, the others wasted."""
        if self.values is not None:  # without a grid: the samples not yet asked are asked now
            ask = picks[~self.asked[picks]]
            if len(ask):
                got, reached = self.task.label(self.positions[ask])
                rows = ask[reached.numpy()]
                self.targets[rows], self.values[rows] = got.targets.double().numpy(), got.values.double().numpy()
                self.answered[rows] = True
                self.asked[ask] = True
        answered = self.answered[picks]
        self.labelled[picks[answered]] = True
        self.wasted[picks[~answered]] = True
        self.order += picks[answered].tolist()
        self.generation += [step] * int(answered.sum())

    def labelled_grid_rows(self) -> torch.Tensor:
        """The labelled rows, in the order they came, as rows of the reachable grid (``space.examples``)."""
        return torch.from_numpy(np.cumsum(self.answered) - 1)[torch.tensor(self.order, dtype=torch.long)]

    def write_run_files(self, run_dir: str | Path, summary: dict, grid: Examples, history: list, config: dict) -> None:
        """The run's files (:func:`selfteach.run.files.write_run_files`), its training set the labelled rows of
        ``grid`` (the reachable grid) in the order they came; ``config`` (plain data) as config.yaml."""
        if self.values is None:
            picked = self.labelled_grid_rows()
            positions, angles = grid.positions[picked].tolist(), grid.values[picked].tolist()
        else:  # without a grid: the pool's own rows
            order = np.asarray(self.order, dtype=int)
            positions, angles = self.positions[order].tolist(), self.values[order].tolist()
        write_run_files(
            run_dir,
            summary,
            train_positions=positions,
            train_generation=self.generation,
            train_angles=angles,
            metrics=history,
            config=yaml.safe_dump(json.loads(json.dumps(config)), sort_keys=False),
        )
