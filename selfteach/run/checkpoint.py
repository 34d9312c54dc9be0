"""Checkpoints of a self-teaching run, and resuming from them.

A checkpoint holds everything a run needs to go on exactly as if it had never stopped: the
learner's state (network, optimizer, D, C, the generation of every example, counters, metric
history, its ``torch.Generator``), torch's global RNG and python's ``random`` state, and the run's
settings. ``run_experiment`` writes one after every completed selection step (and one at step 0),
atomically: a temporary file in the run directory, flushed to disk, then ``os.replace``; a run
killed at any moment leaves either the previous checkpoint or the new one, never a torn file.

Resuming continues in the same run directory with the settings saved there: only budgets
(``stopping.*``) and what is written (``logging.*``) may change (``resume_settings``).
"""

from __future__ import annotations

import dataclasses
import io
import pickle
import random
import time
import typing
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch

from ..config.errors import ConfigError
from ..config.settings import ExperimentSettings
from .files import CHECKPOINT_FILE, write_atomically, write_metrics

__all__ = [
    "CHECKPOINT_FILE",
    "CHECKPOINT_FORMAT",
    "RESUMABLE_PREFIXES",
    "Checkpoint",
    "CheckpointError",
    "Checkpointer",
    "FAULTS",
    "checkpoint_bytes",
    "save_checkpoint",
    "load_checkpoint",
    "restore_checkpoint",
    "load_error_reason",
    "format_problem",
    "LOAD_ERRORS",
    "checkpoint_path",
    "settings_from_dict",
    "settings_diff",
    "resume_settings",
]

# What a checkpoint holds and how (the learner's ``state_dict``): a change to either is a new version, and a
# checkpoint of another version is refused by name, never read in part.
CHECKPOINT_FORMAT = "selfteach-checkpoint/2"
# Settings a resumed run may change: budgets, what is logged, and resume itself.
RESUMABLE_PREFIXES = ("stopping.", "logging.", "resume")
_REQUIRED = ("format", "settings", "learner", "torch_rng", "python_rng")


class CheckpointError(ValueError):
    """A checkpoint that is missing, truncated, foreign or damaged; the message names the file."""


@dataclass
class Checkpoint:
    """A loaded checkpoint: where it came from, the run's settings and the saved states."""

    path: Path
    settings: ExperimentSettings
    learner: dict
    torch_rng: torch.Tensor
    python_rng: tuple

    @property
    def step(self) -> int:
        return int(self.learner["step"])


def checkpoint_path(run_dir_or_file: str | Path) -> Path:
    """The checkpoint file of a run directory (or the file itself when given one)."""
    path = Path(run_dir_or_file)
    return path / CHECKPOINT_FILE if path.is_dir() else path


def checkpoint_bytes(learner, settings: ExperimentSettings) -> bytes:
    """The serialized checkpoint of ``learner`` now: its state, the global RNG states and ``settings``."""
    payload = {
        "format": CHECKPOINT_FORMAT,
        "step": learner.step,
        "settings": dataclasses.asdict(settings),
        "learner": learner.state_dict(),
        "torch_rng": torch.get_rng_state(),
        "python_rng": random.getstate(),
        "torch_version": str(torch.__version__),
    }
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    return buffer.getvalue()


def save_checkpoint(path: str | Path, learner, settings: ExperimentSettings) -> Path:
    """Write ``learner``'s state, the global RNG states and ``settings`` to ``path`` atomically."""
    return write_atomically(path, checkpoint_bytes(learner, settings))


def load_checkpoint(path: str | Path) -> Checkpoint:
    """Read a checkpoint from a run directory or a checkpoint file; CheckpointError names what is wrong."""
    given = Path(path)
    if not given.exists():
        raise CheckpointError(f"no run directory or checkpoint at '{given}'")
    path = checkpoint_path(given)
    if not path.is_file():
        raise CheckpointError(
            f"no checkpoint '{CHECKPOINT_FILE}' in '{given}' (not a run directory, or the "
            f"run had logging.checkpoint=false)"
        )
    try:
        data = path.read_bytes()
    except OSError as err:
        raise CheckpointError(f"cannot read checkpoint '{path}': {err.strerror}") from None
    return _parse(path, data)


