"""Reliability: checkpoints and resume, validation of every input, faults that lose nothing.

Runs are tiny (a 5 x 5 x 5 grid, 100 epochs a step); the tests that start train.py in a subprocess
are marked slow (each pays python, torch and hydra start-up).
"""

from __future__ import annotations

import ast
import io
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from selfteach import load_model
from selfteach.build import build_learner, build_task, seed_everything
from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.nets.adaptation import Adaptation
from selfteach.run.checkpoint import (
    CHECKPOINT_FILE,
    CHECKPOINT_FORMAT,
    CheckpointError,
    checkpoint_bytes,
    load_checkpoint,
    restore_checkpoint,
    resume_settings,
    save_checkpoint,
)
from selfteach.run.experiment import run_experiment
from selfteach.run.files import write_atomically
from selfteach.run.model_io import ModelFileError
from selfteach.run.validation import ConfigError, validate_settings

torch.set_num_threads(1)
from helpers import LBFGS, ROOT, tiny  # noqa: E402

WALL = WALL_CLOCK_KEYS  # wall-clock fields (time/wall, the phase timers): never equal between two runs


def metrics(run_dir: Path) -> list[dict]:
    lines = (run_dir / "metrics.jsonl").read_text().splitlines()
    return [{k: v for k, v in json.loads(line).items() if k not in WALL} for line in lines]


def weights(run_dir: Path) -> dict:
    return torch.load(run_dir / "model.pt", weights_only=True)["network"]["state_dict"]


