"""A run directory's files, and writing them so that a crash at any moment leaves either the old file or the new
one, never half of one.

A run directory (``selfteach-train``'s and a peer's alike; :mod:`selfteach.analysis.report` reads both) holds
``config.yaml`` (the settings), ``metrics.jsonl`` (one JSON record per selection step), ``training_set.json``
(the set D: positions, the step each example was created in, angles) and ``summary.json`` (written last: a run
with one has finished). :func:`write_run_files` writes them, each through :func:`write_atomically`; during a
run the logger appends to metrics.jsonl a line at a time (a crash there can cut only the last line, which a
resume rewrites from the checkpoint: :func:`write_metrics`).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "CONFIG_FILE",
    "METRICS_FILE",
    "TRAINING_SET_FILE",
    "SUMMARY_FILE",
    "CHECKPOINT_FILE",
    "write_atomically",
    "json_value",
    "metrics_text",
    "write_metrics",
    "write_run_files",
]

CONFIG_FILE = "config.yaml"
METRICS_FILE = "metrics.jsonl"
TRAINING_SET_FILE = "training_set.json"
SUMMARY_FILE = "summary.json"
CHECKPOINT_FILE = "checkpoint.pt"  # the last completed step (run/checkpoint.py)


def write_atomically(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` to a temporary file beside ``path``, flush it to disk, then rename it over ``path``.

    The checkpoint, the model, the run files (:func:`write_run_files`) and the comparison's report all go
    through here. ``str`` data is written as UTF-8.
    """
    path = Path(path)
    if isinstance(data, str):
        data = data.encode("utf-8")
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())  # on disk before the rename, so a power cut cannot leave an empty file
        os.replace(tmp, path)
    except BaseException:  # KeyboardInterrupt included: leave no temporary file behind
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:  # make the rename itself durable; not every platform can open a directory
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass
    return path


def json_value(value: Any) -> Any:
    """A record's value as JSON can hold it: a NaN or infinite float becomes None."""
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no NaN
    return value


def metrics_text(records: Sequence[dict]) -> str:
    """metrics.jsonl's text: one JSON line per record, NaN as null."""
    return "".join(json.dumps({k: json_value(v) for k, v in record.items()}) + "\n" for record in records)


def write_metrics(path: str | Path, records: Sequence[dict]) -> Path:
    """Rewrite a metrics.jsonl with ``records``, atomically."""
    return write_atomically(path, metrics_text(records))


def write_run_files(
    run_dir: str | Path,
    summary: dict,
    *,
    train_positions: Sequence,
    train_generation: Sequence[int],
    train_angles: Sequence | None = None,
    metrics: Sequence[dict] | None = None,
    config: str | None = None,
) -> Path:
    """Write a finished run's files into ``run_dir``, each atomically, summary.json last; returns its path.

    ``train_*``: the set D (lists, as ``tensor.tolist()`` gives them); ``metrics``: every step's record, where
    no logger wrote them as the run went; ``config``: config.yaml's text, where no one else wrote it.
    """
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    if config is not None:
        write_atomically(run_dir / CONFIG_FILE, config)
    if metrics is not None:
        write_metrics(run_dir / METRICS_FILE, metrics)
    training_set = {"train_generation": list(train_generation), "train_positions": list(train_positions)}
    if train_angles is not None:
        training_set["train_angles"] = list(train_angles)
    write_atomically(run_dir / TRAINING_SET_FILE, json.dumps(training_set))
    return write_atomically(run_dir / SUMMARY_FILE, json.dumps(summary, indent=2, default=str))