def _parse(path: Path, data: bytes) -> Checkpoint:
    try:
        payload = torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
    except LOAD_ERRORS as err:
        raise CheckpointError(
            f"'{path}' is not a readable checkpoint (truncated or foreign?): {load_error_reason(err)}"
        ) from None
    problem = format_problem(payload, CHECKPOINT_FORMAT, "selfteach checkpoint")
    if problem is not None:
        raise CheckpointError(f"'{path}' {problem}")
    missing = [k for k in _REQUIRED if k not in payload]
    if missing or not isinstance(payload["learner"], dict) or "step" not in payload["learner"]:
        raise CheckpointError(f"'{path}' is a damaged selfteach checkpoint: missing {missing or ['learner.step']}")
    try:
        settings = settings_from_dict(payload["settings"])
    except (TypeError, ValueError, KeyError) as err:
        raise CheckpointError(f"'{path}' holds settings this version cannot read: {err}") from None
    return Checkpoint(path, settings, payload["learner"], payload["torch_rng"], tuple(payload["python_rng"]))


# What torch.load raises on a file that is truncated, foreign or not a zip at all (a text file can fail
# with KeyError): the checkpoint and the model file name their file instead.
LOAD_ERRORS = (
    EOFError,
    RuntimeError,
    pickle.UnpicklingError,
    zipfile.BadZipFile,
    OSError,
    ValueError,
    TypeError,
    AttributeError,
    ImportError,
    IndexError,
    KeyError,
)


def format_problem(payload: Any, expected: str, what: str) -> str | None:
    """What is wrong with the ``format`` of a loaded file that should be ``expected`` ('family/version'),
    as the end of a sentence that opens with the file's name; None: nothing.

    A file of the same family but another version is named by its version: another selfteach wrote it,
    and only that one reads it."""
    found = payload.get("format") if isinstance(payload, dict) else None
    if found == expected:
        return None
    family, _, version = expected.rpartition("/")
    if isinstance(found, str) and found.startswith(family + "/"):
        return (
            f"is a {what} of version {found[len(family) + 1 :]!r}; this selfteach reads version {version!r} only "
            "(use the selfteach that wrote it, or make the file anew)"
        )
    shown = repr(found) if isinstance(payload, dict) else type(payload).__name__
    return f"is not a {what} (format '{expected}' expected, found {shown})"


def load_error_reason(err: BaseException) -> str:
    """The informative line of torch.load's error (its weights-only errors open with advice)."""
    text = str(err)
    marker = "WeightsUnpickler error:"
    if marker in text:  # the cause follows the marker, on the same line or the next non-empty one
        after = [line.strip() for line in text.split(marker, 1)[1].splitlines() if line.strip()]
        return f"{marker} {after[0]}" if after else marker
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[0] if lines else type(err).__name__


def restore_checkpoint(learner, checkpoint: Checkpoint, rng: bool = True) -> None:
    """Put ``learner`` (built from the checkpoint's settings) into the saved state, and the global RNGs.

    ``learner.network`` and ``learner.optimizer`` are new objects afterwards.
    """
    try:
        learner.load_state_dict(checkpoint.learner)
        if rng:
            torch.set_rng_state(checkpoint.torch_rng)
            random.setstate(_as_random_state(checkpoint.python_rng))
    except (KeyError, TypeError, ValueError, RuntimeError, IndexError) as err:
        raise CheckpointError(
            f"'{checkpoint.path}' does not fit the run it claims to be: {type(err).__name__}: {err}"
        ) from None


def _as_random_state(state: Any) -> tuple:
    # weights_only loading may hand back lists where random.getstate() had tuples.
    version, internal, gauss = state
    return (version, tuple(internal), gauss)


