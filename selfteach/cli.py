"""Hydra glue: registers the settings dataclasses as config schemas, turns configs into settings, and
is the ``selfteach-train`` command.

This is the only library module that imports hydra or omegaconf. The schema pattern follows hydra's
``examples/tutorials/structured_configs``: the root schema is stored as ``base_config`` and each
group's schema as ``<group>/base_<group>``; the YAML files under ``configs/`` list their schema in
``defaults``, so a misspelled key or a value of the wrong type fails when the config is composed,
before anything runs. Everything past this module receives an :class:`ExperimentSettings`.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import hydra
from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import OverrideParseException
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import ConfigKeyError

from selfteach.config.errors import ConfigError
from selfteach.config.keys import key_problem
from selfteach.config.resources import config_dir
from selfteach.config.settings import (
    AdaptationSettings,
    CreationSettings,
    DevelopmentSettings,
    ExperimentSettings,
    LoggingSettings,
    NetworkSettings,
    SelectionSettings,
    StoppingSettings,
    TaskSettings,
)

__all__ = [
    "CONFIG_DIR",
    "GROUP_SCHEMAS",
    "register_configs",
    "to_settings",
    "override_problems",
    "compose_settings",
    "train",
]

# The packaged configs/ folder (selfteach.config.resources): the same in a checkout and in an installed wheel.
CONFIG_DIR: Path = config_dir()

# One schema per config group; the group YAML files say `defaults: [base_<group>]`.
GROUP_SCHEMAS: dict[str, type] = {
    "task": TaskSettings,
    "network": NetworkSettings,
    "adaptation": AdaptationSettings,
    "development": DevelopmentSettings,
    "selection": SelectionSettings,
    "creation": CreationSettings,
    "stopping": StoppingSettings,
    "logging": LoggingSettings,
}


def register_configs() -> None:
    """Store the root schema as ``base_config`` and each group's schema as ``base_<group>``.

    Safe to call any number of times: storing the same name again replaces the entry.
    """
    cs = ConfigStore.instance()
    cs.store(name="base_config", node=ExperimentSettings)
    for group, schema in GROUP_SCHEMAS.items():
        cs.store(group=group, name=f"base_{group}", node=schema)


def to_settings(cfg: DictConfig | dict[str, Any]) -> ExperimentSettings:
    """Turn a composed config into :class:`ExperimentSettings`, resolving interpolations.

    A ``hydra`` node (present when composed with ``return_hydra_config=True``) is dropped. The
    config is merged onto the root schema first, so a plain, untyped config is validated too and a
    key the schema does not know raises here even if it slipped past composition.
    """
    if isinstance(cfg, DictConfig):
        cfg = cfg.copy()
        # The hydra node is dropped before resolving: its own interpolations (`${hydra.job.num}`)
        # only resolve inside a running job.
        with open_dict(cfg):
            cfg.pop("hydra", None)
        plain = OmegaConf.to_container(cfg, resolve=True)
    else:
        plain = {k: v for k, v in cfg.items() if k != "hydra"}
    try:
        typed = OmegaConf.merge(OmegaConf.structured(ExperimentSettings), plain)
    except ConfigKeyError as err:  # a config file's key the schema does not know: its nearest known key
        raise ConfigError([key_problem(err.full_key or "") or str(err)], "unknown settings") from None
    settings = OmegaConf.to_object(typed)
    if not isinstance(settings, ExperimentSettings):
        raise TypeError(f"config converted to {type(settings).__name__}, not ExperimentSettings")
    return settings


def _config_groups() -> set[str]:
    """The config groups of configs/ (``task``, ``experiment``, ``search``, ...): a key naming one selects an option."""
    return {p.name for p in CONFIG_DIR.iterdir() if p.is_dir()} if CONFIG_DIR.is_dir() else set()


def override_problems(overrides: Sequence[str]) -> list[str]:
    """One line for each override that names no setting, with the nearest known key:
    ``stoping.max_queries: no such setting; did you mean stopping.max_queries?`` (with or without ``+``).

    Hydra's own keys (``hydra.*``, ``hydra/launcher=...``) and config group selections (``task=pose6``,
    ``+experiment=rvm1``) pass; so does an override Hydra cannot parse, which Hydra then names itself.
    """
    try:
        parsed = OverridesParser.create().parse_overrides(list(overrides))
    except OverrideParseException:
        return []
    groups = _config_groups()
    problems = []
    for override in parsed:
        key = override.key_or_group
        group = key.split("/")[0]
        if group == "hydra" or key.startswith("hydra."):
            continue
        if group in groups and ("/" in key or "." not in key or override.package is not None):
            continue  # a group's option: Hydra names a missing one itself
        problem = key_problem(key, extra=tuple(sorted(groups)))
        if problem is not None:
            problems.append(problem)
    return problems


def compose_settings(overrides: Sequence[str] = (), config_name: str = "config") -> ExperimentSettings:
    """Compose ``configs/<config_name>.yaml`` with command-line style overrides (tests, notebooks).

    Example: ``compose_settings(["+experiment=rvm1", "selection.lam=10"])``.
    """
    if not CONFIG_DIR.is_dir():
        raise FileNotFoundError(
            f"config directory {CONFIG_DIR} not found; selfteach reads the configs/ folder it ships "
            "as package data (reinstall the package)"
        )
    problems = override_problems(overrides)
    if problems:
        raise ConfigError(problems, "unknown settings")
    register_configs()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(config_name=config_name, overrides=list(overrides))
    return to_settings(cfg)


# ------------------------------------------------------------------------------- the command
def _train_job(cfg: DictConfig) -> float:
    """One Hydra job of ``selfteach-train``: compose -> settings -> run directory; returns the objective."""
    from selfteach.run.checkpoint import FAULTS, CheckpointError  # the run machinery, only when a job runs
    from selfteach.run.experiment import run_experiment
    from selfteach.run.files import CONFIG_FILE, write_atomically
    from selfteach.run.logger import headline
    from selfteach.run.validation import ConfigError

    try:
        settings = to_settings(cfg)  # typed: a misspelled key or a bad type fails here, before any work
    except ConfigError as err:
        raise SystemExit("error: " + "\n".join(err.problems)) from None
    # resume=<run dir> goes on in that directory, with the settings saved there (README "Resuming and faults").
    run_dir = settings.resume or HydraConfig.get().runtime.output_dir
    if not settings.resume:
        write_atomically(Path(run_dir) / CONFIG_FILE, OmegaConf.to_yaml(cfg, resolve=True))
    try:
        summary = run_experiment(settings, run_dir)
    except (ConfigError, CheckpointError) as err:  # the message names every bad key or file
        raise SystemExit(f"error: {err}") from None
    print(
        f"stopped: {summary['stop_reason']}  h={summary['hidden']}  |D|={summary['train_size']}  "
        f"labelled={summary['labelled']}  T={summary['weight_updates']:.3e}  G={summary['grid_G']:.3f}  "
        f"{headline(summary, 'grid_', 'offgrid_')}  "
        f"wall={summary['wall_time']:.0f}s  -> {run_dir}"
    )
    if summary["stop_reason"] in FAULTS:
        print(
            f"{summary['message'] or 'interrupted'}\nthe checkpoint holds step {summary['checkpoint_step']}; "
            f"resume: selfteach-train resume={run_dir}",
            file=sys.stderr,
        )
        if HydraConfig.get().mode == RunMode.RUN:  # a sweep goes on with its other jobs
            raise SystemExit(130 if summary["stop_reason"] == "interrupted" else 1)
    return float(summary["objective"])


def _refuse_unknown_keys(argv: Sequence[str]) -> None:
    """Exit with one line per override that names no setting (and its nearest key) before Hydra composes:
    Hydra's own error for ``stoping.max_queries=5`` would advise ``+stoping.max_queries=5``, which the schema
    then refuses with a traceback. The command line is read as Hydra reads it (its argument parser)."""
    from hydra._internal.utils import get_args_parser  # hydra.main's own parser: flags, then the overrides

    try:
        args, _ = get_args_parser().parse_known_args(list(argv))
    except SystemExit:  # --version, or flags Hydra itself will refuse: its message, not ours
        return
    problems = override_problems(args.overrides or [])
    if problems:
        raise SystemExit("error: " + "\n".join(problems))


def train() -> None:
    """``selfteach-train +experiment=rvm1 [key=value ...]`` (also ``python -m selfteach``, scripts/train.py).

    Writes into Hydra's run directory: the resolved config, TensorBoard event files (tb/), metrics per
    selection step (metrics.jsonl), summary.json, the trained model (model.pt) and a checkpoint after
    every step (checkpoint.pt; ``resume=<run dir>`` continues the run there). Each job returns the
    objective (mean off-grid position error in mm, lower is better) to Hydra's sweepers; the command
    itself returns nothing, so that a console script does not turn the objective into an exit status.
    """
    _refuse_unknown_keys(sys.argv[1:])
    register_configs()
    hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")(_train_job)()
