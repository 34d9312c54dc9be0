"""The comparison's methods as configuration: ``configs/comparison/<task>.yaml`` and the experiments' descriptions.

A task's comparison file names its methods (experiment configs, ``configs/experiment/<name>.yaml``) with
their family, pool and learner (what the figures tell apart), the label budgets, the overrides of the
methods that label the whole grid up front, the convergence-speed levels, the default set and the
peers. Each experiment says what it is in a ``# description:`` line under its package header. Both are
plain YAML and text, read here without Hydra; a mistake in a file is a ValueError naming the file and key.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..config.resources import config_dir
from .peers import PEER_DESCRIPTIONS, all_peers, is_peer, peer_family

__all__ = [
    "FAMILIES",
    "POOLS",
    "LEARNERS",
    "Method",
    "TaskComparison",
    "comparison_tasks",
    "task_comparison",
    "comparison_of",
    "budget_run",
    "budget_runs",
    "split_budget_run",
    "method_order",
    "description",
    "method_kind",
    "choose_methods",
    "choose_peers",
]

# What the figures tell apart (selfteach.figures.method_styles): a colour per family, a line style per
# learner, a marker for the box pool.
FAMILIES: tuple[str, ...] = ("self-teaching", "pool", "passive", "peers", "gp", "movement")
POOLS: tuple[str, ...] = ("reachable", "box")
LEARNERS: tuple[str, ...] = ("single", "ensemble", "sgd")
_METHOD_KEYS = {"family", "pool", "learner", "up_front", "quick", "seconds", "experiment", "overrides", "description"}
_FILE_KEYS = {
    "label_budgets",
    "budget_key",
    "runs_per_budget",
    "columns",
    "metrics",
    "budget",
    "speed_levels",
    "default",
    "methods",
    "peers",
    "quick",
    "reach",
}
# What the budget keys count, as the tables' headings name it.
BUDGET_WORDS = {
    "stopping.max_labels": "labels",
    "stopping.max_queries": "queries",
    "stopping.max_movements": "movements",
}


@dataclass(frozen=True)
class Method:
    """One method of a comparison: its experiment's name and how the figures draw it."""

    name: str
    family: str = "self-teaching"
    pool: str = "reachable"
    learner: str = "single"
    up_front: tuple[str, ...] | None = None  # labels the whole grid first: these overrides, no label budget
    quick: tuple[str, ...] = ()  # under --quick these replace the quick budget's overrides of the same keys
    # a run's typical wall time under the comparison's budget: the launcher starts the longest runs first
    seconds: float | None = None
    # the experiment it runs (None: the one of its name) and the overrides it runs it under: a method of its
    # own that no experiment file holds (rvm1_movement with lessons=teacher: rvm1_movement_teacher)
    experiment: str | None = None
    overrides: tuple[str, ...] = ()
    text: str | None = None  # what it is, in a line (None: its experiment's ``# description:`` line)

    @property
    def config(self) -> str:
        """The experiment config it runs, ``configs/experiment/<config>.yaml``."""
        return self.experiment or self.name

    def arguments(self) -> tuple[str, ...]:
        """What its runs add to their experiment's: its name where it is not the experiment's, its overrides."""
        return (*((f"name={self.name}",) if self.config != self.name else ()), *self.overrides)


