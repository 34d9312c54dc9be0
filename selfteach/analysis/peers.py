"""Published query strategies as references in the comparison: scikit-activeml on the task's grid.

Optional: ``pip install -e '.[peers]'`` (scikit-activeml, which brings scikit-learn and scipy); this
module imports them only when a peer runs. A peer is scikit-learn's ``MLPRegressor`` (61 logistic
hidden units, L-BFGS to convergence, its default L2 penalty) on real inputs (the position scaled to
the workspace box) and real outputs (each angle scaled to its joint range: the task's ``real`` output
code), run by the reference loop (:func:`selfteach.analysis.loop.run_reference`): ONE labelled example
of the reachable grid (``task.space.examples``, handed to it for free), then batches of 10 until 251
labels, scored after every batch as our methods are, its rows in the same label-budget tables.

The strategies (:data:`PEERS`):

- ``skactiveml_random``: ``RandomSampling``.
- ``skactiveml_gsx``: ``GreedySamplingX`` (far from the labelled inputs).
- ``skactiveml_gsi``: ``GreedySamplingTarget(method="GSi")`` (far in input and in predicted output,
  Wu et al. 2019's iGS). scikit-activeml's greedy sampling takes one target only (a 2-D ``y`` is
  refused: "y should be a 1d array"), so the four scaled angles are handed to it as one: their
  projection on the first principal axis of the regressor's predictions on the pool, recomputed every
  batch (the one-dimensional target that keeps most of the spread of the outputs). Our own iGS
  (``selection.strategy: igs``, ``rvm1_igs``) measures the four-dimensional distance;
  ``tests/analysis/test_peers.py`` checks that it picks what scikit-activeml's GSi picks on one target.

Each also runs as ``<name>_std`` (``PeerSettings.scaling: standard``): inputs in [-1, 1] and the
targets z-scored on the labelled examples, the usual preprocessing for scikit-learn's MLP, whose
L-BFGS (scipy's, stopping on a relative fall of the loss) ends far from the optimum on [0, 1] targets.

Each also runs as ``<name>_box`` (``PeerSettings.pool: box``): it picks from the whole grid of the
box, not only the reachable points; an unreachable pick costs a query and returns no label, as for
self-teaching. The plain names pick from the reachable grid: an oracle's pool, told in advance which
targets the arm can reach.

``python -m selfteach.analysis.peers --method skactiveml_gsi --seed 0 --out DIR [task.key=value ...]`` runs one
(or a Gaussian process of :mod:`selfteach.analysis.gp`); ``selfteach-compare --peers`` runs them beside our methods.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import torch
import yaml

from ..config.resources import config_dir
from ..config.settings import CodeSettings, TaskSettings
from ..tasks.task import GridTask, build_task_of
from .gp import GP_DESCRIPTIONS, GP_PEERS, gp_settings, run_gp
from .loop import INSTALL_HINT, require_peers, run_reference
from .pool import Pool

__all__ = [
    "PEERS",
    "GP_PEERS",
    "STANDARD",
    "BOX",
    "PEER_DESCRIPTIONS",
    "INSTALL_HINT",
    "PeerSettings",
    "PeerReference",
    "require_peers",
    "peer_task_settings",
    "peer_settings",
    "peer_name",
    "peer_family",
    "check_peer",
    "run_peer",
    "is_peer",
    "all_peers",
    "main",
]

PEERS: tuple[str, ...] = ("skactiveml_random", "skactiveml_gsi", "skactiveml_gsx")
# Each peer with scaling "standard" (PeerSettings.scaling): the name plus this suffix.
STANDARD = "_std"
# Each peer (either scaling) picking from the box's whole grid (PeerSettings.pool: box): the name plus this.
BOX = "_box"
PEER_DESCRIPTIONS = {
    "skactiveml_random": "scikit-activeml RandomSampling from the reachable grid, sklearn MLPRegressor (61 logistic, L-BFGS)",
    "skactiveml_gsi": "scikit-activeml GreedySamplingTarget(method=GSi) from the reachable grid, the same regressor "
    "(one target: the first principal axis of the predicted angles)",
    "skactiveml_gsx": "scikit-activeml GreedySamplingX from the reachable grid, the same regressor",
}
PEER_DESCRIPTIONS.update(
    {m + STANDARD: d + "; inputs in [-1, 1], targets z-scored" for m, d in PEER_DESCRIPTIONS.items()}
)
PEER_DESCRIPTIONS.update(
    {
        m + BOX: d.replace("from the reachable grid", "from the box's whole grid (unreachable picks cost a query)")
        for m, d in PEER_DESCRIPTIONS.items()
    }
)
PEER_DESCRIPTIONS.update(GP_DESCRIPTIONS)  # the Gaussian processes, run like a peer


def _parts(method: str) -> tuple[str, bool, bool]:
    """(base name, standard scaling, box pool) of a peer's name ``<base>[_std][_box]``."""
    box = method.endswith(BOX)
    method = method[: -len(BOX)] if box else method
    standard = method.endswith(STANDARD)
    return (method[: -len(STANDARD)] if standard else method), standard, box


