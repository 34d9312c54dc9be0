"""The Hydra configs compose into typed settings, and bad keys or values fail before anything runs."""

from __future__ import annotations

import dataclasses
import shutil
import typing
from pathlib import Path

import pytest
import yaml
from helpers import composed, slow_except
from hydra import compose, initialize_config_dir
from hydra.errors import HydraException

from selfteach import cli as config_module
from selfteach.cli import CONFIG_DIR, compose_settings, register_configs, to_settings
from selfteach.config.settings import (
    AdaptationSettings,
    CreationSettings,
    DevelopmentSettings,
    ExperimentSettings,
    SelectionSettings,
)

EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "experiment").glob("*.yaml"))
# make test-fast composes these: the main job, a child of it, a child of a child, the test budget, another task
REPRESENTATIVE = ("rvm1", "rvm1_real", "rvm1_random", "smoke", "spirals")


def _type_errors(obj: object, path: str = "") -> list[str]:
    """List the fields of a settings dataclass (recursively) whose value does not match its annotation."""
    errors = []
    hints = typing.get_type_hints(type(obj))
    for f in dataclasses.fields(obj):
        value, key = getattr(obj, f.name), f"{path}{f.name}"
        errors += _value_errors(value, hints[f.name], key)
    return errors


def _value_errors(value: object, hint: object, key: str) -> list[str]:
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is typing.Union:  # Optional[X]
        if value is None and type(None) in args:
            return []
        (inner,) = [a for a in args if a is not type(None)]
        return _value_errors(value, inner, key)
    if origin in (list, list):
        if not isinstance(value, list):
            return [f"{key}: {type(value).__name__} is not a list"]
        return [e for i, v in enumerate(value) for e in _value_errors(v, args[0], f"{key}[{i}]")]
    if origin in (dict, dict):  # a task's own settings: free-form, keys are names
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            return [f"{key}: {type(value).__name__} is not a dict of names"]
        return []
    if hint is typing.Any:
        return []
    if dataclasses.is_dataclass(hint):
        if type(value) is not hint:
            return [f"{key}: {type(value).__name__} is not {hint.__name__}"]
        return _type_errors(value, f"{key}.")
    if type(value) is not hint:  # exact: a bool is not an int here, an int is not a float
        return [f"{key}: {value!r} is {type(value).__name__}, not {hint.__name__}"]
    return []


def _messages(exc: BaseException) -> str:
    """All messages along an exception's chain (hydra wraps the omegaconf error that names the key)."""
    parts = []
    while exc is not None:
        parts.append(str(exc))
        exc = exc.__cause__ or exc.__context__
    return "\n".join(parts)


def test_checker_catches_a_wrong_type():
    bad = ExperimentSettings(selection=SelectionSettings(lam="5"))  # type: ignore[arg-type]
    assert _type_errors(bad) == ["selection.lam: '5' is str, not int"]


def test_defaults_compose_to_the_settings_defaults():
    # The group files spell out the dataclass defaults; this keeps the two in step.
    assert composed() == ExperimentSettings()


@pytest.mark.parametrize("experiment", slow_except(EXPERIMENTS, *REPRESENTATIVE))
def test_every_experiment_composes_to_typed_settings(experiment):
    settings = composed(f"+experiment={experiment}")
    assert type(settings) is ExperimentSettings
    assert _type_errors(settings) == []
    assert settings.name == experiment


def test_experiments_are_found():
    assert {"rvm1", "rvm1_real", "smoke"} <= set(EXPERIMENTS)


def _merge(base: dict, changes: dict) -> dict:
    """``base`` with ``changes`` written over it, nested dicts merged key by key (as Hydra merges a file)."""
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _defaults(name: str, configs: Path = CONFIG_DIR) -> list:
    return (yaml.safe_load((configs / "experiment" / f"{name}.yaml").read_text()) or {}).get("defaults", [])


def _experiment_file(name: str, configs: Path = CONFIG_DIR) -> tuple[str | None, dict]:
    """The experiment an experiment file extends (None: the primary config) and the values it sets."""
    data = yaml.safe_load((configs / "experiment" / f"{name}.yaml").read_text()) or {}
    parents = [d for d in data.pop("defaults", []) if d != "_self_" and not isinstance(d, dict)]
    assert all(isinstance(d, str) and d.startswith("/experiment/") for d in parents), parents
    return ",".join(d.removeprefix("/experiment/") for d in parents) or None, data