def same_weights(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def without_wall(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in WALL}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """An uninterrupted tiny run of 6 steps."""
    run = tmp_path_factory.mktemp("reference") / "run"
    run_experiment(tiny(6), run)
    return run


# ------------------------------------------------------------------------------ checkpoints
@pytest.mark.parametrize("optimizer, lr", [("sgd", 0.1), ("adam", 0.01)])
def test_a_restored_learner_continues_exactly(optimizer, lr, tmp_path):
    # Growth every 10 epochs, so the network and the optimizer state change shape before the save.
    s = tiny(
        adaptation__optimizer=optimizer,
        adaptation__learning_rate=lr,
        development__interval=10,
        development__tolerance=1.0,
        network__max_hidden=30,
    )
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    for _ in range(3):
        learner.run_step()
    assert learner.network.hidden_sizes[0] > 1  # it grew
    path = save_checkpoint(tmp_path / CHECKPOINT_FILE, learner, s)

    other = build_learner(s, build_task(s), seed_everything(s.seed + 1, 1))  # a different start
    restore_checkpoint(other, load_checkpoint(tmp_path))
    assert other.network.generator is other.generator  # later growth draws from the run's generator
    for p, q in zip(learner.network.parameters(), other.network.parameters()):
        assert torch.equal(p, q)
    # Optimizer state sits on the rebuilt network's Parameters, shaped like them, equal to the original.
    for group in other.optimizer.param_groups:
        assert all(any(p is q for q in other.network.parameters()) for p in group["params"])
    for p, q in zip(learner.network.parameters(), other.network.parameters()):
        for key, value in learner.optimizer.state[p].items():
            assert torch.equal(value, other.optimizer.state[q][key]), key
            if value.ndim:
                assert other.optimizer.state[q][key].shape == q.shape
    for name in ("positions", "values", "inputs", "targets", "generation"):
        assert torch.equal(getattr(learner.training_set, name), getattr(other.training_set, name))
        assert torch.equal(getattr(learner.candidates, name), getattr(other.candidates, name))
    # the generations are the steps' (selected in step 3, bred in step 1), not all 0
    assert learner.training_set.generation[-1] == 3 and learner.candidates.generation.min() >= 1
    assert (learner.counts, learner.step, learner.epochs, learner.weight_updates) == (
        other.counts,
        other.step,
        other.epochs,
        other.weight_updates,
    )
    assert learner.history == other.history
    assert torch.equal(learner.generator.get_state(), other.generator.get_state())

    for _ in range(2):  # the next steps, growth included, are the same
        a, b = learner.run_step(), other.run_step()
        assert without_wall(a) == without_wall(b)
    assert other.network.hidden_sizes == learner.network.hidden_sizes
    assert os.path.getsize(path) > 0


def test_run_of_k_steps_resumed_for_k_more_equals_a_run_of_2k(reference, tmp_path):
    run = tmp_path / "run"
    s = tiny(3)
    s.logging.tensorboard = True  # exercises the purge of what a resumed run logs again
    first = run_experiment(s, run)
    assert (first["steps"], first["stop_reason"]) == (3, "max_steps")
    assert load_checkpoint(run).step == 3
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    summary = run_experiment(again, run)
    assert (summary["steps"], summary["stop_reason"]) == (6, "max_steps")
    assert metrics(run) == metrics(reference)
    assert same_weights(weights(run), weights(reference))
    assert (run / "training_set.json").read_text() == (reference / "training_set.json").read_text()
    ref_summary = json.loads((reference / "summary.json").read_text())
    assert without_wall(json.loads((run / "summary.json").read_text())) == without_wall(ref_summary)
    assert load_checkpoint(run).step == 6


@pytest.mark.parametrize("optimizer", ["lbfgs", "lm"])
def test_an_lbfgs_run_resumed_is_bit_identical_to_one_run_through(tmp_path, optimizer):
    """L-BFGS and LM keep no optimizer state between phases: weights, D and the RNG are all a resume needs."""
    lbfgs = {**LBFGS, "adaptation__optimizer": optimizer}
    through = run_experiment(tiny(6, **lbfgs), tmp_path / "through")
    assert through["hidden"] > 1  # it grew on convergence, so shapes changed between the halves
    run = tmp_path / "halves"
    run_experiment(tiny(3, **lbfgs), run)
    assert load_checkpoint(run).learner["optimizer"] == {}
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    summary = run_experiment(again, run)
    assert metrics(run) == metrics(tmp_path / "through")
    assert same_weights(weights(run), weights(tmp_path / "through"))
    assert without_wall(summary) == without_wall(through)
    assert weights(run)["layers.0.weight"].dtype == torch.float64  # network.dtype auto: float64 for lbfgs and lm


def test_the_same_seed_gives_the_same_run(reference, tmp_path):
    run_experiment(tiny(6), tmp_path / "same")
    assert metrics(tmp_path / "same") == metrics(reference)
    assert same_weights(weights(tmp_path / "same"), weights(reference))
    run_experiment(tiny(6, seed=1), tmp_path / "other")  # the comparison can fail
    assert metrics(tmp_path / "other") != metrics(reference)


def test_resuming_a_finished_run_does_nothing(reference, tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(2), run)
    before = metrics(run)
    summary = run_experiment(ExperimentSettings(resume=str(run)), run)  # its own budget: spent
    assert (summary["steps"], summary["stop_reason"]) == (2, "max_steps")
    assert metrics(run) == before


def test_resume_keeps_the_saved_settings_and_refuses_changes(tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(1), run)
    saved = load_checkpoint(run).settings
    asked = ExperimentSettings(resume=str(run), seed=5)
    asked.selection.lam = 7
    asked.stopping.max_steps = 9
    with pytest.raises(ConfigError) as info:
        resume_settings(saved, asked)
    text = str(info.value)
    assert "seed: 5 given, the run was made with 0" in text and "selection.lam: 7" in text
    assert "max_steps" not in text  # budgets may change
    asked = ExperimentSettings(resume=str(run))
    asked.stopping.max_steps = 9
    merged = resume_settings(saved, asked)
    assert merged.stopping.max_steps == 9 and merged.task.input_code.units == 4  # the rest is the saved run's
    assert saved.stopping.max_steps == 1  # not mutated
    with pytest.raises(ConfigError, match="seed"):
        run_experiment(ExperimentSettings(resume=str(run), seed=5), run)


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
    return {k: v for k, v in record.items() if k not in WALL and v == v}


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


# ----------------------------------------------------------------------------------- faults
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
    assert metrics(run) == metrics(reference)[:2]
    monkeypatch.undo()  # resuming repeats the failed step, now healthy, and catches up with the reference
    again = ExperimentSettings(resume=str(run))
    assert run_experiment(again, run)["steps"] == 6
    assert metrics(run) == metrics(reference)


def test_ctrl_c_stops_cleanly_at_the_last_completed_step(reference, tmp_path, monkeypatch):
    run = tmp_path / "run"
    _poison_on_call(monkeypatch, 4, "interrupt")
    summary = run_experiment(tiny(6), run)
    assert summary["stop_reason"] == "interrupted"
    assert summary["steps"] == summary["checkpoint_step"] == load_checkpoint(run).step == 3
    assert json.loads((run / "summary.json").read_text())["stop_reason"] == "interrupted"
    monkeypatch.undo()
    run_experiment(ExperimentSettings(resume=str(run)), run)
    assert metrics(run) == metrics(reference)
    assert same_weights(weights(run), weights(reference))


def test_unreachable_targets_are_counted_never_labelled():
    s = tiny(4)
    task = build_task(s)
    learner = build_learner(s, task, seed_everything(s.seed, 1))
    learner.run()
    c = learner.counts
    assert c.unreachable > 0  # the box holds points the arm cannot reach (43 of 125 on the grid)
    assert c.queries == c.labelled + c.unreachable
    assert len(learner.rejected) == c.unreachable
    for examples in (learner.training_set, learner.candidates):
        assert torch.isfinite(examples.angles).all()
        reached = task.teacher.forward(examples.angles.double())
        assert ((reached - examples.positions.double()).norm(dim=1) <= task.teacher.tolerance + 1e-6).all()
    from selfteach.search.genetics import rows_in

    assert not rows_in(learner.rejected, learner.training_set.inputs).any()
    assert not rows_in(learner.rejected, learner.candidates.inputs).any()
    _, reachable = task.teacher.label(task.input_code.decode(learner.rejected).double())
    assert not reachable.any()


def test_a_candidate_set_that_cannot_be_refilled_ends_the_run_as_exhausted(tmp_path):
    # Thermometer 1 unit per coordinate: 8 grid points, 4 reachable; the GA runs out in a few steps.
    s = tiny(50)
    s.task.input_code = CodeSettings("thermometer", 1)
    summary = run_experiment(s, tmp_path / "run")
    assert summary["stop_reason"] == "exhausted"
    assert summary["steps"] < 50
    assert summary["train_size"] + summary["candidates"] <= summary["grid_reachable"] == 4
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["stop_reason"] == "exhausted"
    assert load_checkpoint(tmp_path / "run").step == summary["steps"]


# ------------------------------------------------------------------------------- validation
def test_the_defaults_and_every_experiment_are_valid():
    from selfteach.cli import CONFIG_DIR, compose_settings

    validate_settings(ExperimentSettings())
    for path in sorted((CONFIG_DIR / "experiment").glob("*.yaml")):
        validate_settings(compose_settings([f"+experiment={path.stem}"]))


BAD = [
    ("selection__lam", 0, "selection.lam: must be an integer >= 1, got 0"),
    ("development__nu", 0, "development.nu: must be an integer >= 1"),
    ("development__max_stages_per_step", 0, "development.max_stages_per_step: must be an integer >= 1"),
    ("creation__mu", 1.5, "creation.mu: must be a finite number in [0, 1], got 1.5"),
    ("creation__mu", -0.1, "creation.mu"),
    ("development__tolerance", 0.0, "development.tolerance: must be a finite number > 0"),
    ("task__teacher__tolerance", -1e-3, "task.teacher.tolerance: must be a finite number > 0"),
    ("task__teacher__rotation_tolerance", math.nan, "task.teacher.rotation_tolerance"),
    ("adaptation__learning_rate", 0.0, "adaptation.learning_rate: must be a finite number > 0"),
    ("adaptation__learning_rate", math.inf, "adaptation.learning_rate"),
    ("adaptation__momentum", 1.0, "adaptation.momentum: must be a finite number in [0, 1)"),
    ("adaptation__momentum", -0.5, "adaptation.momentum"),
    ("adaptation__precision", 1.0, "adaptation.precision: must be a finite number in (0, 1)"),
    ("adaptation__optimizer", "rmsprop", "adaptation.optimizer: must be one of sgd, adam, lbfgs, lm; got 'rmsprop'"),
    (
        "task__workspace_low",
        [0.4, -0.24, 0.0],
        "low must be <= high on every axis (equal: a fixed axis, no input), got x: 0.4 > 0.36",
    ),
    ("task__workspace_low", [0.36, 0.24, 0.36], "at least one axis must have low < high"),
    ("task__teacher__end_yaw", 0.5, "task.teacher.end_yaw: hand_down and end_yaw are two orientation rules"),
    ("task__teacher__end_yaw", math.inf, "task.teacher.end_yaw: must be a finite number"),
    ("task__workspace_high", [0.36, 0.24], "task.workspace_high: must have 3 values"),
    ("task__input_code", CodeSettings("thermometer", 0), "task.input_code.units: must be an integer in [1, 1024]"),
    ("task__input_code", CodeSettings("binary", 63), "task.input_code.units"),
    ("task__input_code", CodeSettings("binary", 10), "grid points; at most 1,000,000"),
    (
        "task__input_code",
        CodeSettings("morse", 4),
        "task.input_code.kind: must be one of binary, gray, thermometer, real",
    ),
    ("task__output_code", CodeSettings("real", 1, None), "levels is required for a real code"),
    ("task__output_code", CodeSettings("thermometer", 6, 9), "has levels=7, got levels=9"),
    ("seed_examples", 0, "seed_examples: must be an integer >= 1"),
    ("selection__strategy", "best", "selection.strategy: must be one of criticality, random, igs"),
    ("creation__source", "oracle", "creation.source: must be one of genetic, pool"),
    ("creation__schedule", "sometimes", "creation.schedule: must be one of when_needed, every_step"),
    ("creation__reproductivity", "class_balanced", "needs a task with categories"),
    ("method", "active", "method: must be one of incremental, passive"),
    ("device", "cuda", "device: must be 'cpu' (this version runs on the CPU only)"),
    ("network__hidden", [], "network.hidden: must be a non-empty list"),
    ("network__max_hidden", 0, "network.max_hidden"),
    ("development__layer", 1, "development.layer: must index a hidden layer in [0, 0]"),
    ("stopping__max_steps", 0, "stopping.max_steps"),
    ("stopping__target_g", math.nan, "stopping.target_g"),
    ("task__teacher__urdf", "urdf/nope.urdf", "task.teacher.urdf: file not found: 'urdf/nope.urdf'"),
    ("task__teacher__end_link", "hand", "task.teacher.end_link: end link 'hand' is not a link of URDF"),
    ("task__teacher__joints", ["waist", "shoulder", "elbow", "wrist"], "['wrist'] are not joints of the chain"),
    ("task__teacher__joints", ["waist", "waist"], "names a joint twice"),
    ("task__teacher__home", [0.0, 0.6, -1.2], "task.teacher.home: must have one angle per joint of the chain (5"),
    ("task__teacher__home", [0.0, 3.0, -1.2, -0.97, 0.0], "puts joints beyond their limits"),
    ("selection__lam", "5", "selection.lam: must be an integer >= 1, got '5'"),
    ("resume", "/nowhere/at/all", "resume: no run directory '/nowhere/at/all'"),
]


@pytest.mark.parametrize("key, value, message", BAD, ids=[f"{k}={v!r}" for k, v, _ in BAD])
def test_a_bad_setting_is_named_with_its_range(key, value, message):
    with pytest.raises(ConfigError) as info:
        validate_settings(tiny(**{key: value}))
    assert message in str(info.value)
    assert len(info.value.problems) >= 1


def test_every_problem_is_listed_at_once_before_any_work(tmp_path):
    s = tiny(selection__lam=0, development__nu=0, creation__mu=2.0, adaptation__momentum=1.0)
    with pytest.raises(ConfigError) as info:
        run_experiment(s, tmp_path / "run")
    assert [p.split(":")[0] for p in info.value.problems] == [
        "adaptation.momentum",
        "development.nu",
        "selection.lam",
        "creation.mu",
    ]
    assert not (tmp_path / "run").exists()  # nothing ran
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "text, message",
    [
        ("<robot name='r'><link name='a'/>", "malformed URDF"),
        ("<robot name='r'></robot>", "it defines no <link>"),
        ("<sdf/>", "the root element is <sdf>"),
    ],
)
def test_a_broken_urdf_is_named(tmp_path, text, message):
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(text)
    with pytest.raises(ConfigError) as info:
        validate_settings(tiny(task__teacher__urdf=str(urdf)))
    assert message in str(info.value) and str(urdf) in str(info.value)


