"""The checkpoint file: its format version, a missing, foreign or truncated file named, none written when off."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
import torch
from helpers import tiny

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.config.settings import ExperimentSettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.run.checkpoint import (
    CHECKPOINT_FILE,
    CHECKPOINT_FORMAT,
    CheckpointError,
    checkpoint_bytes,
    load_checkpoint,
    restore_checkpoint,
)
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError


def test_a_checkpoint_of_another_version_is_refused_by_its_version(tmp_path):
    """A checkpoint names its format's version; one of another version (another selfteach wrote it) is
    refused with that version, and one of this version that lacks a part of the learner's state is damaged."""
    s = tiny(steps=4)
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    for _ in range(2):
        learner.run_step()
    payload = torch.load(io.BytesIO(checkpoint_bytes(learner, s)), weights_only=True)
    assert payload["format"] == CHECKPOINT_FORMAT == "selfteach-checkpoint/2"
    path = tmp_path / CHECKPOINT_FILE
    for version in ("1", "3"):
        torch.save({**payload, "format": f"selfteach-checkpoint/{version}"}, path)
        with pytest.raises(
            CheckpointError, match=f"version '{version}'; this selfteach reads version '2' only"
        ) as info:
            load_checkpoint(tmp_path)
        assert str(path) in str(info.value)
    # the layout of version 1: D's generations beside D, not in it
    train = dict(payload["learner"]["train"])
    old = {**payload["learner"], "train": train, "train_generation": train.pop("generation")}
    torch.save({**payload, "learner": old}, path)
    other = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    with pytest.raises(CheckpointError, match="does not fit the run.*generation"):
        restore_checkpoint(other, load_checkpoint(tmp_path))
    torch.save(payload, path)  # as written, it restores and goes on as the run would have
    restore_checkpoint(other, load_checkpoint(tmp_path))
    assert metrics_of(other.run_step()) == metrics_of(learner.run_step())


def metrics_of(record: dict) -> dict:
    return {k: v for k, v in record.items() if k not in WALL_CLOCK_KEYS and v == v}


def test_checkpoints_off_writes_none_and_cannot_be_resumed(tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(2, logging__checkpoint=False), run)
    assert not (run / CHECKPOINT_FILE).exists()
    with pytest.raises(ConfigError, match="holds no checkpoint.pt"):
        run_experiment(ExperimentSettings(resume=str(run)), run)


def _write_model_like(path: Path) -> None:
    torch.save({"format": "selfteach-model/1", "network": {}}, path)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: None, "no run directory or checkpoint"),
        (lambda p: p.mkdir(), "no checkpoint 'checkpoint.pt' in"),
        (lambda p: p.write_text("not a checkpoint at all"), "not a readable checkpoint"),
        (lambda p: p.write_bytes(b""), "not a readable checkpoint"),
        (_write_model_like, "not a selfteach checkpoint"),
        (lambda p: torch.save([1, 2, 3], p), "not a selfteach checkpoint"),
        (lambda p: torch.save({"format": CHECKPOINT_FORMAT}, p), "damaged selfteach checkpoint"),
        (lambda p: torch.save({"format": "selfteach-checkpoint/0"}, p), "checkpoint of version '0'"),
    ],
)
def test_a_missing_or_foreign_checkpoint_is_named(tmp_path, make, message):
    path = tmp_path / "thing"
    make(path)
    with pytest.raises(CheckpointError, match=message) as info:
        load_checkpoint(path)
    assert str(path) in str(info.value)


def test_a_truncated_checkpoint_is_named(tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(1), run)
    data = (run / CHECKPOINT_FILE).read_bytes()
    for cut in (len(data) // 2, len(data) - 30, 100):
        (run / CHECKPOINT_FILE).write_bytes(data[:cut])
        with pytest.raises(CheckpointError, match="truncated or foreign") as info:
            load_checkpoint(run)
        assert str(run / CHECKPOINT_FILE) in str(info.value)
    with pytest.raises(CheckpointError, match="truncated or foreign"):
        run_experiment(ExperimentSettings(resume=str(run)), run)
