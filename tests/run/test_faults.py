"""Faults that lose nothing: a non-finite loss, Ctrl-C and SIGKILL stop a run at its last completed step,
and the run resumes from there to the run it would have been.

The tests that start train.py in a subprocess are marked slow (each pays python, torch and hydra start-up).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from helpers import ROOT, records, same_weights, tiny, weights

from selfteach.config.settings import ExperimentSettings
from selfteach.nets.adaptation import Adaptation
from selfteach.run.checkpoint import CHECKPOINT_FILE, load_checkpoint
from selfteach.run.experiment import run_experiment


def _poison_on_call(monkeypatch, call: int, fault: str) -> None:
    """Make adaptation phase number ``call`` fail: NaN in a weight (a real non-finite loss), or Ctrl-C."""
    original = Adaptation.train
    calls = {"n": 0}

    def train(self, network, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] == call:
            if fault == "interrupt":
                raise KeyboardInterrupt
            with torch.no_grad():
                network.layers[0].weight[0, 0] = float("nan")
        return original(self, network, *args, **kwargs)

    monkeypatch.setattr(Adaptation, "train", train)


def test_a_non_finite_loss_stops_the_run_and_keeps_the_last_good_checkpoint(reference, tmp_path, monkeypatch):
    run = tmp_path / "run"
    _poison_on_call(monkeypatch, 3, "nan")
    summary = run_experiment(tiny(6), run)
    assert summary["stop_reason"] == "non_finite"
    assert "the training error became nan" in summary["message"] and "lower ε" in summary["message"]
    written = json.loads((run / "summary.json").read_text())
    assert written["stop_reason"] == "non_finite" and written["message"] == summary["message"]
    assert summary["steps"] == summary["checkpoint_step"] == 2  # the last completed step
    checkpoint = load_checkpoint(run)
    assert checkpoint.step == 2 and checkpoint.learner["stop_reason"] is None
    state = checkpoint.learner["network"]["state_dict"]
    assert all(torch.isfinite(v).all() for v in state.values())
    assert same_weights(weights(run), state)  # the model saved is the good one
    assert records(run) == records(reference)[:2]
    monkeypatch.undo()  # resuming repeats the failed step, now healthy, and catches up with the reference
    again = ExperimentSettings(resume=str(run))
    assert run_experiment(again, run)["steps"] == 6
    assert records(run) == records(reference)


def test_ctrl_c_stops_cleanly_at_the_last_completed_step(reference, tmp_path, monkeypatch):
    run = tmp_path / "run"
    _poison_on_call(monkeypatch, 4, "interrupt")
    summary = run_experiment(tiny(6), run)
    assert summary["stop_reason"] == "interrupted"
    assert summary["steps"] == summary["checkpoint_step"] == load_checkpoint(run).step == 3
    assert json.loads((run / "summary.json").read_text())["stop_reason"] == "interrupted"
    monkeypatch.undo()
    run_experiment(ExperimentSettings(resume=str(run)), run)
    assert records(run) == records(reference)
    assert same_weights(weights(run), weights(reference))


# --------------------------------------------------------------------- real processes (slow)
def _default_sigint() -> None:
    # A shell without job control starts background commands with SIGINT ignored (`make test &`, nohup),
    # and an ignored signal stays ignored across exec: Python then installs no KeyboardInterrupt handler.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _train(*args: str, **popen) -> subprocess.Popen:
    env = dict(os.environ, PYTHONUNBUFFERED="1", OMP_NUM_THREADS="1")
    return subprocess.Popen(
        [sys.executable, str(ROOT / "scripts" / "train.py"), *args],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
        **popen,
    )


# Steps of about 0.3 s: a signal lands inside a step, not between two.
SMOKE = [
    "+experiment=smoke",
    "stopping.max_steps=8",
    "adaptation.max_iterations=1000",
    "adaptation.precision=0.01",
    "logging.tensorboard=false",
    "logging.figures=false",
]


@pytest.fixture(scope="module")
def smoke_reference(tmp_path_factory) -> Path:
    from selfteach.cli import compose_settings

    run = tmp_path_factory.mktemp("smoke") / "run"
    run_experiment(compose_settings(SMOKE), run)
    return run


def _wait_for_checkpoint(run: Path, proc: subprocess.Popen, step: int, timeout: float = 120) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        if (run / CHECKPOINT_FILE).exists():
            found = load_checkpoint(run).step  # atomic writes: never a torn file
            if found >= step:
                return found
        time.sleep(0.02)
    proc.kill()
    raise AssertionError("no checkpoint in time")


@pytest.mark.slow
def test_a_run_killed_mid_step_resumes_from_the_last_completed_step(smoke_reference, tmp_path):
    run = tmp_path / "run"
    proc = _train(*SMOKE, f"hydra.run.dir={run}")
    _wait_for_checkpoint(run, proc, 2)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    killed_at = load_checkpoint(run).step
    assert 2 <= killed_at < 8
    assert not (run / "summary.json").exists()  # it really died before the end

    resumed = _train(f"resume={run}", f"hydra.run.dir={tmp_path / 'resume'}")
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    done = json.loads((run / "summary.json").read_text())
    assert (done["steps"], done["stop_reason"]) == (8, "max_steps")
    assert [r["step"] for r in records(run)] == list(range(1, 9))  # no step lost or repeated
    assert records(run) == records(smoke_reference)
    assert same_weights(weights(run), weights(smoke_reference))


def _wait_for_steps(run: Path, proc: subprocess.Popen, steps: int, timeout: float = 120) -> None:
    """Until metrics.jsonl holds ``steps`` lines: a text file read in microseconds, so a signal sent next
    lands a fraction of a step later even on a loaded machine (loading the checkpoint to read its step
    can take longer than the rest of a smoke run there)."""
    deadline = time.monotonic() + timeout
    path = run / "metrics.jsonl"
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        if path.exists() and path.read_text().count("\n") >= steps:
            return
        time.sleep(0.005)
    proc.kill()
    raise AssertionError(f"fewer than {steps} steps in time")


@pytest.mark.slow
def test_ctrl_c_writes_a_checkpoint_and_summary_and_resumes(smoke_reference, tmp_path):
    run = tmp_path / "run"
    proc = _train(*SMOKE, f"hydra.run.dir={run}")
    _wait_for_steps(run, proc, 2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    summary = json.loads((run / "summary.json").read_text())
    assert summary["stop_reason"] == "interrupted"
    assert summary["steps"] == summary["checkpoint_step"] == load_checkpoint(run).step < 8
    assert f"resume: selfteach-train resume={run}" in err
    assert (run / "model.pt").exists()

    resumed = _train(f"resume={run}", f"hydra.run.dir={tmp_path / 'resume'}")
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    assert records(run) == records(smoke_reference)
    assert same_weights(weights(run), weights(smoke_reference))


_POISONED_TRAIN = """
import runpy, sys, torch
from selfteach.nets.adaptation import Adaptation
original, calls = Adaptation.train, []
def train(self, network, *args, **kwargs):
    calls.append(1)
    if len(calls) == 3:
        with torch.no_grad():
            network.layers[0].weight[0, 0] = float("nan")
    return original(self, network, *args, **kwargs)
Adaptation.train = train
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""


@pytest.mark.slow
def test_train_py_exits_non_zero_on_a_non_finite_loss_and_on_bad_settings(tmp_path):
    run = tmp_path / "run"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run(
        [sys.executable, "-c", _POISONED_TRAIN, str(ROOT / "scripts" / "train.py"), *SMOKE, f"hydra.run.dir={run}"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 1, proc.stderr
    assert "the training error became nan" in proc.stderr and "Traceback" not in proc.stderr
    assert "the checkpoint holds step 2" in proc.stderr
    summary = json.loads((run / "summary.json").read_text())
    assert (summary["stop_reason"], summary["checkpoint_step"]) == ("non_finite", 2)

    bad = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "train.py"),
            "+experiment=smoke",
            "selection.lam=0",
            "creation.mu=2",
            f"hydra.run.dir={tmp_path / 'bad'}",
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert bad.returncode == 1
    assert "selection.lam: must be an integer >= 1, got 0" in bad.stderr
    assert "creation.mu: must be a finite number in [0, 1], got 2.0" in bad.stderr
    assert "Traceback" not in bad.stderr
    assert not (tmp_path / "bad" / "metrics.jsonl").exists()