# ---------------------------------------------------------------------------- trained models
@pytest.fixture(scope="module")
def model(reference):
    return load_model(reference)


@pytest.mark.parametrize(
    "positions, message",
    [
        (torch.tensor([0.25, 0.05, 0.15]), "must have shape (N, 3) in metres, got (3,)"),
        (torch.rand(2, 2), "got (2, 2)"),
        (torch.rand(1, 2, 3), "got (1, 2, 3)"),
        (torch.tensor([[math.nan, 0.0, 0.1]]), "NaN or infinite values (rows [0]"),
        (torch.tensor([[0.2, 0.0, 0.1], [0.2, math.inf, 0.1]]), "NaN or infinite values (rows [1]"),
        (torch.tensor([[0.25, 0.05, 0.15], [1.0, 0.0, 0.1]]), "outside the workspace box"),
        ([[0.25, 0.05, 0.15], [1.0]], "array of numbers in metres"),
        ("abc", "array of numbers in metres, got str"),
        (None, "got NoneType"),
        (torch.tensor([[True, False, True]]), "real numbers in metres, got dtype torch.bool"),
        (torch.tensor([[0.25 + 1j, 0.05, 0.15]]), "complex64"),
    ],
)
def test_predict_rejects_bad_input_clearly(model, positions, message):
    with pytest.raises(ValueError) as info:
        model.predict(positions)
    assert message in str(info.value)


