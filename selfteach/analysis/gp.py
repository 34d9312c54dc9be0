"""A Gaussian process beside the nets (issue 19): ``gp_random`` in ``selfteach-compare``.

Optional, like the scikit-activeml peers (``pip install -e '.[peers]'``, which brings scikit-learn).
scikit-learn's ``GaussianProcessRegressor`` with an ARD RBF kernel (one length scale per coordinate,
times a constant) plus white noise, ``normalize_y`` (each target standardised on the labelled
examples), its marginal likelihood maximised by L-BFGS-B from the default start. It reads what the
nets read with ``network.inputs=coordinates network.input_scaling=centred``: the position scaled to
the workspace box, in [-1, 1]; it predicts the real output code (each angle over its joint range,
the task of ``rvm1_real``). Picks are random from the reachable grid, starting from ONE labelled
example, in batches of 10 up to 251 labels, as ``skactiveml_random``; after every batch it is scored
with :func:`selfteach.tasks.metrics.evaluate` on the same grid and off-grid targets, and its run
directory (``config.yaml``, ``metrics.jsonl``, ``summary.json``) joins the comparison's tables.

``python -m selfteach.analysis.peers --method gp_random --seed 0 --out DIR`` runs one;
``selfteach-compare --methods gp_random`` runs it beside our methods.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from pathlib import Path

import numpy as np
import torch

from ..config.settings import TaskSettings
from ..learner import run_summary
from ..tasks.metrics import evaluate
from ..tasks.task import Examples, IKTask
from .pool import Pool

__all__ = [
    "GP_PEERS",
    "GP_DESCRIPTIONS",
    "GPSettings",
    "gp_settings",
    "run_gp",
    "make_gp",
    "box_inputs",
    "require_sklearn",
]

# The Gaussian-process methods; the peer runner (peers.py) runs them by these names. gp_alc picks the
# batch that most reduces the integrated predictive variance over the pool (Cohn, Ghahramani & Jordan
# 1996; selfteach/analysis/alc.py, issue 20); a _box name picks from the box's whole grid, where an
# unreachable pick costs a query and brings no label.
GP_PEERS: tuple[str, ...] = ("gp_random", "gp_alc", "gp_random_box", "gp_alc_box")
_GP = "sklearn GaussianProcessRegressor (ARD RBF + white noise, normalize_y), inputs in [-1, 1]"
GP_DESCRIPTIONS = {
    "gp_random": f"random picks from the reachable grid, {_GP}",
    "gp_alc": f"ALC picks (Cohn et al. 1996: the most integrated variance removed) from the reachable grid, {_GP}",
    "gp_random_box": f"random picks from the box's whole grid (unreachable picks cost a query), {_GP}",
    "gp_alc_box": f"ALC picks from the box's whole grid (unreachable picks cost a query), {_GP}",
}
INSTALL_HINT = "pip install -e '.[peers]'"


def require_sklearn():
    """sklearn imported, or an ImportError that says how to install it."""
    try:
        import sklearn
    except ImportError as err:  # pragma: no cover - exercised where the extra is absent
        raise ImportError(f"gp_random needs scikit-learn: {INSTALL_HINT} ({err})") from err
    return sklearn


@dataclasses.dataclass
class GPSettings:
    """One GP run: random picks from the reachable grid, the kernel's starting values and bounds."""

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


def gp_settings(method: str, seed: int = 0, **kwargs) -> GPSettings:
    """The settings of the GP method ``method`` (one of :data:`GP_PEERS`), or a ValueError naming them."""
    if method not in GP_PEERS:
        raise ValueError(f"unknown GP method {method!r}; the GP methods are {list(GP_PEERS)}")
    return GPSettings(method, seed, **kwargs)


def _alc_picks(model, X: np.ndarray, pool: np.ndarray, labelled: np.ndarray, batch: int) -> np.ndarray:
    """``batch`` rows of ``X`` (among ``pool``, not ``labelled``) by greedy ALC under the fitted kernel: the
    reference set is the pool itself (a pool-based learner's input distribution)."""
    from .alc import alc_batch, posterior_covariance

    latent, noise = model.kernel_.k1, float(model.kernel_.k2.noise_level)  # constant x RBF; white noise
    xp, xd = X[pool], X[labelled]
    cov = posterior_covariance(latent(xp), latent(xp, xd), latent(xd), noise)
    return pool[alc_batch(cov, noise, ~labelled[pool], batch)]


def box_inputs(task: IKTask, positions: torch.Tensor) -> np.ndarray:
    """The coded coordinates of positions (N, 3) scaled to the box, in [-1, 1] (the nets' centred coordinates)."""
    low, high = task.low[task.axes], task.high[task.axes]
    coords = task.coordinates(positions.to(torch.float64))
    return (2.0 * (coords - low) / (high - low) - 1.0).numpy()