def is_peer(method: str) -> bool:
    """A peer's name: one of :data:`PEERS`, optionally with the :data:`STANDARD` and then the :data:`BOX` suffix,
    or one of :data:`GP_PEERS` (the Gaussian process, selfteach/analysis/gp.py)."""
    return method in GP_PEERS or _parts(method)[0] in PEERS


def all_peers() -> tuple[str, ...]:
    """Every peer's name: each of :data:`PEERS` with either scaling and either pool, then :data:`GP_PEERS`."""
    return (*(p + std + box for p in PEERS for std in ("", STANDARD) for box in ("", BOX)), *GP_PEERS)


def peer_family(method: str) -> dict[str, str]:
    """How the figures tell a peer apart: its family (``peers``: scikit-activeml, ``gp``) and its pool."""
    return {"family": "gp" if method in GP_PEERS else "peers", "pool": "box" if method.endswith(BOX) else "reachable"}


def peer_settings(method: str, seed: int = 0, **kwargs) -> PeerSettings:
    """The settings of the peer called ``method`` (a ``_std`` name scales as ``standard``, a ``_box`` one picks
    from the box's whole grid)."""
    if not is_peer(method):
        raise ValueError(
            f"unknown peer {method!r}; the peers are {list(PEERS)} (each also with '{STANDARD}', then '{BOX}')"
        )
    base, standard, box = _parts(method)
    return PeerSettings(
        method=base,
        seed=seed,
        scaling="standard" if standard else "unit",
        pool="box" if box else "reachable",
        **kwargs,
    )


def peer_name(s: PeerSettings) -> str:
    """The run name of a peer's settings: the method and its suffixes."""
    return s.method + (STANDARD if s.scaling == "standard" else "") + (BOX if s.pool == "box" else "")


@dataclasses.dataclass
class PeerSettings:
    """One peer run: the strategy, the regressor and the label budget."""

    method: str = "skactiveml_gsi"
    seed: int = 0
    seed_examples: int = 1  # labelled before the first query
    batch: int = 10  # labels per query
    max_labels: int = 251
    max_queries: int = 1_000_000_000  # examples sent to the teacher (only the box pool wastes some)
    # reachable: the reachable grid (an oracle's pool); box: every grid point, unreachable picks cost a query
    pool: str = "reachable"
    hidden: int = 61
    activation: str = "logistic"
    alpha: float = 1.0e-4  # MLPRegressor's default L2 penalty
    max_iter: int = 10_000  # L-BFGS iterations: to convergence (tol below), not to the cap
    max_fun: int = 100_000
    tol: float = 1.0e-6
    # unit: inputs in [0, 1] over the box, targets the angles in [0, 1] over their joint ranges. standard:
    # inputs in [-1, 1], targets z-scored on the labelled examples (predictions mapped back):
    # scikit-learn's L-BFGS stops on a relative fall of its loss (scipy's ftol), which on [0, 1] targets
    # comes far from the optimum (docs/REPRODUCTION.md §3).
    scaling: str = "unit"