def test_predict_flags_or_clamps_rows_outside_the_box(model):
    inside = [0.25, 0.05, 0.15]
    p = torch.tensor([inside, [1.0, 0.0, 0.1], [math.nan, 0.0, 0.1], [0.2, -math.inf, 0.1]])
    flags = model.inside(p)
    assert flags.tolist() == [True, False, False, False]
    nan = model.predict(p, outside="nan")
    assert nan.shape == (4, 4)
    assert torch.isfinite(nan[0]).all() and torch.isnan(nan[1:]).all()
    assert torch.equal(nan[0], model.predict(p[:1])[0])  # the good row is answered as on its own
    clamped = model.predict(p[:2], outside="clamp")
    assert torch.equal(clamped[1], model.predict(torch.tensor([[0.36, 0.0, 0.1]]))[0])
    with pytest.raises(ValueError, match="NaN"):
        model.predict(p, outside="clamp")
    with pytest.raises(ValueError, match="outside must be"):
        model.predict(p[:1], outside="ignore")
    assert model.predict(torch.zeros(0, 3)).shape == (0, 4)
    assert model.predict([inside]).shape == (1, 4)  # lists are fine


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: None, "no model file at"),
        (lambda p: p.write_text("hello"), "not a readable model file"),
        (lambda p: torch.save({"format": "other"}, p), "not a selfteach model file"),
        (lambda p: torch.save({"format": "selfteach-model/1", "network": {}}, p), "damaged selfteach model"),
    ],
)
def test_load_model_names_a_missing_or_foreign_file(tmp_path, make, message):
    path = tmp_path / "model.pt"
    make(path)
    with pytest.raises(ModelFileError, match=message) as info:
        load_model(path)
    assert str(path) in str(info.value)


