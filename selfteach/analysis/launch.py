"""Launching a comparison: the methods, their budgets, and the commands that run them over seeds.

:func:`sweep_command` builds one Hydra multirun of ``selfteach-train`` (as ``python -m selfteach``) over
the methods (experiment configs) and seeds, :func:`sweep_commands` the whole comparison (the methods
under the label budget, then each that labels everything up front under its own rules),
:func:`peer_commands` the scikit-activeml peers' runs, and :func:`run_sweep` runs them all into one
sweep directory, which :mod:`selfteach.analysis.report` reads back.
"""

from __future__ import annotations

import importlib.util
import shlex
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..config.resources import config_dir
from .peers import PEER_DESCRIPTIONS, is_peer

__all__ = [
    "EXPERIMENTS",
    "DESCRIPTIONS",
    "DEFAULT_PEERS",
    "DEFAULT_SEEDS",
    "QUICK_SEEDS",
    "LABEL_BUDGETS",
    "DEFAULT_BUDGET",
    "UP_FRONT",
    "QUICK_BUDGET",
    "QUICK_UP_FRONT",
    "SWEEP_OVERRIDES",
    "TaskComparison",
    "TASK_COMPARISONS",
    "task_comparison",
    "missing_runs",
    "progress_line",
    "joblib_available",
    "sweep_command",
    "sweep_commands",
    "peer_commands",
    "run_commands",
    "run_sweep",
]

# How a sweep starts selfteach-train: as a module of the running Python, so it needs no console
# script on PATH and no checkout (selfteach/__main__.py).
TRAIN_MODULE = "selfteach"

# The methods a comparison runs, by the name of their experiment config (configs/experiment/<name>.yaml):
# self-teaching (the paper's rvm1 run), its baselines, our improvement. (The setting `method`, incremental or
# passive, is one of the things they set: selfteach.learner.METHODS.)
EXPERIMENTS: tuple[str, ...] = (
    "rvm1",
    "rvm1_plus",
    "rvm1_reach",
    "rvm1_committee",
    "rvm1_random",
    "rvm1_igs",
    "rvm1_random_box",
    "rvm1_igs_box",
    "rvm1_select_only",
    "rvm1_passive",
    "rvm1_sgd",
    "rvm1_reach_k5",
    "rvm1_committee_k5",
    "rvm1_random_k5",
    "rvm1_random_box_k5",
)
DESCRIPTIONS = {
    "rvm1": "self-teaching (the paper): genetic creation, criticality selection, L-BFGS, thermometer outputs",
    "rvm1_plus": "self-teaching, improved (docs/REPRODUCTION.md §5)",
    "rvm1_reach": "rvm1_plus with random immigrants and reachability-aware creation",
    "rvm1_committee": "rvm1_reach with label-free criticality (a batched committee)",
    "rvm1_random": "random examples from the reachable grid",
    "rvm1_igs": "iGS greedy sampling from the reachable grid (Wu et al. 2019)",
    "rvm1_random_box": "random examples from the box's whole grid (unreachable picks cost a query; no oracle)",
    "rvm1_igs_box": "iGS greedy sampling from the box's whole grid (unreachable picks cost a query; no oracle)",
    "rvm1_select_only": "criticality selection from the labelled grid, no creation",
    "rvm1_passive": "conventional backprop on the whole grid, fixed h = 61, to convergence",
    "rvm1_sgd": "self-teaching with the paper's own adaptation, eq. 8 momentum SGD (rvm1 before L-BFGS)",
    "rvm1_reach_k5": "rvm1_reach with the ensemble of 5 nets as the network (network.members=5)",
    "rvm1_committee_k5": "rvm1_committee, its label-free criticality read from the ensemble's 5 members",
    "rvm1_random_k5": "rvm1_random with the ensemble of 5 nets as the network",
    "rvm1_random_box_k5": "rvm1_random_box with the ensemble of 5 nets as the network (no oracle)",
    "planar3": "self-teaching on the planar three-link arm (genetic creation, criticality selection)",
    "planar3_reach": "planar3 with rvm1_reach's creation (broods, random immigrants, reachability-aware)",
    "planar3_random": "random examples from the planar arm's reachable grid",
    "planar3_random_box": "random examples from the planar arm's whole box grid (no oracle)",
    "spirals": "self-teaching on the two spirals (genetic creation, eq. 11 class-balanced reproductivity)",
    "spirals_plus": "spirals with broods and random immigrants (docs/TASKS.md)",
    "spirals_random": "random examples from the spirals' grid (every point is answered)",
}
DESCRIPTIONS.update(PEER_DESCRIPTIONS)
# Opt-in (--peers, or a peer's name in --methods): scikit-activeml's strategies on the reachable grid
# with scikit-learn's MLPRegressor (selfteach/analysis/peers.py; pip install -e '.[peers]'), in the same tables.
DEFAULT_PEERS: tuple[str, ...] = ("skactiveml_random", "skactiveml_gsi")
DEFAULT_SEEDS = 5
# Label budgets at which the report compares the methods (the issue tracker's peers were measured there).
LABEL_BUDGETS: tuple[int, ...] = (11, 51, 101, 151, 251)
# Every method that labels as it goes stops at the same number of labels, never at seconds: the
# comparison does not depend on the machine's load. No early stop on G. Budgets are hard, and a
# bred run that a budget stops trains once more on every example it labelled (stopping.final_fit):
# labels paid for are used, as a user whose labels cost a robot's time would want (issue 20).
DEFAULT_BUDGET: tuple[str, ...] = (
    f"stopping.max_labels={LABEL_BUDGETS[-1]}",
    "stopping.target_g=1.1",
    "stopping.max_seconds=900",
    "stopping.final_fit=true",
)
# Methods that label the whole grid before they start cannot be stopped at a label budget: passive
# backprop trains until it converges (its experiment's own rules), criticality selection from the
# labelled grid until it has trained on as many examples as the others labelled.
UP_FRONT: dict[str, tuple[str, ...]] = {
    "rvm1_passive": ("stopping.max_seconds=900",),
    "rvm1_select_only": ("stopping.max_steps=51", "stopping.target_g=1.1", "stopping.max_seconds=900"),
}
# Smoke-sized: a 5 x 5 x 5 grid, a few steps; for trying the pipeline, not for conclusions.
QUICK_BUDGET: tuple[str, ...] = (
    "task.input_code.units=4",
    "task.offgrid_targets=50",
    "adaptation.max_epochs=200",
    "stopping.max_steps=12",
    "stopping.max_seconds=20",
    "stopping.target_g=1.1",
    "stopping.max_labels=51",
    "stopping.final_fit=true",
)
QUICK_SEEDS = 2
# The up-front methods' quick budget: no label budget (they label the whole grid before their first
# step, and a budget below that is refused).
QUICK_UP_FRONT: tuple[str, ...] = tuple(o for o in QUICK_BUDGET if not o.startswith("stopping.max_labels="))
# Every comparison run: no per-step console lines (selfteach-train still prints one line per run), no
# per-step checkpoints (a comparison is rerun, not resumed) and no per-run figures (the report draws its
# own from the records; drawing a run's three took 1-3 s of every run, records unchanged). The caller's
# overrides come after these: `logging.figures=true` brings the figures back.
SWEEP_OVERRIDES: tuple[str, ...] = ("logging.console=false", "logging.checkpoint=false", "logging.figures=false")