def _merged(base: dict, more: dict) -> dict:
    """``base`` with ``more``'s keys over it, nested dicts merged key by key."""
    out = dict(base)
    for k, v in more.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def peer_task_settings(overrides: Sequence[str] = ()) -> TaskSettings:
    """The task of ``rvm1_real`` (the rvm1 box, grid and teacher; one real output unit per angle, 7
    levels), as ``configs/`` compose it (``tests/analysis/test_peers.py`` checks), with ``task.key=value``
    overrides; other keys are ignored. ``task=<name>`` starts from ``configs/task/<name>.yaml`` instead (its
    output code one real unit per angle, 7 levels, unless an override says otherwise)."""
    task = dataclasses.asdict(TaskSettings(output_code=CodeSettings("real", 1, 7)))
    for item in overrides:
        key, _, value = item.partition("=")
        if key == "task":  # another task's file, read as the task group's entry (its defaults are TaskSettings')
            path = config_dir() / "task" / f"{value}.yaml"
            if not path.is_file():
                raise KeyError(f"task={value}: no configs/task/{value}.yaml")
            named = {k: v for k, v in (yaml.safe_load(path.read_text()) or {}).items() if k != "defaults"}
            task = {**_merged(dataclasses.asdict(TaskSettings()), named), "output_code": task["output_code"]}
            continue
        if not key.startswith("task."):
            continue
        *parents, last = key[len("task.") :].split(".")
        node = task
        for part in parents:
            node = node[part]
        if last not in node:
            raise KeyError(f"{key}: not a task setting")
        node[last] = yaml.safe_load(value)
    from ..run.model_io import task_settings_from_dict

    return task_settings_from_dict(task)


def check_peer(settings: PeerSettings, task_settings: TaskSettings) -> None:
    """A ValueError naming what is wrong with a peer's settings, before anything runs."""
    if settings.method not in PEERS:
        raise ValueError(f"unknown peer {settings.method!r}; the peers are {list(PEERS)}")
    if settings.scaling not in ("unit", "standard"):
        raise ValueError(f"peer scaling must be 'unit' or 'standard', got {settings.scaling!r}")
    if settings.pool not in ("reachable", "box"):
        raise ValueError(f"peer pool must be 'reachable' or 'box', got {settings.pool!r}")
    for key in ("max_labels", "max_queries", "batch", "seed_examples"):
        if int(getattr(settings, key)) < 1:
            raise ValueError(f"peer {key} must be at least 1, got {getattr(settings, key)!r}")
    if task_settings.output_code.kind != "real":
        raise ValueError("a peer regresses real outputs: task.output_code.kind must be 'real'")


class _Scaled:
    """A fitted MLPRegressor on scaled inputs and targets, predicting the angles scaled to their ranges."""

    def __init__(self, model, a: float = 1.0, b: float = 0.0, mean=0.0, std=1.0) -> None:
        self.model, self.a, self.b, self.mean, self.std = model, a, b, mean, std

    def predict(self, X: np.ndarray) -> np.ndarray:
        out = np.asarray(self.model.predict(X * self.a + self.b), dtype=np.float64).reshape(len(X), -1)
        return out * self.std + self.mean


def _projected(model: _Scaled, axis: np.ndarray, centre: np.ndarray):
    """The fitted regressor's predictions on one axis: the one target scikit-activeml's GSi takes."""
    from skactiveml.base import SkactivemlRegressor

    class Projected(SkactivemlRegressor):
        def __init__(self, model=None, axis=None, centre=None):
            super().__init__()
            self.model, self.axis, self.centre = model, axis, centre

        def fit(self, X, y, sample_weight=None):  # never called: query(fit_reg=False)
            raise NotImplementedError

        def predict(self, X):
            return (np.asarray(self.model.predict(X)).reshape(len(X), -1) - self.centre) @ self.axis

    return Projected(model, axis, centre)