def test_load_model_names_a_truncated_file(reference, tmp_path):
    data = (reference / "model.pt").read_bytes()
    (tmp_path / "model.pt").write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelFileError, match="truncated or foreign"):
        load_model(tmp_path)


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
    assert [r["step"] for r in metrics(run)] == list(range(1, 9))  # no step lost or repeated
    assert metrics(run) == metrics(smoke_reference)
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
    assert metrics(run) == metrics(smoke_reference)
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


PACKAGE = ROOT / "selfteach"


def _module_name(path: Path) -> str:
    """The dotted name below ``selfteach`` of a module file: ``search.creation``, ``learner``, ``tasks``."""
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_imports(path: Path) -> set[tuple[str, str]]:
    """(module, name) of every selfteach import of a module, at any depth of its code (function-level too);
    module is the dotted name below selfteach, name the imported name ('' for ``import selfteach.x``)."""
    here = _module_name(path).split(".") if _module_name(path) else []
    package = here if path.name == "__init__.py" else here[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            elif (node.module or "").startswith("selfteach."):
                module = node.module[len("selfteach.") :]
            else:
                continue
            for alias in node.names:
                submodule = f"{module}.{alias.name}".strip(".")
                if (PACKAGE / (submodule.replace(".", "/") + ".py")).is_file() or (
                    PACKAGE / submodule.replace(".", "/")
                ).is_dir():
                    found.add((submodule, ""))  # from .config import ranges: the module itself
                else:
                    found.add((module, alias.name))
        elif isinstance(node, ast.Import):
            found.update((a.name[len("selfteach.") :], "") for a in node.names if a.name.startswith("selfteach."))
    return found


# The layers, bottom to top: a module imports only from its own layer or the ones below it.
LAYERS = {
    "config": 0,
    "figures": 0,
    "tasks": 1,
    "nets": 2,
    "search": 3,
    "learner": 4,
    "build": 4,
    "run": 5,
    "analysis": 6,
    "cli": 7,
    "": 8,
    "__main__": 8,
    "compare": 8,
    "peers": 8,
}


def _layer(module: str) -> int:
    return LAYERS[module.split(".")[0]]


LIBRARY_FILES = sorted(PACKAGE.rglob("*.py"))


def test_no_two_modules_import_each_other():
    graph = {_module_name(p): {m for m, _ in _package_imports(p)} for p in LIBRARY_FILES}
    circles = sorted((a, b) for a in graph for b in graph[a] if a < b and a in graph.get(b, ()))
    assert not circles, circles


def test_imports_run_down_the_layers():
    upward = sorted(
        (_module_name(p), m)
        for p in LIBRARY_FILES
        for m, _ in _package_imports(p)
        if m and _layer(m) > _layer(_module_name(p))
    )
    assert not upward, upward


def test_no_module_imports_another_modules_private_name():
    private = sorted(
        (_module_name(p), m, n)
        for p in LIBRARY_FILES
        for m, n in _package_imports(p)
        if n.startswith("_") and m != _module_name(p)
    )
    assert not private, private


def test_every_package_module_has_a_layer():
    assert all(_module_name(p).split(".")[0] in LAYERS for p in LIBRARY_FILES)


# Plain file writes the library is allowed, and why: everything else goes through run/files.py's write_atomically.
PLAIN_WRITES = {
    # metrics.jsonl, a line per step as the run goes (a crash cuts at most the last line; a resume rewrites
    # the file from the checkpoint, run/files.py's write_metrics)
    ("run/logger.py", "open"),
    # a run's PNG figures (figures.py is below run/ and cannot import it); drawn from the run files, never read
    ("figures.py", "savefig"),
}


def _file_writes(path: Path) -> list[tuple[str, int]]:
    """(what, line) of every call in a module that writes a file in place rather than through write_atomically:
    Path.write_text/write_bytes, open()/Path.open() for writing, os.replace/os.rename/Path.rename,
    tempfile, torch.save/savefig/OmegaConf.save into anything but an io.BytesIO made in the module."""
    tree = ast.parse(path.read_text())
    buffers = {
        t.id
        for node in ast.walk(tree)
        if isinstance(node, ast.Assign)
        and isinstance(node.value, ast.Call)
        and ast.unparse(node.value.func).endswith("BytesIO")
        for t in node.targets
        if isinstance(t, ast.Name)
    }
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = ast.unparse(node.func)
        name = func.rsplit(".", 1)[-1]
        if name in ("write_text", "write_bytes", "rename", "replace") and (name != "replace" or func == "os.replace"):
            found.append((name, node.lineno))
        elif func.startswith("tempfile."):
            found.append(("tempfile", node.lineno))
        elif name == "open" and func in ("open", "os.open", "io.open") or func.endswith(".open"):
            modes = [a for a in node.args[1 if func in ("open", "io.open") else 0 :][:1]]
            modes += [k.value for k in node.keywords if k.arg in ("mode", "flags")]
            text = " ".join(ast.unparse(m) for m in modes)
            if func == "os.open" and "O_RDONLY" in text and "O_WRONLY" not in text:
                continue
            if any(c in text for c in "wax+") or "O_W" in text or "O_CREAT" in text:
                found.append(("open", node.lineno))
        elif name in ("save", "savefig", "dump"):
            target = node.args[0] if name == "savefig" and node.args else (node.args[1] if len(node.args) > 1 else None)
            if target is None or not (isinstance(target, ast.Name) and target.id in buffers):
                found.append((name, node.lineno))
    return sorted(found, key=lambda f: f[1])


def test_every_library_file_write_goes_through_the_one_atomic_helper():
    offenders = [
        (str(p.relative_to(PACKAGE)), what, line)
        for p in LIBRARY_FILES
        if p.name != "files.py"
        for what, line in _file_writes(p)
        if (str(p.relative_to(PACKAGE)), what) not in PLAIN_WRITES
    ]
    assert not offenders, offenders


def test_the_file_write_finder_sees_plain_writes(tmp_path):
    """The finder above, on the plain writes the peers and the learner made before (they slipped past a grep)."""
    module = tmp_path / "m.py"
    module.write_text(
        "import io, json, os, torch\n"
        "(run_dir / 'summary.json').write_text(json.dumps(summary))\n"
        "path.write_bytes(b'')\n"
        "with open(path, 'w') as f: pass\n"
        "with path.open('a') as f: pass\n"
        "torch.save(payload, path)\n"
        "fig.savefig(root / 'x.png')\n"
        "os.replace(a, b)\n"
        "buffer = io.BytesIO()\n"
        "torch.save(payload, buffer)\n"
        "fig.savefig(buffer, format='png')\n"
        "json.loads(path.read_text())\n"
        "with open(path) as f: pass\n"
        "s.replace('a', 'b')\n"
    )
    assert [w for w, _ in _file_writes(module)] == [
        "write_text",
        "write_bytes",
        "open",
        "open",
        "save",
        "savefig",
        "replace",
    ]


def test_a_peer_writes_its_run_files_atomically(tmp_path, monkeypatch):
    """The peers' run files go through write_atomically: when the rename fails, no half-written file is left."""
    pytest.importorskip("skactiveml")
    import selfteach.run.files as files
    from selfteach.analysis.peers import peer_settings, peer_task_settings, run_peer

    written = []
    real = files.write_atomically
    monkeypatch.setattr(
        files, "write_atomically", lambda path, data: written.append(Path(path).name) or real(path, data)
    )
    task = ["task.input_code.units=4", "task.offgrid_targets=20"]
    run_peer(peer_settings("skactiveml_random", max_labels=11), peer_task_settings(task), tmp_path / "run")
    assert written == ["config.yaml", "metrics.jsonl", "training_set.json", "summary.json"]
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == sorted(written)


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
