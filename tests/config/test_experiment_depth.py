"""An experiment is read in at most four files: it extends at most 3 levels of other experiments.

A chain deeper than that (a method's settings spread over seven files) is flattened by copying the settings
into the child; the composed settings stay the same (``test_compose.py`` checks each file against its parent).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import yaml

from selfteach.cli import CONFIG_DIR

MAX_DEPTH = 3


def experiment_parents(name: str, configs: Path = CONFIG_DIR) -> list[str]:
    """The experiments ``name`` extends: its ``- /experiment/<parent>`` defaults, in order."""
    data = yaml.safe_load((configs / "experiment" / f"{name}.yaml").read_text()) or {}
    return [
        d.removeprefix("/experiment/")
        for d in data.get("defaults", [])
        if isinstance(d, str) and d.startswith("/experiment/")
    ]


def experiment_chains(configs: Path = CONFIG_DIR) -> dict[str, list[str]]:
    """Each experiment's longest chain of parents, itself first: ``[child, parent, grandparent, ...]``."""

    @cache
    def chain(name: str, seen: tuple[str, ...] = ()) -> tuple[str, ...]:
        assert name not in seen, f"experiments extend each other in a cycle: {' -> '.join((*seen, name))}"
        longest: tuple[str, ...] = ()
        for parent in experiment_parents(name, configs):
            c = chain(parent, (*seen, name))
            longest = c if len(c) > len(longest) else longest
        return (name, *longest)

    return {p.stem: list(chain(p.stem)) for p in sorted((configs / "experiment").glob("*.yaml"))}


def test_every_experiment_extends_at_most_three_levels():
    chains = experiment_chains()
    assert len(chains) >= 50 and "rvm1" in chains  # the experiments are found
    # the walk follows parents: rvm1_random extends rvm1_real, which extends rvm1 (and converged)
    assert chains["rvm1_random"] in (["rvm1_random", "rvm1_real", "rvm1"], ["rvm1_random", "rvm1_real", "converged"])
    deep = {name: " -> ".join(c) for name, c in chains.items() if len(c) - 1 > MAX_DEPTH}
    assert not deep, f"experiments that extend more than {MAX_DEPTH} levels (copy settings into the child): {deep}"


def test_a_deeper_chain_is_found(tmp_path):
    # The check sees a chain of four levels in a copy of the configs: it can fail.
    experiments = tmp_path / "experiment"
    experiments.mkdir()
    for name, parent in [("a", None), ("b", "a"), ("c", "b"), ("d", "c"), ("e", "d")]:
        defaults = f"defaults:\n  - /experiment/{parent}\n  - _self_\n" if parent else ""
        (experiments / f"{name}.yaml").write_text(f"# @package _global_\n{defaults}name: {name}\n")
    chains = experiment_chains(tmp_path)
    assert chains["e"] == ["e", "d", "c", "b", "a"] and len(chains["d"]) - 1 == MAX_DEPTH