@pytest.mark.parametrize("experiment", slow_except(EXPERIMENTS, *REPRESENTATIVE))
def test_an_experiment_is_its_parent_with_its_own_values_on_top(experiment):
    # Composition, not the values: the file's keys land at the top level (@package _global_), win over
    # the experiment it extends (`_self_` after it) and over the group defaults, and change nothing else.
    parent, own = _experiment_file(experiment)
    # Group options the file chooses (`- override /adaptation: lbfgs`) are part of its base, and so are the
    # option files it adds (`- /learner: deep_5000`, @package _global_, after the experiment it extends).
    groups = [
        f"{k.removeprefix('override /')}={v}" if k.startswith("override /") else f"+{k.removeprefix('/')}={v}"
        for d in _defaults(experiment)
        if isinstance(d, dict)
        for k, v in d.items()
    ]
    base = composed(*([f"+experiment=[{parent}]"] if parent else []), *groups)  # parents in order
    expected = _merge(dataclasses.asdict(base), own)
    assert dataclasses.asdict(composed(f"+experiment={experiment}")) == expected


@pytest.mark.slow
def test_experiments_extend_rvm1_and_keep_what_they_do_not_set():
    def extends_rvm1(e):
        parents = (_experiment_file(e)[0] or "").split(",")
        return "rvm1" in parents or any(p and extends_rvm1(p) for p in parents)

    children = [e for e in EXPERIMENTS if extends_rvm1(e)]
    assert len(children) >= 6
    rvm1 = composed("+experiment=rvm1")
    plain = composed()
    for child in children:
        s = composed(f"+experiment={child}")
        # rvm1's own choice (development.max_stages_per_step: 1, not the group default) is inherited
        # by every child that does not set it.
        if "max_stages_per_step" not in _experiment_file(child)[1].get("development", {}):
            assert (
                s.development.max_stages_per_step
                == rvm1.development.max_stages_per_step
                != plain.development.max_stages_per_step
            )


def test_an_override_of_a_key_the_parent_sets_reaches_the_child():
    # rvm1 sets development.nu; rvm1_real extends rvm1 and does not: an override still wins in the child.
    assert "nu" not in _experiment_file("rvm1_real")[1].get("development", {})
    assert compose_settings(["+experiment=rvm1_real", "development.nu=2"]).development.nu == 2
    # ... and one given before +experiment wins too: Hydra applies command-line values last.
    assert compose_settings(["development.nu=2", "+experiment=rvm1_real"]).development.nu == 2


def test_an_experiment_file_without_the_global_package_header_fails(config_copy):
    # Without `# @package _global_` its keys would land under `experiment.`, which the schema refuses.
    (config_copy / "experiment" / "headless.yaml").write_text("selection:\n  lam: 3\n")
    register_configs()
    with initialize_config_dir(config_dir=str(config_copy), version_base="1.3"):
        with pytest.raises(Exception) as info:
            to_settings(compose(config_name="config", overrides=["+experiment=headless"]))
    assert "experiment" in _messages(info.value)


def test_an_experiment_with_a_misspelled_key_fails_naming_it(config_copy):
    (config_copy / "experiment" / "typo.yaml").write_text("# @package _global_\nselection:\n  lamda: 3\n")
    register_configs()
    with initialize_config_dir(config_dir=str(config_copy), version_base="1.3"):
        with pytest.raises(Exception) as info:
            to_settings(compose(config_name="config", overrides=["+experiment=typo"]))
    assert "lamda" in _messages(info.value)


def test_an_unknown_experiment_lists_the_ones_there_are():
    with pytest.raises(HydraException) as info:
        compose_settings(["+experiment=rvm2"])
    assert "rvm2" in str(info.value) and all(e in str(info.value) for e in ("rvm1", "smoke"))


