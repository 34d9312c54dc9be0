"""The reference active-learning loop: fit, score, record, budget, pick, until a hard budget stops it.

The comparison's references that are not our learner (scikit-activeml's strategies with scikit-learn's
MLP, :mod:`selfteach.analysis.peers`; the Gaussian processes, :mod:`selfteach.analysis.gp`) are each a
:class:`Reference`: how it fits the labelled rows and how it picks the next batch. :func:`run_reference`
runs one the same way for all of them: ``seed_examples`` grid points handed over labelled, then, every
step, fit the labelled rows, score the fit on the task's grid and off-grid targets through the teacher's
forward kinematics (:func:`selfteach.tasks.metrics.evaluate`, as our runs are scored), write the step's
record, stop when a budget is spent, else ask the teacher for the reference's next batch. The run
directory (``config.yaml``, ``metrics.jsonl``, ``summary.json``) is one the comparison's report reads.

Optional: ``pip install -e '.[peers]'`` (scikit-activeml, which brings scikit-learn and scipy);
:func:`require_peers` says so where they are missing.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import torch

from ..learner import run_summary
from ..tasks.metrics import evaluate
from ..tasks.task import Examples, GridTask
from .pool import Pool

__all__ = [
    "INSTALL_HINT",
    "require_peers",
    "box_inputs",
    "Predictor",
    "score",
    "LoopSettings",
    "Reference",
    "run_reference",
]

INSTALL_HINT = "pip install -e '.[peers]'"


def require_peers(*modules: str) -> list:
    """The optional ``modules`` imported (default scikit-activeml and scikit-learn), or an ImportError that says
    how to install them."""
    modules = modules or ("skactiveml", "sklearn")
    try:
        return [importlib.import_module(m) for m in modules]
    except ImportError as err:  # pragma: no cover - exercised where the extra is absent
        raise ImportError(f"the comparison's references need {' and '.join(modules)}: {INSTALL_HINT} ({err})") from err


def box_inputs(task: GridTask, positions: torch.Tensor, centred: bool = False) -> np.ndarray:
    """The coded coordinates of positions (N, D) scaled to the box: in [0, 1], or with ``centred`` in [-1, 1]
    (the nets' centred coordinates, ``network.input_scaling=centred``)."""
    low, high = task.low[task.axes], task.high[task.axes]
    unit = ((task.coordinates(positions.to(torch.float64)) - low) / (high - low)).numpy()
    return 2.0 * unit - 1.0 if centred else unit


class Predictor:
    """A fitted regressor (``predict(X)`` on numpy rows) as the torch callable metrics.evaluate calls."""

    def __init__(self, model) -> None:
        self.model = model

    def __call__(self, inputs: torch.Tensor) -> torch.Tensor:
        out = np.asarray(self.model.predict(inputs.numpy()), dtype=np.float64)
        return torch.from_numpy(out.reshape(inputs.shape[0], -1))


def score(model, task: GridTask, sets: Sequence[tuple[str, Examples, np.ndarray]]) -> dict:
    """The task's metrics of a fitted ``model`` on each ``(prefix, examples, inputs)``, keys prefixed: the
    examples' inputs replaced by the reference's own (``inputs``, the scaled positions)."""
    net = Predictor(model)
    record = {}
    for prefix, examples, inputs in sets:
        scaled = dataclasses.replace(
            examples, inputs=torch.from_numpy(inputs), targets=examples.targets.to(torch.float64)
        )
        for k, v in evaluate(net, scaled, task).items():
            record[prefix + k] = v
    return record


class LoopSettings(Protocol):
    """The settings every reference has (its budget): the loop reads only these."""

    seed: int
    seed_examples: int  # labelled before the first fit
    batch: int  # labels per query
    max_labels: int
    max_queries: int  # examples sent to the teacher (only the box pool wastes some)
    # (optional, default 1000) a task without a grid: the pool's random samples of the box (Pool)


class Reference(Protocol):
    """What the loop is given: a run name, its settings, the pool and inputs it reads, a fit and a pick."""

    name: str
    box: bool  # picks from the box's whole grid (an unreachable pick costs a query), else the reachable grid
    centred: bool  # reads the positions in [-1, 1] (else [0, 1]): box_inputs

    @property
    def settings(self) -> LoopSettings:
        """Its settings (read-only here: a reference's own settings class has more)."""

    def begin(self, rng: np.random.RandomState) -> None:
        """Called once with the run's generator, after the pool drew its seed examples from it."""

    def fit(self, X: np.ndarray, Y: np.ndarray) -> tuple[Any, dict]:
        """A model fitted to the labelled rows (``predict(X)`` gives the scaled angles) and its record fields."""

    def pick(self, model, X: np.ndarray, Y: np.ndarray, pool: Pool, batch: int) -> np.ndarray:
        """``batch`` pool rows to ask the teacher about next (none labelled or asked in vain)."""

    def summary(self, model) -> dict:
        """The run summary's fields of its own: ``hidden_sizes``, ``epochs`` and any extra."""


def run_reference(
    reference: Reference, task: GridTask, run_dir: str | Path, config: dict, start: float | None = None
) -> dict:
    """Run ``reference`` on ``task`` into ``run_dir`` (``config``, plain data, as its config.yaml); its summary.

    Budgets are hard: a batch asks for no more than the label and query budgets have left.
    """
    from threadpoolctl import threadpool_limits

    s = reference.settings
    start = time.perf_counter() if start is None else start
    grid, offgrid = task.space.examples, task.offgrid
    sets = [
        ("grid/", grid, box_inputs(task, grid.positions, reference.centred)),
        ("offgrid/", offgrid, box_inputs(task, offgrid.positions, reference.centred)),
    ]
    rng = np.random.RandomState(s.seed)
    pool = Pool(task, reference.box, s.seed_examples, rng, getattr(s, "pool_samples", 1000))
    X, Y = box_inputs(task, pool.positions, reference.centred), pool.targets  # each angle over its joint range
    reference.begin(rng)
    history, step = [], 0
    with threadpool_limits(limits=1):
        while True:
            step += 1
            model, fields = reference.fit(X[pool.labelled], Y[pool.labelled])
            count, queries = pool.count, pool.queries
            record = {
                "step": step,
                "train/size": count,
                "search/queries": queries,
                "search/labelled": count,
                "search/unreachable": queries - count,
                "search/wasted_share": (queries - count) / max(queries, 1),
                **fields,
                **score(model, task, sets),
            }
            left, unasked, reason = pool.budget(s.max_labels, s.max_queries)
            record["stop_reason"] = reason
            record["search/budget_left"] = left
            record["time/wall"] = time.perf_counter() - start
            history.append(record)
            if reason is not None:
                break
            pool.add(reference.pick(model, X, Y, pool, min(s.batch, left, unasked)), step)
    last = history[-1]
    own = reference.summary(model)
    summary = run_summary(
        task,
        last,
        stop_reason=last["stop_reason"],
        method=reference.name,
        steps=step,
        hidden_sizes=own.pop("hidden_sizes"),
        train_size=last["train/size"],
        queries=last["search/queries"],
        labelled=last["search/labelled"],
        unreachable=last["search/unreachable"],
        weight_updates=math.nan,
        epochs=own.pop("epochs"),
        wall_time=time.perf_counter() - start,
    )
    summary.update(own)
    pool.write_run_files(run_dir, summary, grid, history, config)
    return summary
