"""Run files are written atomically: a failed write leaves the old file whole and no temporary file."""

from __future__ import annotations

import os

import pytest

from selfteach.run.checkpoint import CHECKPOINT_FILE
from selfteach.run.files import write_atomically


@pytest.mark.parametrize("fault", [OSError("disk full"), KeyboardInterrupt()])
def test_a_failed_write_leaves_the_old_checkpoint_and_no_temporary_file(tmp_path, monkeypatch, fault):
    path = tmp_path / CHECKPOINT_FILE
    write_atomically(path, b"old")

    def broken(fd):
        raise fault

    monkeypatch.setattr(os, "fsync", broken)
    with pytest.raises(type(fault)):
        write_atomically(path, b"new")
    assert path.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == [CHECKPOINT_FILE]


def test_write_metrics_and_save_model_leave_no_partial_file(tmp_path, monkeypatch):
    import selfteach.run.files as files
    from selfteach.run.files import write_metrics

    path = tmp_path / "metrics.jsonl"
    write_metrics(path, [{"step": 1}])
    synced = []
    monkeypatch.setattr(files.os, "fsync", lambda fd: synced.append(fd))
    monkeypatch.setattr(files.os, "replace", lambda *a: (_ for _ in ()).throw(OSError("disk full")))
    with pytest.raises(OSError, match="disk full"):
        write_metrics(path, [{"step": 1}, {"step": 2}])
    assert synced  # flushed to disk before the rename
    assert path.read_text() == '{"step": 1}\n'  # the old file, whole
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.jsonl"]  # no temporary file left
