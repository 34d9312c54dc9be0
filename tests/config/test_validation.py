"""Validation: every bad setting is named with its range, every problem listed at once, before any work."""

from __future__ import annotations

import math

import pytest
from helpers import composed, tiny

from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings


@pytest.mark.slow
def test_the_defaults_and_every_experiment_are_valid():
    from selfteach.cli import CONFIG_DIR

    validate_settings(ExperimentSettings())
    for path in sorted((CONFIG_DIR / "experiment").glob("*.yaml")):
        validate_settings(composed(f"+experiment={path.stem}"))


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
    ("task__workspace_high", [0.36, 0.24], "task.workspace_low/high: need one low and one high per coordinate"),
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
