"""Read a sweep directory into one table: per run, the parameters that vary and the final metrics.

A run directory is any folder under the sweep directory that holds ``summary.json`` (final metrics,
written by :func:`selfteach.run.experiment.run_experiment`) and ``config.yaml`` (the resolved config,
written by ``selfteach-train``). Folders are found recursively, so the same reader serves Hydra's
basic, joblib, submitit and ray launchers (``<sweep>/<num>_<overrides>/``), an Optuna search
(``<sweep>/trial_<num>/``), a single run directory, or a folder of several sweeps. Hidden folders
(``.hydra``, ``.submitit``) are skipped. ``scripts/sweep_summary.py`` is the command line.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..run.files import CONFIG_FILE, SUMMARY_FILE, write_atomically

__all__ = ["Run", "SweepTable", "DEFAULT_METRICS", "find_runs", "flatten", "varying_keys", "sweep_table"]


# What the printed table shows of summary.json (the CSV has every field). "objective" is the value
# selfteach-train returns to sweepers: the task's objective, for an arm the mean off-grid position error in mm
# (selfteach.run.experiment.objective_key).
DEFAULT_METRICS: tuple[str, ...] = (
    "objective",
    "grid_G",
    "grid_position_error_mm",
    "offgrid_G",
    "hidden",
    "train_size",
    "queries",
    "weight_updates",
    "wall_time",
    "stop_reason",
)


@dataclass
class Run:
    """One finished run: its folder, its config flattened to dotted keys, and its summary.json."""

    path: Path
    config: dict[str, Any]
    summary: dict[str, Any]

    def value(self, key: str) -> Any:
        """A final metric, else a config value (``selection.lam``), else None."""
        if key in self.summary:
            return self.summary[key]
        return self.config.get(key)


def flatten(tree: Any, prefix: str = "") -> dict[str, Any]:
    """A nested mapping as one level with dotted keys: ``{"selection": {"lam": 5}}`` -> ``{"selection.lam": 5}``.

    Lists stay values (``network.hidden: [1]``), as they are one setting each.
    """
    if not isinstance(tree, dict):
        return {prefix: tree} if prefix else {}
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict) and value:
            flat.update(flatten(value, name))
        else:
            flat[name] = value
    return flat


def _is_hidden(path: Path, root: Path) -> bool:
    return any(part.startswith(".") for part in path.relative_to(root).parts)


def find_runs(root: str | Path) -> tuple[list[Run], list[Path]]:
    """Every run directory under ``root`` (``root`` itself included), in path order.

    Returns the finished runs and the folders that hold a ``config.yaml`` but no ``summary.json``
    (a job that failed, was killed or is still running), so that a table can say what it left out.
    """
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"sweep directory {root} not found")
    runs, incomplete = [], []
    for config_path in sorted(root.rglob(CONFIG_FILE)):
        run_dir = config_path.parent
        if _is_hidden(run_dir, root):
            continue
        summary_path = run_dir / SUMMARY_FILE
        if not summary_path.is_file():
            incomplete.append(run_dir)
            continue
        config = yaml.safe_load(config_path.read_text()) or {}
        summary = json.loads(summary_path.read_text())
        runs.append(Run(run_dir, flatten(config), summary))
    return runs, incomplete


def _key(value: Any) -> str:
    """A value as text that compares lists and numbers by content (1 and 1.0 are the same value)."""
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    return json.dumps(value, sort_keys=True, default=str)


def varying_keys(runs: Sequence[Run]) -> list[str]:
    """The config keys whose value is not the same in every run, in the first run's config order."""
    order: dict[str, None] = {}
    for run in runs:
        order.update(dict.fromkeys(run.config))
    return [
        key for key in order if len({_key(run.config[key]) if key in run.config else "<missing>" for run in runs}) > 1
    ]


def _sort_key(value: Any, descending: bool) -> tuple:
    """Missing and NaN values last in either direction; numbers before text."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return (2, 0, "")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return (1, 0, str(value))
    return (0, -value if descending else value, "")


@dataclass
class SweepTable:
    """The runs of a sweep, best first, with the parameters that vary between them."""

    root: Path
    runs: list[Run]
    params: list[str]
    metrics: list[str]
    sort: str = "objective"
    descending: bool = False
    incomplete: list[Path] = field(default_factory=list)

    @property
    def columns(self) -> list[str]:
        return ["run", *self.params, *self.metrics]

    def name(self, run: Run) -> str:
        """The run's folder relative to the sweep directory (what TensorBoard shows as its run)."""
        return str(run.path.relative_to(self.root)) if run.path != self.root else "."

    def rows(self, metrics: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """One dict per run: run, the varying parameters, then the metrics (default: the table's)."""
        metrics = list(self.metrics if metrics is None else metrics)
        return [
            {"run": self.name(run), **{p: run.config.get(p) for p in self.params}, **{m: run.value(m) for m in metrics}}
            for run in self.runs
        ]

    def to_text(self) -> str:
        """The table as aligned text: numbers to four significant digits, best run first."""
        cells = [self.columns] + [[_cell(row[c]) for c in self.columns] for row in self.rows()]
        numeric = [all(_is_number(row.get(c)) for row in self.rows()) for c in self.columns]
        widths = [max(len(r[i]) for r in cells) for i in range(len(self.columns))]
        lines = [
            "  ".join(cell.rjust(w) if num else cell.ljust(w) for cell, w, num in zip(r, widths, numeric)).rstrip()
            for r in cells
        ]
        lines.insert(1, "  ".join("-" * w for w in widths))
        order = "highest" if self.descending else "lowest"
        lines.insert(0, f"{len(self.runs)} runs in {self.root}, sorted by {self.sort}, {order} first")
        if self.incomplete:
            names = ", ".join(str(p.relative_to(self.root)) for p in self.incomplete)
            lines.append(f"{len(self.incomplete)} run dirs without {SUMMARY_FILE} left out: {names}")
        return "\n".join(lines)

    def write_csv(self, path: str | Path) -> Path:
        """Every run with the varying parameters and every field of summary.json (lists as JSON)."""
        fields: dict[str, None] = {}
        for run in self.runs:
            fields.update(dict.fromkeys(run.summary))
        rows = self.rows(
            metrics=[m for m in self.metrics if m in fields] + [f for f in fields if f not in self.metrics]
        )
        handle = io.StringIO(newline="")
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]) if rows else self.columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: json.dumps(v) if isinstance(v, (list, dict)) else v for k, v in row.items()})
        return write_atomically(path, handle.getvalue())


def _is_number(value: Any) -> bool:
    return value is None or (isinstance(value, (int, float)) and not isinstance(value, bool))


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def sweep_table(
    root: str | Path, sort: str = "objective", descending: bool = False, metrics: Sequence[str] = DEFAULT_METRICS
) -> SweepTable:
    """Read every run under ``root`` into a :class:`SweepTable`, sorted by ``sort``.

    ``sort`` is a summary field or a config key; ascending by default, as the objective (the mean
    off-grid position error in mm) is better lower; ``descending=True`` for ``grid_G`` and the like.
    Metrics that no run has are dropped from the table.
    """
    root = Path(root)
    runs, incomplete = find_runs(root)
    if runs and not any(sort in r.summary or sort in r.config for r in runs):
        raise KeyError(f"no run has '{sort}' in its summary.json or config.yaml")
    runs.sort(key=lambda r: _sort_key(r.value(sort), descending))
    present = [m for m in metrics if any(m in r.summary for r in runs)]
    return SweepTable(root, runs, varying_keys(runs), present, sort, descending, incomplete)