@dataclass(frozen=True)
class TaskComparison:
    """What ``selfteach-compare task=<name>`` runs for one task (``configs/comparison/<task>.yaml``).

    The report reads the task's own metric from the runs (the summary's ``objective_key``: mm for an
    arm, the error rate for the spirals, the value error for a task of your own)."""

    task: str
    methods: dict[str, Method]  # every method, in the report's order
    default: tuple[str, ...]  # what runs without --methods
    label_budgets: tuple[int, ...]  # the tables' columns; the last is every run's max_labels
    budget_overrides: tuple[str, ...] = ()  # the rest of the budget of the methods that label as they go
    speed_levels: tuple[float, ...] = ()  # the objective's levels of the convergence-speed table
    peers: tuple[str, ...] = ()  # the default peers; none: the peers do not regress this task
    # --quick's budget of this task (None: selfteach.analysis.launch.QUICK_BUDGET, a 5 x 5 x 5 grid)
    quick: tuple[str, ...] | None = None
    # the method whose final error, doubled, is the level of the queries-to-reach table (None: no table)
    reach: str | None = None
    path: Path | None = field(default=None, compare=False)
    # what a budget counts: the stopping key the budgets set (labels, queries or movements)
    budget_key: str = "stopping.max_labels"
    # each budget a run of its own, stopped there (and its final fit made there), not read off the last
    # budget's run: ``<method>_m<budget>`` (budget_run); the lessons tables
    runs_per_budget: bool = False
    # the final-values table's columns beyond the task's metrics (selfteach.analysis.lessons.COLUMNS)
    columns: tuple[str, ...] = ()
    # the task's other metrics (besides its objective) the report gives at equal teacher queries too
    metrics: tuple[str, ...] = ()

    @property
    def experiments(self) -> tuple[str, ...]:
        return tuple(self.methods)

    def seconds(self, name: str) -> float | None:
        """A run's typical wall time of method ``name`` (its ``seconds``), or None where the file gives none."""
        method = self.methods.get(name)
        return None if method is None else method.seconds

    @property
    def up_front(self) -> dict[str, tuple[str, ...]]:
        """The methods that label the whole grid up front, with the overrides they run under."""
        return {m.name: m.up_front for m in self.methods.values() if m.up_front is not None}

    def budget(self) -> tuple[str, ...]:
        """The budget overrides of its methods that label as they go: the last budget (where each budget is a
        run of its own, each run's method carries its budget: :func:`budget_runs`) and the rest."""
        last = () if self.runs_per_budget else (f"{self.budget_key}={self.label_budgets[-1]}",)
        return (*last, *self.budget_overrides)

    @property
    def budget_word(self) -> str:
        """What its budgets count, as a heading says it: labels, queries, movements."""
        return BUDGET_WORDS.get(self.budget_key, self.budget_key)

    def describe(self, name: str) -> str:
        """What method ``name`` is, in a line: its own ``description``, else its experiment's (:func:`description`)."""
        method = self.methods.get(name)
        if method is not None and method.text:
            return method.text
        return description(method.config if method is not None else name)

    def quick_budgets(self) -> tuple[int, ...]:
        """The budgets of ``--quick`` where each budget is a run of its own: the budget key's value in ``quick``."""
        values = [o.partition("=")[2] for o in self.quick or () if o.partition("=")[0] == self.budget_key]
        if not values:
            raise ValueError(f"{self.path}: quick must set {self.budget_key} (each budget is a run of its own)")
        return (int(values[-1]),)


_BUDGET_RUN = "_m"


def budget_run(method: str, budget: int) -> str:
    """The name of ``method``'s run stopped at ``budget`` in a comparison whose budgets are runs of their own
    (``rvm1_movement_m501``): its runs' ``name`` and folders (``rvm1_movement_m501_seed0``)."""
    return f"{method}{_BUDGET_RUN}{int(budget)}"


def budget_runs(spec: TaskComparison, methods: Sequence[str], budgets: Sequence[int]) -> TaskComparison:
    """``spec`` with each of ``methods`` (of a comparison whose budgets are runs of their own) as one method per
    budget (:func:`budget_run`), each running its method under ``budget_key=<budget>``, its estimated seconds
    scaled by its budget: what the launcher runs."""
    last = max(spec.label_budgets)
    units = {}
    for name in methods:
        method = spec.methods.get(name, Method(name))
        for b in sorted({int(b) for b in budgets}, reverse=True):
            seconds = None if method.seconds is None else method.seconds * b / last
            units[budget_run(name, b)] = dataclasses.replace(
                method,
                name=budget_run(name, b),
                experiment=method.config,
                overrides=(*method.overrides, f"{spec.budget_key}={b}"),
                seconds=seconds,
            )
    return dataclasses.replace(spec, methods=units, default=tuple(units))


def _split(name: str, methods) -> tuple[str, int] | None:
    method, sep, budget = name.rpartition(_BUDGET_RUN)
    return (method, int(budget)) if sep and budget.isdigit() and method in methods else None


def split_budget_run(spec: TaskComparison, name: str) -> tuple[str, int] | None:
    """(method, budget) of a :func:`budget_run` name of ``spec``'s methods, or None."""
    return _split(name, spec.methods)


