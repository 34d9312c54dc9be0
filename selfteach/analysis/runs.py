"""Reading a comparison back: its finished runs grouped by method, their metric, and how far each spread.

:func:`load_comparison` reads the run directories of a sweep (``summary.json``, ``metrics.jsonl``,
``config.yaml``: the learner's and the references' alike, :mod:`selfteach.run.files`) into a
:class:`Comparison`; :func:`add_coverage` adds to every record how much of the grid its training set
covers. The tables (:mod:`selfteach.analysis.tables`) and figures (:mod:`selfteach.figures`) read it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .methods import method_order
from .sweeps import find_runs

__all__ = [
    "MethodRun",
    "Comparison",
    "load_comparison",
    "objective",
    "TaskMetrics",
    "task_metrics",
    "metric_label",
    "metric_kind",
    "first_covered",
    "add_coverage",
]


@dataclass
class MethodRun:
    """One finished run of a comparison: its method (the experiment's name), seed, summary and history."""

    method: str
    seed: int
    path: Path
    summary: dict
    history: list[dict]
    task: dict = field(default_factory=dict)  # the run's task settings, as in its config.yaml
    settings: dict = field(default_factory=dict)  # the run's whole config.yaml

    def setting(self, key: str, default=None):
        """A dotted setting of the run (``stopping.max_movements``), or ``default`` where its config lacks it."""
        value = self.settings
        for part in key.split("."):
            if not isinstance(value, dict) or part not in value:
                return default
            value = value[part]
        return value

    def training_set(self) -> dict | None:
        path = self.path / "training_set.json"
        return json.loads(path.read_text()) if path.is_file() else None


@dataclass
class Comparison:
    """The runs of a comparison grouped by method: the comparisons' methods in their files' order, then the rest."""

    root: Path
    runs: dict[str, list[MethodRun]]
    incomplete: list[Path] = field(default_factory=list)

    @property
    def num_runs(self) -> int:
        return sum(len(r) for r in self.runs.values())

    def histories(self) -> dict[str, list[list[dict]]]:
        return {m: [r.history for r in runs] for m, runs in self.runs.items()}


def _read_history(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def load_comparison(root: str | Path) -> Comparison:
    """Every finished run under ``root``, grouped by its config's ``name`` and sorted by seed."""
    runs, incomplete = find_runs(root)
    grouped: dict[str, list[MethodRun]] = {}
    for run in runs:
        method = str(run.config.get("name", run.path.name))
        nested = yaml.safe_load((run.path / "config.yaml").read_text()) or {}
        history = _read_history(run.path / "metrics.jsonl")
        seed = int(run.config.get("seed", 0))
        grouped.setdefault(method, []).append(
            MethodRun(method, seed, run.path, run.summary, history, nested.get("task", {}), nested)
        )
    known = method_order()
    order = [m for m in known if m in grouped] + sorted(m for m in grouped if m not in known)
    return Comparison(Path(root), {m: sorted(grouped[m], key=lambda r: r.seed) for m in order}, incomplete)


def objective(comparison: Comparison) -> str:
    """The record key of the comparison's metric: the runs' ``objective_key`` (``offgrid_position_error_mm``
    for an arm, ``offgrid_error_rate`` for the spirals, ``offgrid_value_error`` for a task of your own)."""
    keys = [r.summary.get("objective_key") for runs in comparison.runs.values() for r in runs]
    key = next((k for k in keys if k), "offgrid_position_error_mm")
    return key.replace("_", "/", 1)


@dataclass(frozen=True)
class TaskMetrics:
    """What the runs' task measures: its metrics (its class's ``metric_names`` less the unit error, which no
    summary keeps) and whether it has a grid (``task.grid``: G, the paper's measure, is read on the grid)."""

    names: tuple[str, ...]
    grid: bool


def task_metrics(comparison: Comparison) -> TaskMetrics:
    """The metrics of the comparison's task, read from its runs: the class of their ``task.kind`` names them
    (``metric_names``: a pose task's orientation errors, the spirals' accuracy); a run without its task's
    settings (a peer's, a hand-made one) falls back to G and the objective. A task without a grid (``task.grid:
    false``) has no G: its G would be read on random poses, every decoded value within half an output level,
    which no run gets near (a pose's G reads 0.000)."""
    from ..tasks.task import task_class

    key = objective(comparison).split("/", 1)[-1]
    settings = [r.task for runs in comparison.runs.values() for r in runs if r.task.get("kind")]
    grid = all(t.get("grid", True) is not False for t in settings)
    names: tuple[str, ...] = ("G", key)
    if settings:
        try:
            names = tuple(getattr(task_class(str(settings[0]["kind"])), "metric_names", names))
        except ValueError:  # a task class of the user's that does not import here: G and the objective
            pass
    names = tuple(n for n in dict.fromkeys(names) if n != "error" and (grid or n != "G"))
    return TaskMetrics(names, grid)


_UNITS = {"_mm": "mm", "_deg": "°"}


def metric_label(key: str) -> str:
    """``offgrid/position_error_mm`` -> ``position error (mm)``, ``orientation_error_deg`` -> ``orientation
    error (°)``: a metric key as a table's title reads it."""
    name = key.split("/", 1)[-1]
    for suffix, unit in _UNITS.items():
        if name.endswith(suffix):
            return f"{name.removesuffix(suffix).replace('_', ' ')} ({unit})"
    return name.replace("_", " ")


def metric_kind(key: str) -> str:
    """How a table prints the metric: millimetres to 0.1 (``g``), degrees to 0.01 (``2``), a rate or a value
    error to 0.001 (``3``)."""
    return "g" if key.endswith("_mm") else "2" if key.endswith("_deg") else "3"


def first_covered(grid_levels: np.ndarray, train_levels: np.ndarray, train_generation: np.ndarray) -> np.ndarray:
    """Per grid point, the earliest generation of a training example within one grid step of it.

    One grid step: every integer level differs by at most 1 (Chebyshev distance <= 1). +inf where no
    training example ever came that close.
    """
    grid_levels = np.asarray(grid_levels, dtype=float)
    axes = grid_levels.shape[-1] if grid_levels.ndim == 2 else 3  # the coded coordinates (2 for the spirals)
    grid_levels = grid_levels.reshape(-1, axes)
    train_levels = np.asarray(train_levels, dtype=float).reshape(-1, axes)
    gen = np.asarray(train_generation, dtype=float).reshape(-1)
    if train_levels.shape[0] == 0:
        return np.full(grid_levels.shape[0], np.inf)
    near = np.abs(grid_levels[:, None, :] - train_levels[None, :, :]).max(axis=2) <= 1.0 + 1e-9
    return np.where(near, gen[None, :], np.inf).min(axis=1)


def add_coverage(comparison: Comparison) -> None:
    """Add ``train/coverage`` to every history record: the fraction of the reachable grid within one
    grid step of the training set D that step trained on (D at step s holds the examples of generation < s).

    How fast creation spreads over the work space. The reachable grid is labelled once per distinct
    task of the comparison (the teacher's IK on the grid, seconds).
    """
    import torch

    from ..run.model_io import task_settings_from_dict
    from ..tasks.codes import VectorCode
    from ..tasks.task import build_task_of

    tasks: dict[str, tuple[np.ndarray, VectorCode, list[int]]] = {}
    for runs in comparison.runs.values():
        for run in runs:
            ts = run.training_set()
            if not ts or not run.task or not run.history or run.task.get("grid") is False:
                continue  # coverage is of the grid's points: a task without a grid has none
            key = json.dumps(
                {k: v for k, v in run.task.items() if k not in ("offgrid_targets", "offgrid_seed")}, sort_keys=True
            )
            if key not in tasks:
                task = build_task_of(task_settings_from_dict({**run.task, "offgrid_targets": 0}))
                code = task.input_code
                grid = task.coordinates(task.space.examples.positions.double())
                tasks[key] = (code.value_to_level(grid).round().numpy(), code, task.axes)
            grid_levels, code, axes = tasks[key]
            dims = len(run.task.get("workspace_low", (0.0,) * 3))
            positions = torch.tensor(ts["train_positions"], dtype=torch.float64).reshape(-1, dims)
            train_levels = code.value_to_level(positions[:, axes]).round().numpy()
            first = first_covered(grid_levels, train_levels, np.asarray(ts["train_generation"]))
            for record in run.history:
                record["train/coverage"] = float((first < record["step"]).mean()) if first.size else math.nan
