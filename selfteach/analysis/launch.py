"""Launching a comparison: the commands that run its methods over seeds, and its progress.

:func:`sweep_command` builds one Hydra multirun of ``selfteach-train`` (as ``python -m selfteach``) over
the methods (experiment configs) and seeds, :func:`sweep_commands` the whole comparison (one multirun per
method, longest first: the methods under the label budget, each that labels everything up front under
its own rules; both read from the task's ``configs/comparison/<task>.yaml``,
:mod:`selfteach.analysis.methods`), :func:`peer_commands` the peers' runs, and :func:`run_sweep` runs
them all, ``jobs`` at a time, into one sweep directory, which :mod:`selfteach.analysis.report` reads back.
"""

from __future__ import annotations

import importlib.util
import math
import shlex
import signal
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..config.resources import config_dir
from .methods import TaskComparison, task_comparison
from .peers import is_peer

__all__ = [
    "DEFAULT_SEEDS",
    "QUICK_SEEDS",
    "QUICK_BUDGET",
    "QUICK_UP_FRONT",
    "quick_budget",
    "SWEEP_OVERRIDES",
    "missing_runs",
    "progress_line",
    "joblib_available",
    "LAUNCHER_ALIASES",
    "launchers",
    "launcher_config",
    "sweep_command",
    "split_seeds",
    "sweep_jobs",
    "sweep_commands",
    "peer_commands",
    "run_commands",
    "run_sweep",
]