class PeerReference:
    """A scikit-activeml strategy with scikit-learn's MLPRegressor, as the reference loop runs it."""

    centred = False  # positions in [0, 1]; the standard scaling maps them to [-1, 1] inside the fit

    def __init__(self, settings: PeerSettings) -> None:
        self.settings, self.name = settings, peer_name(settings)
        self.box = settings.pool == "box"
        self.iterations = 0  # L-BFGS iterations over every fit

    def begin(self, rng: np.random.RandomState) -> None:
        from skactiveml.pool import GreedySamplingTarget, GreedySamplingX, RandomSampling

        self.strategy = {
            "skactiveml_random": lambda: RandomSampling(random_state=rng),
            "skactiveml_gsx": lambda: GreedySamplingX(random_state=rng),
            "skactiveml_gsi": lambda: GreedySamplingTarget(method="GSi", random_state=rng),
        }[self.settings.method]()

    def fit(self, X: np.ndarray, Y: np.ndarray) -> tuple[_Scaled, dict]:
        """scikit-learn's MLPRegressor fitted to the labelled rows, scaled as ``settings.scaling`` says."""
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.neural_network import MLPRegressor

        s = self.settings
        model = MLPRegressor(
            hidden_layer_sizes=(s.hidden,),
            activation=s.activation,
            solver="lbfgs",
            alpha=s.alpha,
            max_iter=s.max_iter,
            max_fun=s.max_fun,
            tol=s.tol,
            random_state=s.seed,
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            if s.scaling == "unit":
                fitted = _Scaled(model.fit(X, Y))
            else:
                mean, std = Y.mean(axis=0), Y.std(axis=0)
                std = np.where(std > 1e-12, std, 1.0)
                model.fit(2.0 * X - 1.0, (Y - mean) / std)
                fitted = _Scaled(model, 2.0, -1.0, mean, std)
        self.iterations += model.n_iter_
        return fitted, {"net/hidden": s.hidden, "net/weight_updates": math.nan, "train/epochs": model.n_iter_}

    def pick(self, model: _Scaled, X: np.ndarray, Y: np.ndarray, pool: Pool, batch: int) -> np.ndarray:
        """The strategy's next ``batch`` among the rows not asked in vain (the labelled ones stay as its D); a
        RuntimeError if it repeats one."""
        rows = pool.open_rows()
        X, Y, labelled = X[rows], Y[rows], pool.labelled[rows]
        y = np.full(X.shape[0], np.nan)
        if self.settings.method == "skactiveml_gsi":  # one target: the predictions' first principal axis
            pred = np.asarray(model.predict(X)).reshape(X.shape[0], -1)
            centre = pred.mean(axis=0)
            _, _, vt = np.linalg.svd(pred - centre, full_matrices=False)
            y[labelled] = (Y[labelled] - centre) @ vt[0]
            picks = self.strategy.query(X, y, _projected(model, vt[0], centre), fit_reg=False, batch_size=batch)
        else:
            y[labelled] = 0.0  # only which rows are labelled matters to these strategies
            picks = self.strategy.query(X, y, batch_size=batch)
        picks = np.asarray(picks, dtype=int).reshape(-1)
        if labelled[picks].any() or len(set(picks.tolist())) != len(picks):
            raise RuntimeError(f"{self.name} picked a labelled or repeated example: {picks.tolist()}")
        return rows[picks]

    def summary(self, model) -> dict:
        return {"hidden_sizes": [self.settings.hidden], "epochs": self.iterations}


def run_peer(
    settings: PeerSettings, task_settings: TaskSettings, run_dir: str | Path, task: GridTask | None = None
) -> dict:
    """One peer run into ``run_dir`` (the reference loop, :func:`selfteach.analysis.loop.run_reference`); its
    summary (as ``summary.json``)."""
    require_peers()
    check_peer(settings, task_settings)
    task = task or build_task_of(task_settings, dtype=torch.float64)  # a task of any kind (ik, pose, ball, ...)
    start = time.perf_counter()  # the run's clock starts with learning, after the task is built, as ours does
    reference = PeerReference(settings)
    config = {
        "name": reference.name,
        "seed": settings.seed,
        "peer": dataclasses.asdict(settings),
        "task": dataclasses.asdict(task_settings),
    }
    return run_reference(reference, task, run_dir, config, start)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m selfteach.analysis.peers``: one peer run (or a Gaussian process's); the exit status."""
    p = argparse.ArgumentParser(
        prog="python -m selfteach.analysis.peers",
        description=f"One scikit-activeml peer or Gaussian-process run on the rvm1 task's grid ({INSTALL_HINT}).",
    )
    p.add_argument(
        "overrides",
        nargs="*",
        help="task.key=value (the task), stopping.max_labels=N, stopping.max_queries=N; others ignored",
    )
    p.add_argument(
        "--method",
        default="skactiveml_gsi",
        help=f"one of {list(PEERS)}, each also with '{STANDARD}', then '{BOX}', or {list(GP_PEERS)}",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--batch", type=int, default=PeerSettings.batch)
    p.add_argument("--out", required=True, help="the run directory")
    args = p.parse_args(argv)
    budgets = {}
    for item in args.overrides:
        key, _, value = item.partition("=")
        if key in ("stopping.max_labels", "stopping.max_queries"):
            budgets[key.partition(".")[2]] = int(value)
    torch.set_num_threads(1)
    task = peer_task_settings(args.overrides)
    if args.method in GP_PEERS:
        summary = run_gp(gp_settings(args.method, args.seed, batch=args.batch, **budgets), task, args.out)
    else:
        summary = run_peer(peer_settings(args.method, args.seed, batch=args.batch, **budgets), task, args.out)
    print(
        f"{args.method} seed {args.seed}: {summary['labelled']} labels, off-grid "
        f"{summary['offgrid_position_error_mm']:.1f} mm ({summary['wall_time']:.0f} s)"
    )
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