@dataclass(frozen=True)
class TaskComparison:
    """What ``selfteach-compare task=<name>`` runs for one task: its methods and budgets (issue 20).

    The report reads the task's own metric from the runs (the summary's ``objective_key``: mm for an
    arm, the error rate for the spirals, the value error for a task of your own)."""

    task: str
    experiments: tuple[str, ...]  # configs/experiment/<name>.yaml
    label_budgets: tuple[int, ...]  # the table's columns; the last is every run's max_labels
    up_front: dict[str, tuple[str, ...]] = field(default_factory=dict)  # methods that label the grid first
    speed_levels: tuple[float, ...] = ()  # the objective's levels of the convergence-speed table
    peers: bool = False  # the scikit-activeml peers and the GP regress this task's angles

    def budget(self) -> tuple[str, ...]:
        """The budget overrides of its methods that label as they go."""
        return (f"stopping.max_labels={self.label_budgets[-1]}", *DEFAULT_BUDGET[1:])


TASK_COMPARISONS: dict[str, TaskComparison] = {
    "rvm1": TaskComparison("rvm1", EXPERIMENTS, LABEL_BUDGETS, UP_FRONT, (25.0, 10.0, 5.0, 3.0, 2.0), True),
    "planar3": TaskComparison(
        "planar3",
        ("planar3", "planar3_reach", "planar3_random", "planar3_random_box"),
        (11, 25, 51, 101),
        {},
        (25.0, 10.0, 5.0, 3.0),
    ),
    "spirals": TaskComparison(
        "spirals", ("spirals", "spirals_plus", "spirals_random"), (51, 101, 201, 301, 401), {}, (0.4, 0.3, 0.2, 0.15)
    ),
}


