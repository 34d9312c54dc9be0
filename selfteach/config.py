"""Hydra glue: registers the settings dataclasses as config schemas and turns configs into settings.

This is the only library module that imports hydra or omegaconf. The schema pattern follows hydra's
``examples/tutorials/structured_configs``: the root schema is stored as ``base_config`` and each
group's schema as ``<group>/base_<group>``; the YAML files under ``configs/`` list their schema in
``defaults``, so a misspelled key or a value of the wrong type fails when the config is composed,
before anything runs. Everything past this module receives an :class:`ExperimentSettings`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf, open_dict

from selfteach.settings import (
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

__all__ = ["CONFIG_DIR", "GROUP_SCHEMAS", "register_configs", "to_settings", "compose_settings"]

# The repository's configs/ folder, beside the package (an editable install keeps it there).
CONFIG_DIR: Path = Path(__file__).resolve().parents[1] / "configs"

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
    typed = OmegaConf.merge(OmegaConf.structured(ExperimentSettings), plain)
    settings = OmegaConf.to_object(typed)
    if not isinstance(settings, ExperimentSettings):
        raise TypeError(f"config converted to {type(settings).__name__}, not ExperimentSettings")
    return settings


def compose_settings(
    overrides: Sequence[str] = (), config_name: str = "config"
) -> ExperimentSettings:
    """Compose ``configs/<config_name>.yaml`` with command-line style overrides (tests, notebooks).

    Example: ``compose_settings(["+experiment=rvm1", "selection.lam=10"])``.
    """
    if not CONFIG_DIR.is_dir():
        raise FileNotFoundError(
            f"config directory {CONFIG_DIR} not found; selfteach expects the repository's configs/ "
            "folder beside the package (install with `pip install -e .` from a checkout)"
        )
    register_configs()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(config_name=config_name, overrides=list(overrides))
    return to_settings(cfg)