def _comparison_dir() -> Path:
    return config_dir() / "comparison"


def comparison_tasks() -> tuple[str, ...]:
    """The tasks that have a comparison: the files of ``configs/comparison/``, rvm1 first."""
    names = sorted(p.stem for p in _comparison_dir().glob("*.yaml"))
    return tuple(sorted(names, key=lambda n: n != "rvm1"))


def _strings(path: Path, key: str, value) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ValueError(f"{path}: {key} must be a list of names or overrides, got {value!r}")
    return tuple(value)


def _numbers(path: Path, key: str, value, kind) -> tuple:
    if not isinstance(value, list) or not value or not all(isinstance(v, (int, float)) for v in value):
        raise ValueError(f"{path}: {key} must be a non-empty list of numbers, got {value!r}")
    return tuple(kind(v) for v in value)


def _method(path: Path, name: str, entry) -> Method:
    entry = entry or {}
    where = f"{path}: methods.{name}"
    if not isinstance(entry, dict) or set(entry) - _METHOD_KEYS:
        raise ValueError(
            f"{where}: unknown keys {sorted(set(entry) - _METHOD_KEYS)}; the keys are {sorted(_METHOD_KEYS)}"
        )
    for key, options in (("family", FAMILIES), ("pool", POOLS), ("learner", LEARNERS)):
        if key in entry and entry[key] not in options:
            raise ValueError(f"{where}.{key} must be one of {list(options)}, got {entry[key]!r}")
    experiment = entry.get("experiment", name)
    if not isinstance(experiment, str) or not (config_dir() / "experiment" / f"{experiment}.yaml").is_file():
        raise ValueError(f"{where}: no experiment config configs/experiment/{experiment}.yaml")
    text = entry.get("description")
    if text is not None and not isinstance(text, str):
        raise ValueError(f"{where}.description must be a line of text, got {text!r}")
    up_front = entry.get("up_front")
    seconds = entry.get("seconds")
    if seconds is not None and (isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or seconds <= 0):
        raise ValueError(f"{where}.seconds must be a positive number (a run's wall time), got {seconds!r}")
    return Method(
        name,
        entry.get("family", "self-teaching"),
        entry.get("pool", "reachable"),
        entry.get("learner", "single"),
        None if up_front is None else _strings(path, f"methods.{name}.up_front", up_front),
        _strings(path, f"methods.{name}.quick", entry.get("quick", [])),
        None if seconds is None else float(seconds),
        None if experiment == name else experiment,
        _strings(path, f"methods.{name}.overrides", entry.get("overrides", [])),
        text,
    )


@functools.cache
def task_comparison(task: str) -> TaskComparison:
    """The comparison of ``task`` (``configs/comparison/<task>.yaml``), or a ValueError naming the ones there are."""
    path = _comparison_dir() / f"{task}.yaml"
    if not path.is_file():
        raise ValueError(f"no comparison for task {task!r}; there are: {', '.join(comparison_tasks())}")
    data = yaml.safe_load(path.read_text()) or {}
    if unknown := set(data) - _FILE_KEYS:
        raise ValueError(f"{path}: unknown keys {sorted(unknown)}; the keys are {sorted(_FILE_KEYS)}")
    if not isinstance(data.get("methods"), dict) or not data["methods"]:
        raise ValueError(f"{path}: methods must map each method's name to its family, pool and learner")
    methods = {name: _method(path, name, entry) for name, entry in data["methods"].items()}
    default = _strings(path, "default", data.get("default", list(methods)))
    if missing := [m for m in default if m not in methods]:
        raise ValueError(f"{path}: default names {missing}, which are not among its methods")
    peers = _strings(path, "peers", data.get("peers", []))
    quick = _strings(path, "quick", data["quick"]) if "quick" in data else None
    reach = data.get("reach")
    if reach is not None and (not isinstance(reach, str) or reach not in methods):
        raise ValueError(f"{path}: reach names {reach!r}, which is not among its methods")
    if not_peers := [p for p in peers if not is_peer(p)]:
        raise ValueError(f"{path}: peers names {not_peers}, which are not peers")
    budget_key = data.get("budget_key", "stopping.max_labels")
    if budget_key not in BUDGET_WORDS:
        raise ValueError(f"{path}: budget_key must be one of {sorted(BUDGET_WORDS)}, got {budget_key!r}")
    per_budget = data.get("runs_per_budget", False)
    if not isinstance(per_budget, bool):
        raise ValueError(f"{path}: runs_per_budget must be true or false, got {per_budget!r}")
    from .lessons import COLUMNS

    columns = _strings(path, "columns", data.get("columns", []))
    if bad_columns := [c for c in columns if c not in COLUMNS]:
        raise ValueError(f"{path}: columns names {bad_columns}; the columns are {sorted(COLUMNS)}")
    metrics = _strings(path, "metrics", data.get("metrics", []))
    if per_budget and (clash := [m for m in methods if _split(m, methods)]):
        raise ValueError(f"{path}: the methods {clash} read as another's run at a budget (<method>_m<budget>)")
    spec = TaskComparison(
        task,
        methods,
        default,
        _numbers(path, "label_budgets", data.get("label_budgets"), int),
        _strings(path, "budget", data.get("budget", [])),
        _numbers(path, "speed_levels", data.get("speed_levels"), float),
        peers,
        quick,
        reach,
        path,
        budget_key,
        per_budget,
        columns,
        metrics,
    )
    if per_budget:
        spec.quick_budgets()  # --quick must say its budget
    return spec