def task_comparison(task: str) -> TaskComparison:
    """The comparison of ``task`` (a key of :data:`TASK_COMPARISONS`), or a ValueError naming the ones there are."""
    if task not in TASK_COMPARISONS:
        raise ValueError(f"no comparison for task {task!r}; there are: {', '.join(TASK_COMPARISONS)}")
    return TASK_COMPARISONS[task]


def missing_runs(sweep_dir: str | Path, names: Sequence[str], seeds: Sequence[int]) -> dict[str, list[int]]:
    """Per method or peer name, the seeds whose run ``<sweep_dir>/<name>_seed<s>`` has no ``summary.json`` yet
    (a run writes it last, so a run without it did not finish): what resuming a comparison runs."""
    root = Path(sweep_dir)
    return {
        name: missing
        for name in names
        if (missing := [int(s) for s in seeds if not (root / f"{name}_seed{int(s)}" / "summary.json").is_file()])
    }


def progress_line(done: int, total: int, seconds: float, already: int = 0) -> str:
    """``k/N runs finished`` with the time so far and, once a run of this session has finished, an estimate
    of the time left (from this session's runs: ``already`` of them had finished before it began)."""
    text = f"compare: {done}/{total} runs finished, {seconds / 60:.1f} min so far"
    if already < done < total:
        text += f", about {seconds / (done - already) * (total - done) / 60:.1f} min left"
    return text


class _Progress:
    """Prints :func:`progress_line` every ``every`` seconds while a comparison runs (finished = summary.json).

    Only this comparison's runs count (``names`` x ``seeds``): a sweep directory may hold other runs."""

    def __init__(
        self,
        sweep_dir: Path,
        names: Sequence[str],
        seeds: Sequence[int],
        already: int,
        every: float = 60.0,
    ) -> None:
        self.sweep_dir, self.names, self.seeds = sweep_dir, list(names), list(seeds)
        self.total, self.already, self.every = len(self.names) * len(self.seeds), already, every
        self.start, self._stop = time.perf_counter(), threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def done(self) -> int:
        return self.total - sum(len(v) for v in missing_runs(self.sweep_dir, self.names, self.seeds).values())

    def _run(self) -> None:
        while not self._stop.wait(self.every):
            print(self.line(), flush=True)

    def line(self) -> str:
        return progress_line(self.done(), self.total, time.perf_counter() - self.start, self.already)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        print(self.line(), flush=True)


def joblib_available() -> bool:
    return importlib.util.find_spec("hydra_plugins.hydra_joblib_launcher") is not None


def sweep_commands(
    sweep_dir: str | Path,
    methods: Sequence[str] = EXPERIMENTS,
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    quick: bool = False,
    python: str = sys.executable,
    spec: TaskComparison | None = None,
) -> list[list[str]]:
    """The multiruns of a comparison into one sweep dir: the methods that label as they go under the
    label budget, then each method of :data:`UP_FRONT` under its own rules. ``overrides`` go last.

    ``quick`` replaces every budget with :data:`QUICK_BUDGET` (:data:`QUICK_UP_FRONT` for the up-front methods,
    in one multirun). ``spec``: another task's comparison (its budget and up-front methods; default rvm1's).
    """
    spec = spec or TASK_COMPARISONS["rvm1"]
    budgeted = [m for m in methods if m not in spec.up_front]
    up_front = [m for m in methods if m in spec.up_front]
    commands = []
    if budgeted:
        budget = QUICK_BUDGET if quick else spec.budget()
        commands.append(sweep_command(sweep_dir, budgeted, seeds, [*budget, *overrides], jobs, python))
    if quick and up_front:
        commands.append(sweep_command(sweep_dir, up_front, seeds, [*QUICK_UP_FRONT, *overrides], jobs, python))
    elif up_front:
        for method in up_front:
            rules = spec.up_front[method]
            commands.append(sweep_command(sweep_dir, [method], seeds, [*rules, *overrides], jobs, python))
    if not commands:
        raise ValueError("a comparison needs at least one method")
    return commands


def peer_commands(
    sweep_dir: str | Path,
    peers: Sequence[str],
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    quick: bool = False,
    python: str = sys.executable,
) -> list[list[str]]:
    """One ``python -m selfteach.analysis.peers`` command per peer and seed, into ``<sweep_dir>/<peer>_seed<seed>``.

    A peer takes the ``task.*`` overrides and ``stopping.max_labels`` (default 251) and ignores the rest;
    ``quick`` adds :data:`QUICK_BUDGET` first.
    """
    unknown = [p for p in peers if not is_peer(p)]
    if unknown:
        raise ValueError(f"not peers: {unknown}")
    extra = [*(QUICK_BUDGET if quick else ()), *overrides]
    return [
        [
            python,
            "-m",
            "selfteach.analysis.peers",
            "--method",
            peer,
            "--seed",
            str(int(seed)),
            "--out",
            str(Path(sweep_dir) / f"{peer}_seed{int(seed)}"),
            *extra,
        ]
        for peer in peers
        for seed in seeds
    ]


