"""The front door: a misspelt key gets one line naming the nearest known key (on the command line, with or
without ``+``, and from ``compose_settings``), and a Ctrl-C'd run's summary agrees with its checkpoint."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from helpers import ROOT, records, tiny

from selfteach.cli import compose_settings, override_problems
from selfteach.config.errors import ConfigError
from selfteach.config.keys import key_problem, setting_keys
from selfteach.learner import SelfTeacher
from selfteach.run.checkpoint import Checkpointer, load_checkpoint
from selfteach.run.experiment import run_experiment
from selfteach.run.logger import RunLogger

HINT = "stoping.max_queries: no such setting; did you mean stopping.max_queries?"


# ------------------------------------------------------------------------------- a misspelt key
@pytest.mark.parametrize("override", ["stoping.max_queries=5", "+stoping.max_queries=5"])
def test_the_command_names_a_misspelt_key_and_its_nearest_in_one_line(tmp_path, override):
    run = tmp_path / "run"
    out = subprocess.run(
        [sys.executable, "-m", "selfteach", "+experiment=rvm1", override, f"hydra.run.dir={run}"],
        cwd=ROOT,
        env=dict(os.environ, OMP_NUM_THREADS="1"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode != 0
    assert out.stderr.strip() == f"error: {HINT}", out.stderr
    assert not run.exists()  # refused before Hydra made a run folder


@pytest.mark.parametrize("override", ["stoping.max_queries=5", "+stoping.max_queries=5", "~stoping.max_queries"])
def test_compose_settings_raises_a_config_error_naming_the_nearest_key(override):
    with pytest.raises(ConfigError) as info:
        compose_settings(["+experiment=rvm1", override])
    assert info.value.problems == [HINT]


@pytest.mark.parametrize(
    "key, nearest",
    [
        ("selection.lamda", "selection.lam"),
        ("exploraton.noise", "exploration.noise"),
        ("logging.coverage", "logging.coverage_mm"),
        ("sed", "seed"),
        ("stoping", "stopping"),
        ("stoping.maxq", "stopping.max_queries"),  # too far as a whole: the section first, then its key
    ],
)
def test_the_nearest_key_is_read_from_the_settings_dataclasses(key, nearest):
    assert key_problem(key) == f"{key}: no such setting; did you mean {nearest}?"


def test_every_setting_and_what_lies_below_a_mapping_is_known():
    keys = setting_keys()
    assert {"stopping.max_queries", "task.teacher.tolerance", "creation.committee.power", "seed"} <= set(keys)
    assert all(key_problem(k) is None for k in keys)
    assert key_problem("task.params.radius") is None and key_problem("task.workspace_low.0") is None
    assert key_problem("seed.x") is not None  # nothing lies below a number


def test_sweeps_group_selections_and_hydras_own_keys_pass():
    assert (
        override_problems(
            [
                "+experiment=rvm1",
                "task=pose6",
                "+search=rvm1_optuna",
                "hydra/launcher=local_parallel",
                "hydra.launcher.n_jobs=2",
                "hydra.sweep.dir=/tmp/x",
                "seed=0,1,2",
                "selection.lam=choice(5,10)",
                "creation.committee=null",
                "task.params.max_rotation_deg=20",
            ]
        )
        == []
    )
    assert override_problems(["+experimnt=rvm1"]) == ["experimnt: no such setting; did you mean experiment?"]


# ------------------------------------------------------------------------------- Ctrl-C
def _interrupt(monkeypatch, cls, name: str, before: bool, step: int = 3) -> None:
    """Ctrl-C in step ``step`` just before or after ``cls.name`` runs (the learner's step is read off the
    learner; RunLogger.log's off its record)."""
    original = getattr(cls, name)

    def patched(self, *args, **kwargs):
        at = (args[0]["step"] if cls is RunLogger else (args[0] if cls is Checkpointer else self).step) == step
        if at and before:
            raise KeyboardInterrupt
        out = original(self, *args, **kwargs)
        if at:
            raise KeyboardInterrupt
        return out

    monkeypatch.setattr(cls, name, patched)


@pytest.mark.parametrize(
    "cls, name, before",
    [
        (SelfTeacher, "_select", False),  # D and the counts have changed: mid-step
        (RunLogger, "log", False),  # the step's record is in metrics.jsonl, its checkpoint not yet kept
        (Checkpointer, "keep", True),  # the same, a moment later
        (Checkpointer, "keep", False),  # the step kept: the run stops there
    ],
    ids=["after_selection", "after_logging", "before_checkpoint", "after_checkpoint"],
)
def test_a_ctrl_c_d_runs_summary_and_metrics_agree_with_its_checkpoint(tmp_path, monkeypatch, cls, name, before):
    run = tmp_path / "run"
    _interrupt(monkeypatch, cls, name, before)
    summary = run_experiment(tiny(6), run)
    written = json.loads((run / "summary.json").read_text())
    state = load_checkpoint(run).learner
    assert written["stop_reason"] == summary["stop_reason"] == "interrupted"
    assert written["steps"] == written["checkpoint_step"] == state["step"] in (2, 3)
    counts = state["counts"]
    assert (written["queries"], written["labelled"], written["unreachable"]) == (
        counts["queries"],
        counts["labelled"],
        counts["unreachable"],
    )
    assert written["train_size"] == len(state["train"]["positions"])
    assert written["evaluated_step"] == state["history"][-1]["step"]
    # metrics.jsonl ends at the checkpoint's step too: no record of a step the run no longer holds
    assert (
        [r["step"] for r in records(run)] == [r["step"] for r in state["history"]] == list(range(1, state["step"] + 1))
    )