def test_command_line_overrides_take_effect():
    s = compose_settings(
        [
            "selection.lam=10",
            "development.nu=3",
            "creation.mu=0.1",
            "adaptation.learning_rate=0.5",
            "adaptation.momentum=0.8",
            "development.interval=25",
            "development.tolerance=1e-3",
            "adaptation.precision=0.05",
            "task.teacher.tolerance=2e-3",
            "seed=7",
            "device=cpu",
        ]
    )
    assert s.selection.lam == 10
    assert s.development.nu == 3
    assert s.creation.mu == 0.1
    assert s.adaptation.learning_rate == 0.5
    assert s.adaptation.momentum == 0.8
    assert s.development.interval == 25
    assert s.development.tolerance == 1e-3
    assert s.adaptation.precision == 0.05
    assert s.task.teacher.tolerance == 2e-3
    assert (s.seed, s.device) == (7, "cpu")
    assert _type_errors(s) == []


def test_overrides_beat_the_experiment():
    s = compose_settings(["+experiment=rvm1", "development.nu=3", "name=mine"])
    assert (s.development.nu, s.name) == (3, "mine")


@pytest.mark.parametrize(
    "group, option, expected",
    [
        ("adaptation", "per_pattern", AdaptationSettings(learning_rate=0.3, batch_size=1)),
        ("development", "off", DevelopmentSettings(enabled=False)),
        ("selection", "random", SelectionSettings(strategy="random")),
        ("creation", "every_step", CreationSettings(schedule="every_step")),
    ],
)
def test_group_options_change_only_what_they_say(group, option, expected):
    s = compose_settings([f"{group}={option}"])
    assert getattr(s, group) == expected
    setattr(s, group, getattr(ExperimentSettings(), group))
    assert s == ExperimentSettings()


@pytest.mark.parametrize(
    "override",
    [
        "selection.lamda=3",
        "+selection.lamda=3",
        "++selection.lamda=3",
        "+lamda=3",
        "task.teacher.tolerence=1e-3",
    ],
)
def test_a_misspelled_key_fails(override):
    with pytest.raises(Exception, match="lamda|tolerence"):
        compose_settings([override])


@pytest.mark.parametrize(
    "override, key",
    [
        ("selection.lam=abc", "selection.lam"),
        ("adaptation.learning_rate=fast", "adaptation.learning_rate"),
        ("development.enabled=maybe", "development.enabled"),
        ("network.hidden=[a]", "network.hidden"),
    ],
)
def test_a_wrong_type_fails_naming_the_key(override, key):
    with pytest.raises(Exception) as info:
        compose_settings([override])
    assert key in _messages(info.value)


@pytest.mark.parametrize("override", ["network=nope", "+experiment=nope"])
def test_an_unknown_group_option_fails(override):
    with pytest.raises(HydraException, match="nope"):
        compose_settings([override])


@pytest.fixture
def config_copy(tmp_path):
    """A copy of configs/ that a test may add bad option files to."""
    return Path(shutil.copytree(CONFIG_DIR, tmp_path / "configs"))


@pytest.mark.parametrize(
    "text, key",
    [
        ("defaults:\n  - base_selection\n\nlamda: 3\n", "lamda"),
        ("defaults:\n  - base_selection\n\nlam: many\n", "lam"),
    ],
)
def test_a_bad_group_file_fails_at_composition(config_copy, text, key):
    # The schema in the group's defaults catches mistakes in the YAML itself, not only in overrides.
    (config_copy / "selection" / "bad.yaml").write_text(text)
    register_configs()
    with initialize_config_dir(config_dir=str(config_copy), version_base="1.3"):
        with pytest.raises(Exception) as info:
            compose(config_name="config", overrides=["selection=bad"])
    assert key in _messages(info.value)


def test_register_configs_is_idempotent_and_to_settings_drops_the_hydra_node():
    register_configs()
    register_configs()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["+experiment=smoke"], return_hydra_config=True)
    assert cfg.hydra.job.chdir is False
    assert cfg.hydra.run.dir.startswith("outputs/smoke/")
    assert "seed" not in cfg.hydra.job.config.override_dirname.exclude_keys
    settings = to_settings(cfg)
    assert type(settings) is ExperimentSettings
    assert settings.name == "smoke"


def test_to_settings_validates_an_untyped_config():
    assert to_settings({"selection": {"lam": 7}}).selection.lam == 7
    with pytest.raises(Exception, match="lamda"):
        to_settings({"selection": {"lamda": 7}})


def test_compose_settings_says_when_configs_are_missing(monkeypatch, tmp_path):
    monkeypatch.setattr(config_module, "CONFIG_DIR", tmp_path / "nowhere")
    with pytest.raises(FileNotFoundError, match="nowhere"):
        compose_settings()