def run_commands(commands: Sequence[Sequence[str]], jobs: int = 2) -> int:
    """Run ``commands`` as subprocesses, ``jobs`` at a time; the first non-zero exit status, or 0."""
    from concurrent.futures import ThreadPoolExecutor

    def one(cmd):
        print(" ".join(shlex.quote(c) for c in cmd), flush=True)
        return subprocess.run(list(cmd)).returncode

    with ThreadPoolExecutor(max(1, int(jobs))) as pool:
        codes = list(pool.map(one, commands))
    return next((c for c in codes if c), 0)


def sweep_command(
    sweep_dir: str | Path,
    methods: Sequence[str] = EXPERIMENTS,
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = DEFAULT_BUDGET,
    jobs: int = 2,
    python: str = sys.executable,
) -> list[str]:
    """The ``python -m selfteach --multirun`` command line of a comparison: every method x every seed.

    With ``jobs`` > 1 and hydra-joblib-launcher installed, ``jobs`` runs go at once (one process and
    one torch thread each, ``configs/hydra/launcher/local_parallel.yaml``); otherwise Hydra's basic
    launcher runs them one after another.
    """
    if not methods:
        raise ValueError("a comparison needs at least one method")
    if not seeds:
        raise ValueError("a comparison needs at least one seed")
    cmd = [
        python,
        "-m",
        TRAIN_MODULE,
        "--multirun",
        f"+experiment={','.join(methods)}",
        f"seed={','.join(str(int(s)) for s in seeds)}",
        f"hydra.sweep.dir={Path(sweep_dir)}",
        "hydra.sweep.subdir=${name}_seed${seed}",  # rvm1_random_seed3: what the report groups by
        *SWEEP_OVERRIDES,
        *overrides,
    ]
    if jobs > 1 and joblib_available():
        launcher = (
            "local_parallel" if (config_dir() / "hydra" / "launcher" / "local_parallel.yaml").is_file() else "joblib"
        )
        cmd += [f"hydra/launcher={launcher}", f"hydra.launcher.n_jobs={int(jobs)}"]
    return cmd


def run_sweep(
    sweep_dir: str | Path,
    methods: Sequence[str] = EXPERIMENTS,
    peers: Sequence[str] = (),
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    quick: bool = False,
    spec: TaskComparison | None = None,
    resume: bool = False,
    progress_every: float = 60.0,
) -> int:
    """Run a comparison into ``sweep_dir``: the methods (:func:`sweep_commands`, one multirun after
    another), then the peers (:func:`peer_commands`, ``jobs`` at a time). Every command runs even
    when one fails; the exit status is the last failure's, or 0. It prints its progress (runs finished
    of all, an estimate of the time left) every ``progress_every`` seconds. With ``resume`` only the
    runs without a ``summary.json`` run (:func:`missing_runs`): a comparison cut short is finished."""
    if peers:
        from .peers import require_peers

        require_peers()  # before any run: a missing extra says how to install it
    sweep_dir = Path(sweep_dir).resolve()
    seeds = [int(s) for s in seeds]
    todo = missing_runs(sweep_dir, [*methods, *peers], seeds) if resume else {m: seeds for m in [*methods, *peers]}
    commands = []
    by_seeds: dict[tuple[int, ...], list[str]] = {}
    for method in methods:  # one set of multiruns per set of missing seeds
        if method in todo:
            by_seeds.setdefault(tuple(todo[method]), []).append(method)
    for group_seeds, group in by_seeds.items():
        commands += sweep_commands(sweep_dir, group, group_seeds, overrides, jobs, quick=quick, spec=spec)
    peer_cmds = [
        cmd for peer in peers if peer in todo for cmd in peer_commands(sweep_dir, [peer], todo[peer], overrides, quick)
    ]
    total = (len(methods) + len(peers)) * len(seeds)
    left = sum(len(v) for v in todo.values())
    if resume:
        print(f"compare: resuming {sweep_dir}: {total - left} of {total} runs had finished, {left} to run", flush=True)
    rc = 0
    sweep_dir.mkdir(parents=True, exist_ok=True)
    with _Progress(sweep_dir, [*methods, *peers], seeds, total - left, progress_every):
        for cmd in commands:  # the methods under the label budget, then each that labels everything up front
            print(" ".join(shlex.quote(c) for c in cmd), flush=True)
            rc = subprocess.run(cmd).returncode or rc
        if peer_cmds:
            rc = run_commands(peer_cmds, jobs) or rc
    return rc
