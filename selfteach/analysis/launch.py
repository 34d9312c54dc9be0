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
from collections.abc import Sequence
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
# Every comparison run: no per-step console lines (selfteach-train still prints one line per run) and no
# per-step checkpoints (a comparison is rerun, not resumed).
SWEEP_OVERRIDES: tuple[str, ...] = ("logging.console=false", "logging.checkpoint=false")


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
) -> list[list[str]]:
    """The multiruns of a comparison into one sweep dir: the methods that label as they go under the
    label budget, then each method of :data:`UP_FRONT` under its own rules. ``overrides`` go last.

    ``quick`` replaces every budget with :data:`QUICK_BUDGET` (:data:`QUICK_UP_FRONT` for the up-front methods,
    in one multirun).
    """
    budgeted = [m for m in methods if m not in UP_FRONT]
    up_front = [m for m in methods if m in UP_FRONT]
    commands = []
    if budgeted:
        budget = QUICK_BUDGET if quick else DEFAULT_BUDGET
        commands.append(sweep_command(sweep_dir, budgeted, seeds, [*budget, *overrides], jobs, python))
    if quick and up_front:
        commands.append(sweep_command(sweep_dir, up_front, seeds, [*QUICK_UP_FRONT, *overrides], jobs, python))
    elif up_front:
        for method in up_front:
            commands.append(sweep_command(sweep_dir, [method], seeds, [*UP_FRONT[method], *overrides], jobs, python))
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
) -> int:
    """Run a comparison into ``sweep_dir``: the methods (:func:`sweep_commands`, one multirun after
    another), then the peers (:func:`peer_commands`, ``jobs`` at a time). Every command runs even
    when one fails; the exit status is the last failure's, or 0."""
    if peers:
        from .peers import require_peers

        require_peers()  # before any run: a missing extra says how to install it
    sweep_dir = Path(sweep_dir).resolve()
    commands = sweep_commands(sweep_dir, methods, seeds, overrides, jobs, quick=quick) if methods else []
    rc = 0
    for cmd in commands:  # the methods under the label budget, then each that labels everything up front
        print(" ".join(shlex.quote(c) for c in cmd), flush=True)
        rc = subprocess.run(cmd).returncode or rc
    if peers:
        rc = run_commands(peer_commands(sweep_dir, peers, seeds, overrides, quick), jobs) or rc
    return rc