# How a sweep starts selfteach-train: as a module of the running Python, so it needs no console
# script on PATH and no checkout (selfteach/__main__.py).
TRAIN_MODULE = "selfteach"
DEFAULT_SEEDS = 5
# Smoke-sized, for every task: a 5 x 5 x 5 grid, a few steps; for trying the pipeline, not for conclusions.
QUICK_BUDGET: tuple[str, ...] = (
    "task.input_code.units=4",
    "task.offgrid_targets=50",
    "adaptation.max_iterations=200",
    "adaptation.step_iterations=null",  # the comparison's budget: every phase to convergence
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


# Short names of the shipped launchers (configs/hydra/launcher/): ``--launcher ray`` is ray_cpu.
LAUNCHER_ALIASES = {"ray": "ray_cpu", "slurm": "slurm_cpu", "joblib": "local_parallel"}


def launchers() -> tuple[str, ...]:
    """The Hydra launchers a comparison may run on: the files of ``configs/hydra/launcher/`` (the sweeps')."""
    return tuple(sorted(p.stem for p in (config_dir() / "hydra" / "launcher").glob("*.yaml")))


def launcher_config(name: str) -> str:
    """The launcher config of ``--launcher name`` (a file of ``configs/hydra/launcher/`` or its short name), or a
    ValueError naming the ones there are."""
    config = LAUNCHER_ALIASES.get(name, name)
    if config not in launchers():
        known = ", ".join([*launchers(), *(f"{a} ({c})" for a, c in LAUNCHER_ALIASES.items())])
        raise ValueError(f"--launcher: no launcher {name!r}; there are {known} (configs/hydra/launcher/)")
    return config


def quick_budget(own: Sequence[str] = (), base: Sequence[str] = QUICK_BUDGET) -> tuple[str, ...]:
    """A quick budget (``base``: :data:`QUICK_BUDGET`, or a comparison's own ``quick:``) with a method's own
    quick overrides (``quick:`` in its entry) in place of those of the same keys: a method on a real input
    code cannot take the quick budget's 4 input units."""
    keys = {o.split("=", 1)[0] for o in own}
    return (*(o for o in base if o.split("=", 1)[0] not in keys), *own)


def _override_sets(
    methods: Sequence[str], overrides: Sequence[str], quick: bool, spec: TaskComparison
) -> list[tuple[list[str], list[str]]]:
    """The comparison's methods grouped by the overrides they run under: the methods that label as they go
    under the task's label budget (under ``quick``, one set per method's own quick overrides), then each
    method that labels the grid up front under its own rules. ``overrides`` go last in every set."""
    budgeted = [m for m in methods if m not in spec.up_front]
    up_front = [m for m in methods if m in spec.up_front]
    sets: list[tuple[list[str], list[str]]] = []
    if budgeted and quick:
        base = QUICK_BUDGET if spec.quick is None else spec.quick
        groups: dict[tuple[str, ...], list[str]] = {}
        for m in budgeted:
            own = spec.methods[m].quick if m in spec.methods else ()
            groups.setdefault(quick_budget(own, base), []).append(m)
        sets += [(names, [*budget, *overrides]) for budget, names in groups.items()]
    elif budgeted:
        sets.append((budgeted, [*spec.budget(), *overrides]))
    if quick and up_front:
        sets.append((up_front, [*QUICK_UP_FRONT, *overrides]))
    elif up_front:
        sets += [([m], [*spec.up_front[m], *overrides]) for m in up_front]
    if not sets:
        raise ValueError("a comparison needs at least one method")
    return sets


def split_seeds(seeds: Sequence[int], parts: int) -> list[list[int]]:
    """``seeds`` in ``parts`` runs of consecutive seeds, as equal as they go (the longer first)."""
    seeds = [int(s) for s in seeds]
    parts = max(1, min(int(parts), len(seeds)))
    size, extra = divmod(len(seeds), parts)
    out, start = [], 0
    for i in range(parts):
        end = start + size + (i < extra)
        out.append(seeds[start:end])
        start = end
    return out


def sweep_jobs(
    sweep_dir: str | Path,
    methods: Sequence[str],
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    quick: bool = False,
    python: str = sys.executable,
    spec: TaskComparison | None = None,
    launcher: str | None = None,
) -> list[tuple[float, list[str]]]:
    """The multiruns of a comparison into one sweep dir, each with its estimated seconds, longest first.

    One multirun per method under its overrides (:func:`_override_sets`), on Hydra's basic launcher: its
    seeds run one after another in one process, so torch is imported once per multirun, not once per
    run. :func:`run_sweep` runs ``jobs`` multiruns at once, each next one as a slot frees, so the two
    slots stay busy to the end and the longest runs do not come last, alone. A run's estimate is its
    method's ``seconds`` (``configs/comparison/<task>.yaml``; the median of those given for a method
    without one, 1 s where none is given). With ``jobs`` > 1 a method whose seeds would take more than
    a ``4 x jobs``-th of the whole is split over several multiruns of consecutive seeds: the slots then
    end within a short multirun of each other, and even a comparison of one method keeps every slot
    busy. (Replayed on the run times of two nine-method comparisons, a 4 x jobs-th ended closest to the
    lower bound of 2, 3, 4, 6, 8 x jobs-ths and one multirun a run, with 4 s to start a multirun:
    probes/probe_sweep_time.py.)

    With a Hydra ``launcher`` (``configs/hydra/launcher/<launcher>.yaml``: Ray, Slurm) the launcher runs each
    multirun's jobs at once, on its own workers: the methods of one set of overrides share one multirun over
    every seed (a method under overrides of its own has one of its own), none is split.
    """
    spec = spec or task_comparison("rvm1")
    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("a comparison needs at least one seed")
    sets = _override_sets(methods, overrides, quick, spec)
    known = [t for m in methods if (t := spec.seconds(m)) is not None]
    fallback = statistics.median(known) if known else 1.0
    estimate = {m: spec.seconds(m) or fallback for m in methods}
    share = sum(estimate[m] for m in methods) * len(seeds) / (4 * max(1, int(jobs)))
    multiruns = []
    if launcher is not None:
        for names, set_overrides in sets:
            shared = [m for m in names if not (m in spec.methods and spec.methods[m].arguments())]
            together: list[tuple[list[str], tuple[str, ...]]] = [(shared, ())] if shared else []
            together += [([m], spec.methods[m].arguments()) for m in names if m not in shared]
            for members, args in together:
                configs = [spec.methods[m].config if m in spec.methods else m for m in members]
                cmd = sweep_command(
                    sweep_dir, configs, seeds, [*args, *set_overrides], python=python, launcher=launcher
                )
                multiruns.append((sum(estimate[m] for m in members) * len(seeds), cmd))
        return sorted(multiruns, key=lambda job: -job[0])
    for names, set_overrides in sets:
        for m in names:
            parts = 1 if jobs <= 1 else math.ceil(len(seeds) / max(1, int(share // estimate[m])))
            # a method of the comparison's own: its experiment, under its name and overrides (before the budget)
            method = spec.methods.get(m)
            config, own = (m, ()) if method is None else (method.config, method.arguments())
            for group in split_seeds(seeds, parts):
                cmd = sweep_command(sweep_dir, [config], group, [*own, *set_overrides], jobs=1, python=python)
                multiruns.append((estimate[m] * len(group), cmd))
    return sorted(multiruns, key=lambda job: -job[0])  # stable: equal estimates keep the methods' order


def sweep_commands(
    sweep_dir: str | Path,
    methods: Sequence[str],
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    quick: bool = False,
    python: str = sys.executable,
    spec: TaskComparison | None = None,
    launcher: str | None = None,
) -> list[list[str]]:
    """The multiruns of a comparison into one sweep dir, in the order :func:`run_sweep` starts them
    (:func:`sweep_jobs`: one per method, or per run of its seeds, longest first).

    Each method runs under its overrides: the task's label budget for the methods that label as they
    go, its own (``spec.up_front``) for a method that labels the grid up front. ``overrides`` go last.
    ``quick`` replaces every budget with the task's quick budget (``spec.quick``, default :data:`QUICK_BUDGET`;
    :data:`QUICK_UP_FRONT` for the up-front methods), a method's own ``quick`` overrides in place of the
    same keys. ``spec``: the task's comparison (default rvm1's).
    """
    return [cmd for _, cmd in sweep_jobs(sweep_dir, methods, seeds, overrides, jobs, quick, python, spec, launcher)]


def peer_commands(
    sweep_dir: str | Path,
    peers: Sequence[str],
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    quick: bool = False,
    python: str = sys.executable,
    spec: TaskComparison | None = None,
    launcher: str | None = None,
) -> list[list[str]]:
    """One ``python -m selfteach.analysis.peers`` command per peer and seed, into ``<sweep_dir>/<peer>_seed<seed>``.

    A peer takes the ``task.*`` overrides, ``stopping.max_labels`` (default 251) and ``stopping.max_queries``
    and ignores the rest; ``quick`` adds the task's quick budget (:data:`QUICK_BUDGET` by default) first.
    ``spec``: the task's comparison, whose budget the peers run under; a task other than rvm1 is handed to
    them as ``task=<name>``.
    """
    unknown = [p for p in peers if not is_peer(p)]
    if unknown:
        raise ValueError(f"not peers: {unknown}")
    quick_budget = QUICK_BUDGET if spec is None or spec.quick is None else spec.quick
    named = [f"task={spec.task}"] if spec is not None and spec.task != "rvm1" else []
    budget = quick_budget if quick else spec.budget() if spec is not None else ()
    extra = [*named, *budget, *overrides]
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


class _Children:
    """The subprocesses a comparison starts, ended with it: a SIGTERM to the comparison terminates (and reaps)
    the runs it started before it exits. Ctrl-C reaches them through the terminal's process group; a kill of
    the comparison alone would leave a multirun going on in the sweep dir, writing over what it holds."""

    def __init__(self) -> None:
        self.running: set[subprocess.Popen] = set()
        self.lock = threading.RLock()  # the SIGTERM handler takes it in the main thread
        self.previous: Any = None  # the SIGTERM handler before ours (a callable, SIG_DFL or SIG_IGN)
        self.stopped: int | None = None  # the exit status once terminated: the commands not started never start

    def run(self, cmd: Sequence[str]) -> int:
        with self.lock:
            if self.stopped is not None:
                return self.stopped
            print(" ".join(shlex.quote(c) for c in cmd), flush=True)
            proc = subprocess.Popen(list(cmd))
            self.running.add(proc)
        try:
            return proc.wait()
        finally:
            with self.lock:
                self.running.discard(proc)

    def _stop(self, signum, _frame) -> None:
        with self.lock:
            self.stopped = 128 + signum
            procs = list(self.running)
        for proc in procs:
            proc.terminate()
        for proc in procs:
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        raise SystemExit(128 + signum)

    def __enter__(self) -> _Children:
        if threading.current_thread() is threading.main_thread():  # signals reach the main thread only
            self.previous = signal.signal(signal.SIGTERM, self._stop)
        return self

    def __exit__(self, *exc) -> None:
        if self.previous is not None:
            signal.signal(signal.SIGTERM, self.previous)


def run_commands(commands: Sequence[Sequence[str]], jobs: int = 2) -> int:
    """Run ``commands`` as subprocesses, ``jobs`` at a time; the first non-zero exit status, or 0. A SIGTERM
    ends the subprocesses with it."""
    from concurrent.futures import ThreadPoolExecutor

    with _Children() as children, ThreadPoolExecutor(max(1, int(jobs))) as pool:
        codes = list(pool.map(children.run, commands))
    return next((c for c in codes if c), 0)


def sweep_command(
    sweep_dir: str | Path,
    methods: Sequence[str],
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    python: str = sys.executable,
    launcher: str | None = None,
) -> list[str]:
    """The ``python -m selfteach --multirun`` command line of a comparison: every method x every seed.

    With a ``launcher`` (a config of ``configs/hydra/launcher/``: ``ray_cpu``, ``slurm_cpu``) that launcher
    runs them. Otherwise, with ``jobs`` > 1 and hydra-joblib-launcher installed, ``jobs`` runs go at once (one
    process and one torch thread each, ``configs/hydra/launcher/local_parallel.yaml``); else Hydra's basic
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
    if launcher is not None:
        cmd.append(f"hydra/launcher={launcher_config(launcher)}")
    elif jobs > 1 and joblib_available():
        launcher = (
            "local_parallel" if (config_dir() / "hydra" / "launcher" / "local_parallel.yaml").is_file() else "joblib"
        )
        cmd += [f"hydra/launcher={launcher}", f"hydra.launcher.n_jobs={int(jobs)}"]
    return cmd


def run_sweep(
    sweep_dir: str | Path,
    methods: Sequence[str],
    peers: Sequence[str] = (),
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    overrides: Sequence[str] = (),
    jobs: int = 2,
    quick: bool = False,
    spec: TaskComparison | None = None,
    resume: bool = False,
    progress_every: float = 60.0,
    launcher: str | None = None,
) -> int:
    """Run a comparison into ``sweep_dir``: the methods' multiruns (:func:`sweep_jobs`, longest first), then
    the peers (:func:`peer_commands`; their runs are short beside the learner's), ``jobs`` at a time, each
    next command as a slot frees. Every command runs even when one fails; the exit status is the first
    failure's, or 0. It prints its progress (runs finished of all, an estimate of the time left) every
    ``progress_every`` seconds. With ``resume`` only the runs without a ``summary.json`` run
    (:func:`missing_runs`): a comparison cut short is finished. With a Hydra ``launcher`` (Ray, Slurm: a config of
    ``configs/hydra/launcher/``) each multirun runs its jobs on it (:func:`sweep_jobs`)."""
    if peers:
        from .loop import require_peers

        require_peers()  # before any run: a missing extra says how to install it
    sweep_dir = Path(sweep_dir).resolve()
    seeds = [int(s) for s in seeds]
    todo = missing_runs(sweep_dir, [*methods, *peers], seeds) if resume else {m: seeds for m in [*methods, *peers]}
    multiruns: list[tuple[float, list[str]]] = []
    by_seeds: dict[tuple[int, ...], list[str]] = {}
    for method in methods:  # one set of multiruns per set of missing seeds
        if method in todo:
            by_seeds.setdefault(tuple(todo[method]), []).append(method)
    for group_seeds, group in by_seeds.items():
        multiruns += sweep_jobs(
            sweep_dir, group, group_seeds, overrides, jobs, quick=quick, spec=spec, launcher=launcher
        )
    commands = [cmd for _, cmd in sorted(multiruns, key=lambda job: -job[0])]
    commands += [
        cmd
        for peer in peers
        if peer in todo
        for cmd in peer_commands(sweep_dir, [peer], todo[peer], overrides, quick, spec=spec)
    ]
    total = (len(methods) + len(peers)) * len(seeds)
    left = sum(len(v) for v in todo.values())
    if resume:
        print(f"compare: resuming {sweep_dir}: {total - left} of {total} runs had finished, {left} to run", flush=True)
    rc = 0
    sweep_dir.mkdir(parents=True, exist_ok=True)
    with _Progress(sweep_dir, [*methods, *peers], seeds, total - left, progress_every):
        if commands:
            rc = run_commands(commands, jobs)
    return rc