def comparison_of(names: Sequence[str]) -> TaskComparison:
    """The task comparison whose methods these are (the first that holds one of them); rvm1's for peers alone."""
    for task in comparison_tasks():
        spec = task_comparison(task)
        if any(n in spec.methods for n in names):
            return spec
    return task_comparison("rvm1")


def method_order() -> list[str]:
    """Every comparison's methods in their files' order (rvm1's first): the order the report lists runs in."""
    return list(dict.fromkeys(m for task in comparison_tasks() for m in task_comparison(task).methods))


@functools.cache
def description(name: str) -> str:
    """What a method is, in a line: its experiment's ``# description:`` line, a peer's description, or ""."""
    if name in PEER_DESCRIPTIONS:
        return PEER_DESCRIPTIONS[name]
    path = config_dir() / "experiment" / f"{name}.yaml"
    if not path.is_file():
        return ""
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break  # the header comments end where the config starts
        key, _, text = line.lstrip("#").strip().partition(":")
        if key == "description":
            return text.strip()
    return ""


def method_kind(name: str) -> dict[str, str]:
    """How the figures draw ``name``: its family, pool and learner (``family: other`` for a run of no comparison)."""
    if is_peer(name):
        return {**peer_family(name), "learner": "single"}
    for task in comparison_tasks():
        method = task_comparison(task).methods.get(name)
        if method is not None:
            return {"family": method.family, "pool": method.pool, "learner": method.learner}
    return {"family": "other", "pool": "reachable", "learner": "single"}


def choose_methods(spec: TaskComparison, text: str | None) -> list[str]:
    """The names ``--methods`` asks for: none, the default set; ``all``, every method of the comparison; else
    the comma-separated names (experiment configs or peers), or a ValueError naming the unknown ones."""
    if not text:
        return list(spec.default)
    names = [m for m in text.split(",") if m]
    names = [n for m in names for n in (spec.experiments if m == "all" else [m])]
    unknown = [
        m
        for m in names
        if m not in spec.methods and not is_peer(m) and not (config_dir() / "experiment" / f"{m}.yaml").is_file()
    ]
    if unknown:
        raise ValueError(
            f"--methods: unknown {unknown}; the methods of task={spec.task} are {', '.join(spec.experiments)} "
            "(any configs/experiment/<name>.yaml, a peer's name, or all)"
        )
    return list(dict.fromkeys(names))


def choose_peers(spec: TaskComparison, text: str) -> list[str]:
    """The names ``--peers`` asks for: ``default``, the task's default peers; ``all``, every peer; else the
    comma-separated names, or a ValueError naming those that are not peers."""
    if text == "default":
        return list(spec.peers)
    names = [n for m in text.split(",") if m for n in (all_peers() if m == "all" else [m])]
    if unknown := [m for m in names if not is_peer(m)]:
        raise ValueError(f"--peers: not peers {unknown}; the peers are {', '.join(all_peers())}")
    return list(dict.fromkeys(names))