def make_gp(s: GPSettings, dims: int, kernel=None):
    """An unfitted ``GaussianProcessRegressor``: constant x ARD RBF + white noise, normalize_y; its
    optimiser starts from ``kernel`` (a fitted one's ``kernel_``) if given, else from the settings."""
    require_sklearn()
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    if kernel is None:
        kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(
            length_scale=np.full(dims, s.length_scale), length_scale_bounds=s.length_scale_bounds
        ) + WhiteKernel(noise_level=s.noise, noise_level_bounds=s.noise_bounds)
    return GaussianProcessRegressor(
        kernel=kernel, normalize_y=True, n_restarts_optimizer=s.restarts, random_state=s.seed
    )


class _Predictor:
    """The fitted GP as a torch callable on scaled positions (what metrics.evaluate calls)."""

    def __init__(self, model) -> None:
        self.model = model

    def __call__(self, inputs: torch.Tensor) -> torch.Tensor:
        out = np.asarray(self.model.predict(inputs.numpy()), dtype=np.float64)
        return torch.from_numpy(out.reshape(inputs.shape[0], -1))


def run_gp(settings: GPSettings, task_settings: TaskSettings, run_dir: str | Path, task: IKTask | None = None) -> dict:
    """One run of a GP method (:data:`GP_PEERS`) into ``run_dir``; returns its summary (as ``summary.json``)."""
    require_sklearn()
    from sklearn.exceptions import ConvergenceWarning
    from threadpoolctl import threadpool_limits

    s = settings
    gp_settings(s.method)  # a known method, or the error that names them
    box, alc = s.method.endswith("_box"), s.method.startswith("gp_alc")
    if task_settings.output_code.kind != "real":
        raise ValueError("the GP regresses real outputs: task.output_code.kind must be 'real'")
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    task = task or IKTask.from_settings(task_settings, dtype=torch.float64)
    grid, offgrid = task.space.examples, task.offgrid
    X_grid, X_off = box_inputs(task, grid.positions), box_inputs(task, offgrid.positions)
    rng = np.random.RandomState(s.seed)
    pool = Pool(task, box, s.seed_examples, rng)
    X, Y = box_inputs(task, pool.positions), pool.targets
    history, step, last_kernel = [], 0, None
    with threadpool_limits(limits=1):
        while True:
            step += 1
            starts = [None] + ([last_kernel] if s.warm_start and last_kernel is not None else [])
            fits = []
            for kernel in starts:
                gp = make_gp(s, X.shape[1], kernel)
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", ConvergenceWarning)
                    fits.append(gp.fit(X[pool.labelled], Y[pool.labelled]))
            # the higher marginal likelihood; ties to the default start
            model = max(fits, key=lambda m: m.log_marginal_likelihood_value_)
            last_kernel = model.kernel_
            count, queries = pool.count, pool.queries
            record = {
                "step": step,
                "train/size": count,
                "search/queries": queries,
                "search/labelled": count,
                "search/unreachable": queries - count,
                "search/wasted_share": (queries - count) / max(queries, 1),
                "net/hidden": math.nan,  # no hidden units
                "net/weight_updates": math.nan,
                "gp/log_marginal_likelihood": float(model.log_marginal_likelihood_value_),
            }
            net = _Predictor(model)
            for prefix, ex, x in (("grid/", grid, X_grid), ("offgrid/", offgrid, X_off)):
                scaled = Examples(ex.positions, ex.values, torch.from_numpy(x), ex.targets.to(torch.float64))
                for k, v in evaluate(net, scaled, task).items():
                    record[prefix + k] = v
            left, unasked, reason = pool.budget(s.max_labels, s.max_queries)
            record["stop_reason"] = reason
            record["search/budget_left"] = left
            record["time/wall"] = time.perf_counter() - start
            history.append(record)
            if reason is not None:
                break
            batch = min(s.batch, left, unasked)
            if alc:
                picks = _alc_picks(model, X, pool.open_rows(), pool.labelled, batch)
            else:
                picks = rng.choice(np.flatnonzero(~pool.labelled & ~pool.wasted), size=batch, replace=False)
            pool.add(picks, step)
    last = history[-1]
    summary = run_summary(
        task,
        last,
        stop_reason=last["stop_reason"],
        method=s.method,
        steps=step,
        hidden_sizes=[],
        train_size=last["train/size"],
        queries=last["search/queries"],
        labelled=last["search/labelled"],
        unreachable=last["search/unreachable"],
        weight_updates=math.nan,
        epochs=0,
        wall_time=time.perf_counter() - start,
    )
    summary["kernel"] = str(model.kernel_)
    config = {"name": s.method, "seed": s.seed, "gp": dataclasses.asdict(s), "task": dataclasses.asdict(task_settings)}
    pool.write_run_files(run_dir, summary, grid, history, config)
    return summary