# ---------------------------------------------------------------------------------- settings
def settings_from_dict(data: dict, cls: type = ExperimentSettings) -> Any:
    """Rebuild a settings dataclass from ``dataclasses.asdict`` output; missing keys keep their defaults.

    A key the dataclass does not know raises ValueError naming it: such a file comes from a
    different version, and silently dropping a setting could change the run.
    """
    if not isinstance(data, dict):
        raise TypeError(f"{cls.__name__}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ValueError(f"{cls.__name__} has no settings {unknown}")
    kwargs = {}
    for name, value in data.items():
        hint = hints[name]
        section = isinstance(hint, type) and dataclasses.is_dataclass(hint)  # a class: a hint is never an instance
        kwargs[name] = settings_from_dict(value, hint) if section else value
    return cls(**kwargs)


def _flat(obj: Any, prefix: str = "") -> dict[str, Any]:
    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            out.update(_flat(value, f"{prefix}{f.name}."))
        else:
            out[f"{prefix}{f.name}"] = value
    return out


def settings_diff(a: Any, b: Any) -> dict[str, tuple[Any, Any]]:
    """Dotted keys whose values differ between two settings objects: ``{key: (a's value, b's value)}``."""
    fa, fb = _flat(a), _flat(b)
    return {k: (fa[k], fb[k]) for k in fa if fa[k] != fb[k]}


def _resumable(key: str) -> bool:
    return any(key == p or key.startswith(p) for p in RESUMABLE_PREFIXES)


def resume_settings(
    saved: ExperimentSettings, requested: ExperimentSettings, defaults: ExperimentSettings | None = None
) -> ExperimentSettings:
    """The settings of a resumed run: ``saved``, with the budgets and logging ``requested`` asks for.

    A key that ``requested`` leaves at its default (``defaults``, the dataclass defaults unless
    given; they equal the composed configs' defaults) is taken from ``saved``, so
    ``selfteach-train resume=<dir>`` needs nothing else. A key set to a new value is taken if it is a
    ``stopping.*`` or ``logging.*`` key; any other key set to a value that differs from the saved
    run raises ``ConfigError`` listing them: a resumed run keeps its settings.
    """
    defaults = ExperimentSettings() if defaults is None else defaults
    changed = settings_diff(requested, defaults)  # what the caller asked for
    conflicts = []
    result = dataclasses.replace(saved)
    flat_saved = _flat(saved)
    for key, (value, _default) in sorted(changed.items()):
        if _resumable(key):
            _set(result, key, value)
        elif value != flat_saved[key]:
            conflicts.append(f"{key}: {value!r} given, the run was made with {flat_saved[key]!r}")
    if conflicts:
        raise ConfigError(
            conflicts,
            header=(
                f"cannot resume {requested.resume!r} with different settings (a resumed run keeps the settings "
                f"saved in its checkpoint; only stopping.* and logging.* may change). Drop these overrides"
            ),
        )
    return result


def _set(obj: Any, key: str, value: Any) -> None:
    *parents, last = key.split(".")
    for p in parents:
        parent = getattr(obj, p)
        copy = dataclasses.replace(parent)  # never mutate the saved or requested objects
        setattr(obj, p, copy)
        obj = copy
    setattr(obj, last, value)


# ------------------------------------------------------------------------------ during a run
FAULTS = ("interrupted", "non_finite")  # stop reasons that break off in the middle of a step


class Checkpointer:
    """Keeps the last completed step of a run: in memory always, on disk (atomically) when enabled.

    ``start`` restores a checkpoint to resume from and takes the first snapshot (step 0 of a new run);
    ``after_step`` wraps the step callback so that every completed step is logged, then kept;
    ``roll_back`` returns a learner whose step broke off (Ctrl-C, non-finite loss) to the last
    completed step and writes that state again, so the file on disk is never the broken one.
    """

    def __init__(self, path: str | Path, settings: ExperimentSettings, enabled: bool = True) -> None:
        self.path = Path(path)
        self.settings = settings
        self.enabled = bool(enabled)
        self.data: bytes | None = None  # the last completed step, serialized
        self.step: int | None = None
        self.seconds: list[float] = []  # time per snapshot (serialize + write)

    def keep(self, learner) -> None:
        start = time.perf_counter()
        data = checkpoint_bytes(learner, self.settings)
        self.data, self.step = data, learner.step
        if self.enabled:
            write_atomically(self.path, data)
        self.seconds.append(time.perf_counter() - start)

    def start(self, learner, resumed: Checkpoint | None = None, metrics: str | Path | None = None) -> int | None:
        """Restore ``resumed`` (reopened under the current budget) and keep the first snapshot.

        When resuming, ``metrics`` (metrics.jsonl) is rewritten from the checkpoint's history without
        its last step, which the caller logs again (its record changes when a budget is raised);
        the returned step is where TensorBoard should purge what a killed run wrote after it.
        """
        purge = None
        if resumed is not None:
            restore_checkpoint(learner, resumed)
            learner.resume()
            if metrics is not None:
                write_metrics(metrics, learner.history[:-1])
            purge = learner.history[-1]["step"] if learner.history else 0
        self.keep(learner)
        return purge

    def after_step(self, learner, callback: Callable[[dict], None] | None = None) -> Callable[[dict], None]:
        def on_step(record: dict) -> None:
            if callback is not None:
                callback(record)
            self.keep(learner)

        return on_step

    def roll_back(self, learner) -> bool:
        """If ``learner`` stopped mid-step (``FAULTS``), return it to the last completed step; True if so."""
        if learner.stop_reason not in FAULTS or self.data is None:
            return False
        reason, message, elapsed = learner.stop_reason, learner.message, learner.wall_time
        seconds = dict(learner.timers.seconds)  # the broken step's time was spent: it stays counted
        restore_checkpoint(learner, _parse(self.path, self.data), rng=False)
        learner.stop_reason, learner.message, learner.elapsed = reason, message, elapsed
        learner.timers.seconds.update(seconds)
        if self.enabled:  # the good state once more: an interrupt may have cut the last write short
            write_atomically(self.path, self.data)
        return True
