"""A Gaussian process beside the nets: ``gp_random``, ``gp_alc`` and their ``_box`` forms in ``selfteach-compare``.

Optional, like the scikit-activeml peers (``pip install -e '.[peers]'``, which brings scikit-learn).
scikit-learn's ``GaussianProcessRegressor`` with an ARD RBF kernel (one length scale per coordinate,
times a constant) plus white noise, ``normalize_y`` (each target standardised on the labelled
examples), its marginal likelihood maximised by L-BFGS-B from the default start. It reads what the
nets read with ``network.inputs=coordinates network.input_scaling=centred``: the position scaled to
the workspace box, in [-1, 1]; it predicts the real output code (each angle over its joint range,
the task of ``rvm1_real``). The reference loop (:func:`selfteach.analysis.loop.run_reference`) runs it
as it runs the peers: ONE labelled example, then batches of 10 up to 251 labels, picked at random
(``gp_random``) or by ALC (``gp_alc``), from the reachable grid or (``_box``) from the box's whole grid.

``python -m selfteach.analysis.peers --method gp_random --seed 0 --out DIR`` runs one;
``selfteach-compare --methods gp_random`` runs it beside our methods.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from pathlib import Path

import numpy as np
import torch

from ..config.settings import TaskSettings
from ..tasks.task import GridTask, build_task_of
from .loop import require_peers, run_reference
from .pool import Pool

__all__ = ["GP_PEERS", "GP_DESCRIPTIONS", "GPSettings", "GPReference", "gp_settings", "run_gp", "make_gp"]

# The Gaussian-process methods; the peer runner (peers.py) runs them by these names. gp_alc picks the
# batch that most reduces the integrated predictive variance over the pool (Cohn, Ghahramani & Jordan
# 1996; selfteach/analysis/alc.py); a _box name picks from the box's whole grid, where an unreachable
# pick costs a query and brings no label.
GP_PEERS: tuple[str, ...] = ("gp_random", "gp_alc", "gp_random_box", "gp_alc_box")
_GP = "sklearn GaussianProcessRegressor (ARD RBF + white noise, normalize_y), inputs in [-1, 1]"
GP_DESCRIPTIONS = {
    "gp_random": f"random picks from the reachable grid, {_GP}",
    "gp_alc": f"ALC picks (Cohn et al. 1996: the most integrated variance removed) from the reachable grid, {_GP}",
    "gp_random_box": f"random picks from the box's whole grid (unreachable picks cost a query), {_GP}",
    "gp_alc_box": f"ALC picks from the box's whole grid (unreachable picks cost a query), {_GP}",
}


@dataclasses.dataclass
class GPSettings:
    """One GP run: its picks and pool (the method's name), the label budget, the kernel's starting values and bounds."""

    method: str = "gp_random"  # one of GP_PEERS: the picks (random, alc) and the pool (_box: the box's grid)
    seed: int = 0
    seed_examples: int = 1  # labelled before the first batch
    batch: int = 10  # labels per batch
    max_labels: int = 251
    max_queries: int = 1_000_000_000  # examples sent to the teacher (only the box pool wastes some)
    length_scale: float = 1.0  # ARD RBF: the starting length scale of every coordinate (inputs in [-1, 1])
    length_scale_bounds: tuple[float, float] = (1e-2, 1e2)
    noise: float = 1e-5  # WhiteKernel: the starting noise level (of the standardised targets)
    noise_bounds: tuple[float, float] = (1e-10, 1e-1)
    restarts: int = 0  # n_restarts_optimizer
    # Also start the marginal likelihood's optimiser from the last fit's kernel and keep the better of
    # the two optima: from the default start alone, 2 of 5 seeds fell to length scales of 0.01 (190 mm).
    warm_start: bool = True
    # A task without a grid (task.grid: false): the pool's random samples of the box (analysis.pool.Pool)
    pool_samples: int = 1000


def gp_settings(method: str, seed: int = 0, **kwargs) -> GPSettings:
    """The settings of the GP method ``method`` (one of :data:`GP_PEERS`), or a ValueError naming them."""
    if method not in GP_PEERS:
        raise ValueError(f"unknown GP method {method!r}; the GP methods are {list(GP_PEERS)}")
    return GPSettings(method, seed, **kwargs)


def make_gp(s: GPSettings, dims: int, kernel=None):
    """An unfitted ``GaussianProcessRegressor``: constant x ARD RBF + white noise, normalize_y; its
    optimiser starts from ``kernel`` (a fitted one's ``kernel_``) if given, else from the settings."""
    require_peers("sklearn")
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    if kernel is None:
        kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(
            length_scale=np.full(dims, s.length_scale), length_scale_bounds=s.length_scale_bounds
        ) + WhiteKernel(noise_level=s.noise, noise_level_bounds=s.noise_bounds)
    return GaussianProcessRegressor(
        kernel=kernel, normalize_y=True, n_restarts_optimizer=s.restarts, random_state=s.seed
    )


def _alc_picks(model, X: np.ndarray, pool: np.ndarray, labelled: np.ndarray, batch: int) -> np.ndarray:
    """``batch`` rows of ``X`` (among ``pool``, not ``labelled``) by greedy ALC under the fitted kernel: the
    reference set is the pool itself (a pool-based learner's input distribution)."""
    from .alc import alc_batch, posterior_covariance

    latent, noise = model.kernel_.k1, float(model.kernel_.k2.noise_level)  # constant x RBF; white noise
    xp, xd = X[pool], X[labelled]
    cov = posterior_covariance(latent(xp), latent(xp, xd), latent(xd), noise)
    return pool[alc_batch(cov, noise, ~labelled[pool], batch)]


class GPReference:
    """The Gaussian process with random or ALC picks, as the reference loop runs it."""

    centred = True  # the nets' centred coordinates, in [-1, 1]

    def __init__(self, settings: GPSettings) -> None:
        gp_settings(settings.method)  # a known method, or the error that names them
        self.settings, self.name = settings, settings.method
        self.box, self.alc = settings.method.endswith("_box"), settings.method.startswith("gp_alc")
        self.last_kernel = None

    def begin(self, rng: np.random.RandomState) -> None:
        self.rng = rng  # the random picks draw from the run's generator, after the seed examples

    def fit(self, X: np.ndarray, Y: np.ndarray):
        """The GP of the higher marginal likelihood, from the default start and (``warm_start``) the last fit's
        kernel; ties go to the default start."""
        from sklearn.exceptions import ConvergenceWarning

        s = self.settings
        starts = [None] + ([self.last_kernel] if s.warm_start and self.last_kernel is not None else [])
        fits = []
        for kernel in starts:
            gp = make_gp(s, X.shape[1], kernel)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvergenceWarning)
                fits.append(gp.fit(X, Y))
        model = max(fits, key=lambda m: m.log_marginal_likelihood_value_)
        self.last_kernel = model.kernel_
        fields = {
            "net/hidden": float("nan"),  # no hidden units
            "net/weight_updates": float("nan"),
            "gp/log_marginal_likelihood": float(model.log_marginal_likelihood_value_),
        }
        return model, fields

    def pick(self, model, X: np.ndarray, Y: np.ndarray, pool: Pool, batch: int) -> np.ndarray:
        if self.alc:
            return _alc_picks(model, X, pool.open_rows(), pool.labelled, batch)
        return self.rng.choice(np.flatnonzero(~pool.labelled & ~pool.wasted), size=batch, replace=False)

    def summary(self, model) -> dict:
        return {"hidden_sizes": [], "epochs": 0, "kernel": str(model.kernel_)}


def run_gp(
    settings: GPSettings, task_settings: TaskSettings, run_dir: str | Path, task: GridTask | None = None
) -> dict:
    """One run of a GP method (:data:`GP_PEERS`) into ``run_dir``; returns its summary (as ``summary.json``)."""
    require_peers("sklearn")
    reference = GPReference(settings)
    if task_settings.output_code.kind != "real":
        raise ValueError("the GP regresses real outputs: task.output_code.kind must be 'real'")
    task = task or build_task_of(task_settings, dtype=torch.float64)  # a task of any kind (ik, pose, ball, ...)
    start = time.perf_counter()  # the run's clock starts with learning, after the task is built, as ours does
    config = {
        "name": settings.method,
        "seed": settings.seed,
        "gp": dataclasses.asdict(settings),
        "task": dataclasses.asdict(task_settings),
    }
    return run_reference(reference, task, run_dir, config, start)
