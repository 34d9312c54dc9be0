"""The benchmark table: every figure beside its reference, measured in the same process (docs/BENCHMARKS.md).

``python scripts/bench.py`` (``make bench``) is the command; :func:`measure` runs every row and
:func:`table` prints them. Each row is a function of its own, for tests and probes, and the rows are data
read by those two: :data:`BENCH_ROWS` (what each measures, what it needs, when the table has it) and
:data:`LINES` (how each prints, in the table's order).

Rows (each a ratio, since these machines are noisy and shared):
  gemm        single-thread GEMM, float32 and float64 (the pass's dtype), small (250x30 @ 30x61) and large;
              the bound on weight modifications per second is large-GEMM FLOP/s / 6 (forward 2, backward
              4 FLOP a weight and pattern: one multiply-add forward, two backward: input gradient and
              weight gradient); float32 for the SGD/Adam rows, float64 for L-BFGS
  driver      one L-BFGS function evaluation at (N, h) = (250, 61) of the 30-h-24 net, optimiser step
              included: our driver (selfteach.nets.lbfgs) against scipy's L-BFGS-B and torch.optim.LBFGS
              on the same pass, each against the pass's float64 FLOP time (the GEMM bound)
  sklearn     one fit to convergence, scikit-learn MLPRegressor(solver="lbfgs") against ours on identical
              data (3 real inputs in [-1, 1], z-scored angles, h = 21 and 61, N = 51, 101, 251, the same
              initial weights); ours stopped at the objective value sklearn's fit ends at
  random      rvm1_random to 251 labels against the skactiveml_random_std peer (python -m
              selfteach.analysis.peers), seed 0, each one process, side by side
  time_to_accuracy
              speed at equal accuracy, from the runs' records (:func:`time_to_error`): the wall time and
              labels at which rvm1_random's off-grid error first falls to the skactiveml_random_std peer's
              error at 251 labels, against the peer's time to 251 labels; rvm1_random_k5's and gp_random's
              to 1.0 mm off-grid. Each pair twice: every phase to convergence (the comparison's schedule), and
              with full fits every 25 labels (FULL_FITS), each beside its own reference run. Seed 0, one
              process each, one after the other, under the comparison's budget (configs/comparison/rvm1.yaml).
              planar3's comparison has no peer, so no planar3 pair
  adaptation  weight modifications per second (T per second: weights x patterns per epoch) of the
              30-h-24 net, full batch, for every optimizer in selfteach.nets.adaptation.OPTIMIZERS but lm, as % of the bound
  per_pattern the paper's per-pattern SGD (batch_size 1) against full batch at (250, 61), ms per epoch
  evaluation  the grid and off-grid metrics of one step (metrics.evaluate): the teacher's cached forward
              kinematics against pytorch-kinematics' chain
  teacher     labels per second, one batch of targets against one target at a time
  creation    offspring per second of Creation.breed against a DEAP loop (roulette parents, cxTwoPoint,
              mutFlipBit) on the same parents, at 20 and at 20,000 children (DEAP: the ``bench`` extra)
  end_to_end  a short rvm1 run (quick: smoke): its wall time split by the run's own phase timers
  scaling     seconds per selection step against |D| and h (that run's records); a 4-job smoke sweep
              with the joblib launcher at n_jobs 1 and 2

Apart from the table, :func:`headline` runs the README's main job (``selfteach-train +experiment=rvm1``)
for some seeds and :func:`band` spreads its figures (h, labels, T, off-grid mm) over them: one seed's
exact path depends on the CPU's floating point, so the claim is the band, not one machine's digits.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import math
import os
import random
import statistics
import subprocess
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeGuard, cast

import torch

from ..config.settings import AdaptationSettings, CreationSettings, ExperimentSettings, TaskSettings
from ..learner import PHASES
from ..nets.adaptation import OPTIMIZERS, make_adaptation
from ..nets.backprop import FlatMLP
from ..nets.lbfgs import LBFGS
from ..nets.lm import LevenbergMarquardt
from ..nets.network import GrowingMLP
from ..search.creation import Creation
from ..tasks.task import IKTask

BENCH_HINT = "pip install -e '.[bench]'"  # DEAP and the joblib launcher (make bench installs them)
# The checkout (or site-packages) that holds this package: the subprocess runs import it from there.
PACKAGE_PARENT = Path(__file__).resolve().parents[2]

# The adaptation rows' optimisers: every one but Levenberg-Marquardt, whose step is its normal equations
# (N·O·n² multiply-adds: 68 GFLOP at (250, 61) with 24 outputs), which T does not count, so a rate of T
# says nothing about it; it is measured as a learner at equal labels (docs/BENCHMARKS.md).
ADAPTATION_OPTIMIZERS = tuple(o for o in OPTIMIZERS if o != "lm")

FLOP_PER_WEIGHT_UPDATE = 6  # forward 2 (multiply-add), backward 4 (input and weight gradients)
SIZES = ((50, 6), (250, 61), (934, 61), (600, 200))  # (N patterns, h hidden units) of the 30-h-24 net
LEARNING_RATES = {"sgd": 0.1, "adam": 0.01}  # others (lbfgs): the AdaptationSettings default


def timed(fn, min_seconds: float, repeats: int = 5) -> float:
    """Median seconds of one call of ``fn``, each sample looping long enough to be measurable."""
    fn()
    start = time.perf_counter()
    fn()
    once = max(time.perf_counter() - start, 1e-7)
    loops = max(1, int(min_seconds / repeats / once))
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(loops):
            fn()
        samples.append((time.perf_counter() - start) / loops)
    return statistics.median(samples)


# ----------------------------------------------------------------------------------- rows
def gemm(quick: bool) -> dict:
    g = torch.Generator().manual_seed(0)
    big = 512 if quick else 2048
    a, b = torch.rand(big, big, generator=g), torch.rand(big, big, generator=g)
    x, w = torch.rand(250, 30, generator=g), torch.rand(30, 61, generator=g)
    large = 2 * big**3 / timed(lambda: a @ b, 0.2 if quick else 1.0)
    small = 2 * 250 * 30 * 61 / timed(lambda: x @ w, 0.05 if quick else 0.3)
    a64, b64 = a.double(), b.double()
    large64 = 2 * big**3 / timed(lambda: a64 @ b64, 0.2 if quick else 1.0)
    return {
        "large_n": big,
        "large_flops": large,
        "large_flops_float64": large64,
        "small_flops": small,
        "small_vs_large": small / large,
        "bound_weight_updates_per_s": large / FLOP_PER_WEIGHT_UPDATE,
        "bound_weight_updates_per_s_float64": large64 / FLOP_PER_WEIGHT_UPDATE,
    }


def adaptation(task: IKTask, bound: float, bound64: float, quick: bool) -> list[dict]:
    x, y = task.space.examples.inputs, task.space.examples.targets
    rows = []
    for name in ADAPTATION_OPTIMIZERS:
        for n, h in SIZES:
            n = min(n, len(x))
            xs, ys = x[:n], y[:n]
            gen = torch.Generator().manual_seed(0)
            dtype = torch.float64 if name == "lbfgs" else torch.float32  # network.dtype auto
            net = GrowingMLP(x.shape[1], y.shape[1], [h], generator=gen, dtype=dtype, output_activation="identity")
            kwargs: dict[str, Any] = {"learning_rate": LEARNING_RATES[name]} if name in LEARNING_RATES else {}
            # precision tiny: never reached, so every call runs exactly max_iterations epochs.
            adapt = make_adaptation(
                AdaptationSettings(batch_size=0, precision=1e-9, max_iterations=3, optimizer=name, **kwargs), gen
            )
            opt = adapt.make_optimizer(net)
            start = time.perf_counter()
            adapt.train(net, opt, xs, ys)  # warm-up, and a first estimate of an epoch
            per_epoch = (time.perf_counter() - start) / 3
            epochs = max(5, min(5000, int((0.05 if quick else 0.4) / max(per_epoch, 1e-6))))
            start = time.perf_counter()
            result = adapt.train(net, opt, xs, ys, budget=epochs)
            seconds = time.perf_counter() - start
            rate = result.weight_updates / seconds
            bound_here = bound64 if name == "lbfgs" else bound  # L-BFGS runs in float64
            rows.append(
                {
                    "optimizer": name,
                    "N": n,
                    "h": h,
                    "weights": net.num_weights,
                    "epochs": result.epochs,
                    "seconds": seconds,
                    "ms_per_epoch": seconds / max(result.epochs, 1) * 1e3,
                    "weight_updates_per_s": rate,
                    "percent_of_bound": 100.0 * rate / bound_here,
                    "bound_dtype": "float64" if name == "lbfgs" else "float32",
                }
            )
    return rows


def per_pattern(task: IKTask, full: list[dict], quick: bool) -> dict:
    """The paper's per-pattern rule (batch_size 1) against full batch, SGD at (250, 61): ms per epoch."""
    x, y = task.space.examples.inputs, task.space.examples.targets
    n, h = 250, 61
    gen = torch.Generator().manual_seed(0)
    net = GrowingMLP(x.shape[1], y.shape[1], [h], generator=gen)
    adapt = make_adaptation(AdaptationSettings(learning_rate=0.1, batch_size=1, precision=1e-9, max_iterations=1), gen)
    opt = adapt.make_optimizer(net)
    adapt.train(net, opt, x[:n], y[:n])
    epochs = 1 if quick else 5
    start = time.perf_counter()
    adapt.train(net, opt, x[:n], y[:n], budget=epochs)
    ms = (time.perf_counter() - start) / epochs * 1e3
    batch = next(a for a in full if (a["optimizer"], a["N"], a["h"]) == ("sgd", n, h))
    return {
        "N": n,
        "h": h,
        "ms_per_epoch": ms,
        "full_batch_ms_per_epoch": batch["ms_per_epoch"],
        "full_batch_vs_per_pattern": ms / batch["ms_per_epoch"],
    }


def evaluation(task: IKTask, quick: bool) -> dict:
    from selfteach.tasks.metrics import evaluate

    net = GrowingMLP(task.num_inputs, task.num_outputs, [61], generator=torch.Generator().manual_seed(0))

    def step() -> None:
        evaluate(net, task.space.examples, task)
        evaluate(net, task.offgrid, task)

    cached = timed(step, 0.1 if quick else 1.0)
    path, task.teacher._path = task.teacher._path, None  # the chain's own forward kinematics
    try:
        chain = timed(step, 0.1 if quick else 1.0)
    finally:
        task.teacher._path = path
    return {
        "grid": len(task.space.examples),
        "offgrid": len(task.offgrid),
        "ms_per_step": cached * 1e3,
        "chain_ms_per_step": chain * 1e3,
        "chain_vs_cached": chain / cached,
    }


def teacher(task: IKTask, quick: bool) -> dict:
    s = TaskSettings()
    g = torch.Generator().manual_seed(0)
    low, high = torch.tensor(s.workspace_low), torch.tensor(s.workspace_high)
    n, singles = (100, 5) if quick else (1000, 50)
    targets = (torch.rand(n, 3, generator=g) * (high - low) + low).double()
    t = task.teacher
    batch = timed(lambda: t.label(targets), 0.1 if quick else 2.0, repeats=3)
    start = time.perf_counter()
    for i in range(singles):
        t.label(targets[i : i + 1])
    single = (time.perf_counter() - start) / singles
    return {
        "targets": n,
        "singles_timed": singles,
        "batch_labels_per_s": n / batch,
        "single_labels_per_s": 1.0 / single,
        "batch_vs_single": single * n / batch,
        "reachable": float(t.label(targets)[1].float().mean()),
    }


def require_deap():
    """DEAP's (base, creator, tools), imported here only: an ImportError that says how to install it."""
    try:
        from deap import base, creator, tools
    except ImportError as err:
        raise ImportError(f"the creation rows' reference loop needs DEAP: {BENCH_HINT} ({err})") from err
    return base, creator, tools


def _deap_breed(parents: list, fitness: list, count: int, mu: float) -> Callable[[], list]:
    base, creator, tools = require_deap()

    if not hasattr(creator, "BenchFitness"):
        creator.create("BenchFitness", base.Fitness, weights=(1.0,))
        creator.create("BenchIndividual", list, fitness=creator.BenchFitness)
    population = []
    for row, f in zip(parents, fitness):
        ind = creator.BenchIndividual(row)
        ind.fitness.values = (f,)
        population.append(ind)

    def breed() -> list:
        chosen = tools.selRoulette(population, count + count % 2)
        children: list = []
        for i in range(0, len(chosen), 2):
            a, b = creator.BenchIndividual(chosen[i]), creator.BenchIndividual(chosen[i + 1])
            tools.cxTwoPoint(a, b)
            tools.mutFlipBit(a, mu)
            tools.mutFlipBit(b, mu)
            children += (a, b)
        return children[:count]

    return breed


def creation(task: IKTask, quick: bool) -> list[dict]:
    g = torch.Generator().manual_seed(0)
    space = task.space.examples
    train = space.take(torch.randperm(len(space), generator=g)[:250])
    scores = torch.rand(250, generator=g, dtype=torch.float64) + 1e-3  # criticality e_p > 0
    c = Creation(task, CreationSettings())
    try:
        breed_deap = _deap_breed([[int(v) for v in r] for r in train.inputs.tolist()], scores.tolist(), 0, c.mu)
    except ImportError as err:  # the rows stand without their reference (NaN), and say why
        warnings.warn(str(err), stacklevel=2)
        breed_deap = None
    rows = []
    for count in (20, 2000 if quick else 20000):
        ours = timed(lambda count=count: c.breed(train, scores, g, count), 0.05 if quick else 0.5)
        row = {"children": count, "parents": len(train), "offspring_per_s": count / ours}
        if breed_deap is not None:
            random.seed(0)
            deap_fn = _deap_breed([[int(v) for v in r] for r in train.inputs.tolist()], scores.tolist(), count, c.mu)
            theirs = timed(deap_fn, 0.1 if quick else 1.0, repeats=3)
            row.update({"deap_offspring_per_s": count / theirs, "vs_deap": theirs / ours})
        else:
            row.update({"deap_offspring_per_s": math.nan, "vs_deap": math.nan})
        rows.append(row)
    return rows


def end_to_end_overrides(quick: bool, seconds: float) -> list[str]:
    """The end-to-end row's run as ``selfteach-train`` overrides: rvm1 cut at ``seconds`` (quick: smoke)."""
    overrides = [
        "+experiment=smoke" if quick else "+experiment=rvm1",
        "logging.console=false",
        "logging.figures=false",
        "logging.save_model=false",
        "logging.tensorboard=true",
    ]
    if not quick:
        overrides.append(f"stopping.max_seconds={seconds}")
    return overrides


def end_to_end(settings: ExperimentSettings, run_dir: Path) -> tuple[dict, list[dict]]:
    """One run in this process (``settings`` composed from :func:`end_to_end_overrides` by the caller, as
    ``selfteach.cli.compose_settings`` does): its wall time split by its phase timers, and its steps."""
    from ..run.experiment import run_experiment

    start = time.perf_counter()
    summary = run_experiment(settings, run_dir)
    total = time.perf_counter() - start
    history = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    wall = summary["wall_time"]
    row = {
        "experiment": settings.name,
        "steps": summary["steps"],
        "stop_reason": summary["stop_reason"],
        "wall_time": wall,
        "process_seconds": total,
        "weight_updates": summary["weight_updates"],
        "weight_updates_vs_paper": summary["weight_updates"] / 11.6e9,
        "grid_G": summary["grid_G"],
        "timers_sum_vs_wall": sum(summary[f"time_{p}"] for p in PHASES) / wall,
    }
    for p in PHASES:
        row[f"{p}_seconds"] = summary[f"time_{p}"]
        row[f"{p}_fraction"] = summary[f"time_{p}"] / wall
    row["evaluation_ms_per_step"] = summary["time_evaluation"] / max(summary["steps"], 1) * 1e3
    steps, prev = [], {"time/wall": 0.0, "time/adaptation": 0.0}
    for r in history:
        steps.append(
            {
                "step": r["step"],
                "train_size": r["train/size"],
                "hidden": r["net/hidden"],
                "epochs": r["train/epochs"],
                "seconds": r["time/wall"] - prev["time/wall"],
                "adaptation_seconds": r["time/adaptation"] - prev["time/adaptation"],
            }
        )
        prev = r
    return row, steps


def _flop(n: int, sizes: list[int]) -> float:
    """FLOP of one forward and backward pass over n patterns (6 a weight and pattern)."""
    return FLOP_PER_WEIGHT_UPDATE * n * sum(o * i + o for i, o in zip(sizes[:-1], sizes[1:]))


def driver(task: IKTask, flops64: float, quick: bool) -> dict:
    """ms per function evaluation at (250, 61), optimiser step included: ours, scipy's L-BFGS-B, torch's LBFGS.

    Every driver runs the same pass in ``torch.inference_mode`` (as the learner's phases do), from the same
    start; the four are measured in turn, ``repeats`` rounds, and each figure is the median of its rounds.
    """
    import numpy as np
    import scipy.optimize
    from threadpoolctl import threadpool_limits  # scipy's BLAS on one thread, like everything else here

    x, y = task.space.examples.inputs[:250].double(), task.space.examples.targets[:250].double()
    n, h = x.shape[0], 61
    iters = 60 if quick else 400
    repeats = 1 if quick else 3

    def fresh() -> FlatMLP:
        net = GrowingMLP(x.shape[1], y.shape[1], [h], generator=torch.Generator().manual_seed(0), dtype=torch.float64)
        net.output_activation = "identity"
        return FlatMLP(net, x, y, 1e-4)

    def ours() -> tuple[float, int]:
        flat = fresh()
        start = time.perf_counter()
        res = LBFGS(flat.theta, flat.grad, flat.loss_and_grad, 20).minimize(iters, 100 * iters)
        return time.perf_counter() - start, res.evaluations

    def scipy_lbfgsb() -> tuple[float, int]:
        flat = fresh()

        def fun(theta: np.ndarray):
            flat.theta.copy_(torch.from_numpy(theta))
            return float(flat.loss_and_grad()), flat.grad.numpy().copy()

        start = time.perf_counter()
        with threadpool_limits(1):
            out = scipy.optimize.minimize(
                fun,
                flat.theta.numpy().copy(),
                jac=True,
                method="L-BFGS-B",
                options={"maxiter": iters, "maxfun": 100 * iters, "maxcor": 20, "ftol": 0.0, "gtol": 0.0},
            )
        return time.perf_counter() - start, int(out.nfev)

    def torch_lbfgs() -> tuple[float, int]:  # the same pass behind PyTorch's own L-BFGS
        flat = fresh()
        flat.theta.grad = flat.grad
        opt = torch.optim.LBFGS(
            [flat.theta],
            lr=1.0,
            max_iter=iters,
            max_eval=100 * iters,
            history_size=20,
            line_search_fn="strong_wolfe",
            tolerance_grad=0.0,
            tolerance_change=0.0,
        )
        start = time.perf_counter()
        opt.step(flat.loss_and_grad)
        return time.perf_counter() - start, flat.evaluations

    rows: dict[str, float] = {"N": n, "h": h, "history": 20, "iterations": iters, "repeats": repeats}
    samples: dict[str, list[float]] = {"pass": [], "ours": [], "scipy": [], "torch": []}
    with torch.inference_mode():
        flat = fresh()
        rows["weights"] = flat.num_weights
        for _ in range(repeats):
            samples["pass"].append(timed(flat.loss_and_grad, 0.1 if quick else 0.5))
            for key, run in (("ours", ours), ("scipy", scipy_lbfgsb), ("torch", torch_lbfgs)):
                seconds, evaluations = run()
                samples[key].append(seconds / evaluations)
                rows[f"{key}_evaluations"] = evaluations
    rows["flop"] = _flop(n, flat.sizes)
    rows["bound_ms"] = rows["flop"] / flops64 * 1e3
    for key, values in samples.items():
        rows[f"{key}_ms"] = statistics.median(values) * 1e3
        rows[f"{key}_percent_of_bound"] = 100.0 * rows["bound_ms"] / rows[f"{key}_ms"]
    return rows


def sklearn_init(net: GrowingMLP, seed: int) -> None:
    """scikit-learn's initial weights for MLPRegressor(random_state=seed, activation="logistic"): per layer
    Glorot-uniform with bound sqrt(2 / (fan_in + fan_out)), the coefficients then the intercepts, drawn
    from one RandomState in that order (MLPRegressor._init_coef)."""
    import numpy as np

    rs = np.random.RandomState(seed)
    with torch.no_grad():
        for lin in net.layers:
            fan_in, fan_out = lin.in_features, lin.out_features
            bound = math.sqrt(2.0 / (fan_in + fan_out))
            lin.weight.copy_(torch.from_numpy(rs.uniform(-bound, bound, (fan_in, fan_out)).T.copy()))
            lin.bias.copy_(torch.from_numpy(rs.uniform(-bound, bound, fan_out)))


SKLEARN_ALPHA = 1e-4  # MLPRegressor's default L2 penalty
SKLEARN_CASES = ((51, 21), (101, 21), (251, 21), (51, 61), (101, 61), (251, 61))  # (N picks, h hidden units)


def sklearn_case(task: IKTask, n: int, h: int, seed: int) -> dict:
    """One case of the scikit-learn rows: ``n`` random picks of the reachable grid (the position scaled to
    [-1, 1] over the box, the angles z-scored on the picks), ``MLPRegressor(solver="lbfgs")`` fitted and
    timed, its final objective in our units (``target``) and our net with scikit-learn's initial weights."""
    import warnings

    import numpy as np
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPRegressor
    from threadpoolctl import threadpool_limits

    grid = task.space.examples
    low, high = task.low[task.axes], task.high[task.axes]
    positions = 2.0 * (task.coordinates(grid.positions.double()) - low) / (high - low) - 1.0
    pick = torch.from_numpy(np.random.RandomState(100 + seed).choice(len(grid), n, replace=False))
    x = positions[pick]
    y = grid.angles.double()[pick]
    y = (y - y.mean(0)) / y.std(0)
    mlp = MLPRegressor(
        hidden_layer_sizes=(h,),
        activation="logistic",
        solver="lbfgs",
        alpha=SKLEARN_ALPHA,
        max_iter=10_000,
        max_fun=100_000,
        tol=1e-6,
        random_state=seed,
    )
    with warnings.catch_warnings(), threadpool_limits(1):
        warnings.simplefilter("ignore", ConvergenceWarning)
        start = time.perf_counter()
        mlp.fit(x.numpy(), y.numpy())
        seconds = time.perf_counter() - start
    o = y.shape[1]
    net = GrowingMLP(3, o, [h], dtype=torch.float64, output_activation="identity")
    sklearn_init(net, seed)
    return {
        "x": x,
        "y": y,
        "sklearn_s": seconds,
        "sklearn_iterations": int(mlp.n_iter_),
        # sklearn: SSE/(2 N O) + α‖W‖²/(2N); ours: SSE + α O ‖W‖²
        "target": 2.0 * n * o * float(mlp.loss_),
        "weight_decay": SKLEARN_ALPHA * o,
        "net": net,
    }


def fit_to_target(case: dict, optimizer: str = "lbfgs"):
    """Our L-BFGS (m = 10, like scikit-learn's) or Levenberg-Marquardt (``optimizer="lm"``) from the case's
    net until its objective is at or below the case's target, in inference mode as the learner's phases
    run: (seconds, FitResult; reason "fitted" once the target is reached)."""
    flat = FlatMLP(case["net"], case["x"], case["y"], case["weight_decay"])
    target = case["target"]
    start = time.perf_counter()
    with torch.inference_mode():
        driver: LBFGS | LevenbergMarquardt
        if optimizer == "lm":
            driver = LevenbergMarquardt(flat)
        else:
            driver = LBFGS(flat.theta, flat.grad, flat.loss_and_grad, 10)
        res = driver.minimize(100_000, 1_000_000, check_every=1, check=lambda _i, f: "fitted" if f <= target else None)
    return time.perf_counter() - start, res


def versus_sklearn(task: IKTask, quick: bool) -> list[dict]:
    """One fit to convergence: MLPRegressor(solver="lbfgs") against ours stopped at sklearn's final objective."""
    cases = ((51, 21), (251, 61)) if quick else SKLEARN_CASES
    seeds = (0,) if quick else (0, 1, 2)
    rows = []
    for n, h in cases:
        samples = []
        for seed in seeds:
            case = sklearn_case(task, n, h, seed)
            theirs = case["sklearn_s"]
            ours, res = fit_to_target(case)
            samples.append(
                {
                    "sklearn_s": theirs,
                    "ours_s": ours,
                    "sklearn_iterations": case["sklearn_iterations"],
                    "ours_iterations": res.iterations,
                    "reached": res.reason == "fitted",
                }
            )
        rows.append(
            {
                "N": n,
                "h": h,
                "seeds": len(seeds),
                "sklearn_s": statistics.median(r["sklearn_s"] for r in samples),
                "ours_s": statistics.median(r["ours_s"] for r in samples),
                "ratio": statistics.median(r["ours_s"] / r["sklearn_s"] for r in samples),
                "sklearn_iterations": statistics.median(r["sklearn_iterations"] for r in samples),
                "ours_iterations": statistics.median(r["ours_iterations"] for r in samples),
                "reached": sum(r["reached"] for r in samples),
            }
        )
    return rows


def our_command(experiment: str, run_dir: Path, overrides: Sequence[str] = (), seed: int = 0) -> list[str]:
    """One ``selfteach-train`` run of ``experiment`` into ``run_dir`` as a command line: console, TensorBoard,
    figures and the saved model off (no record changes)."""
    return [
        sys.executable,
        "-m",
        "selfteach",
        f"+experiment={experiment}",
        *overrides,
        f"seed={seed}",
        "logging.console=false",
        "logging.tensorboard=false",
        "logging.figures=false",
        "logging.save_model=false",
        f"hydra.run.dir={run_dir}",
    ]


def peer_command(method: str, run_dir: Path, seed: int = 0) -> list[str]:
    """One reference run (a scikit-activeml peer or a GP, ``python -m selfteach.analysis.peers``) as a command line."""
    return [
        sys.executable,
        "-m",
        "selfteach.analysis.peers",
        "--method",
        method,
        "--seed",
        str(seed),
        "--out",
        str(run_dir),
    ]


def launch(cmd: Sequence[str], run_dir: Path) -> tuple[float, dict, list[dict]]:
    """Run ``cmd`` (a run into ``run_dir``) as a subprocess of this checkout: its process seconds, summary and records."""
    env = {**os.environ, "PYTHONPATH": str(PACKAGE_PARENT)}
    start = time.perf_counter()
    done = subprocess.run(list(cmd), capture_output=True, text=True, cwd=PACKAGE_PARENT, env=env)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
    seconds = time.perf_counter() - start
    summary = json.loads((run_dir / "summary.json").read_text())
    history = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines() if line.strip()]
    return seconds, summary, history


def random_vs_peer(out: Path, pair: AccuracyPair | None = None) -> dict:
    """Our run against a peer's, seed 0, one process each, side by side (``pair``, default :data:`RANDOM_PAIR`:
    rvm1_random to 251 labels against the skactiveml_random_std peer)."""
    pair = pair or RANDOM_PAIR
    ours_dir, peer_dir = out / "ours", out / "peer"
    ours_cmd = our_command(pair.ours, ours_dir, list(pair.overrides))
    peer_cmd = peer_command(pair.reference, peer_dir)
    row: dict[str, Any] = {}
    for key, cmd, run_dir in (("ours", ours_cmd, ours_dir), ("peer", peer_cmd, peer_dir)):
        row[f"{key}_process_s"], summary, _ = launch(cmd, run_dir)
        row[f"{key}_wall_s"] = summary["wall_time"]
        row[f"{key}_labels"] = summary.get("labelled")
        row[f"{key}_offgrid_mm"] = summary.get("offgrid_position_error_mm")
    row["ours_vs_peer"] = row["ours_wall_s"] / row["peer_wall_s"]
    return row


# --------------------------------------------------------------------- time to accuracy
OFFGRID_KEY = "offgrid/position_error_mm"
# What the time-to-accuracy figure keeps of a record (the JSON stays small, the figure redraws from it).
CURVE_KEYS = ("step", "search/labelled", "time/wall", OFFGRID_KEY)


def _finite(value: object) -> TypeGuard[float]:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _read(record: dict) -> bool:
    """Whether a record's net is a result: with full fits (``train/full_fit`` in the record, adaptation.full_fit_every)
    only a full fit's is; a capped phase's net is not converged (and not evaluated), and would read as a result."""
    return record.get("train/full_fit", 1.0) == 1.0


def time_to_error(history: Sequence[dict], level: float, key: str = OFFGRID_KEY) -> tuple[float, int] | None:
    """(wall seconds, labels) at the first record whose ``key`` is at or below ``level``; None if none was.

    The seconds are the record's ``time/wall``: the run's cumulative wall time, learning, creation, the
    teacher and the evaluation all in it, for our learner (closed after the step's creation, which can
    only make ours later) and the references' loop (:func:`selfteach.analysis.loop.run_reference`, closed
    after the fit and its scores) alike. Records not evaluated (NaN, ``logging.eval_every``) and, with full fits,
    the capped steps' records (:func:`_read`) are passed over.
    """
    for record in history:
        value = record.get(key)
        if _finite(value) and value <= level and _read(record):
            wall, labels = record.get("time/wall"), record.get("search/labelled")
            if not _finite(wall) or not _finite(labels):
                raise ValueError(f"a record of {key} = {value} has no time/wall or search/labelled: {sorted(record)}")
            return float(wall), int(labels)
    return None


def time_to_labels(history: Sequence[dict], labels: int, key: str = OFFGRID_KEY) -> tuple[float, int, float] | None:
    """(wall seconds, labels, ``key``) at the first evaluated record (a full fit's, :func:`_read`) with at least
    ``labels`` examples labelled; None if the run never labelled that many."""
    for record in history:
        value, count = record.get(key), record.get("search/labelled")
        if _finite(count) and count >= labels and _finite(value) and _read(record):
            return float(record["time/wall"]), int(count), float(value)
    return None


def accuracy_pair(
    ours: Sequence[dict],
    reference: Sequence[dict],
    level: float | None = None,
    labels: int = 251,
    key: str = OFFGRID_KEY,
) -> dict:
    """Our run's time to an accuracy against the reference's, from the two runs' records.

    ``level`` None: the level is the reference's ``key`` at ``labels`` labels, and the reference's time is
    its time to ``labels`` labels; else both times are each run's to ``level``. ``ratio`` is ours over the
    reference's; a run that never reached the level has None for its seconds, labels and the ratio.
    """
    ref_s: float | None
    ref_labels: int | None
    if level is None:
        at = time_to_labels(reference, labels, key)
        if at is None:
            raise ValueError(f"the reference run never labelled {labels} examples (its last record: {reference[-1:]})")
        ref_s, ref_labels, level = at
    else:
        ref_s, ref_labels = time_to_error(reference, level, key) or (None, None)
    ours_s, ours_labels = time_to_error(ours, level, key) or (None, None)
    last: dict = next((r for r in reversed(ours) if _finite(r.get(key)) and _read(r)), {})
    return {
        "level": level,
        "ours_s": ours_s,
        "ours_labels": ours_labels,
        "reference_s": ref_s,
        "reference_labels": ref_labels,
        "ratio": ours_s / ref_s if ours_s is not None and ref_s else None,
        "ours_final": last.get(key),
        "ours_final_labels": last.get("search/labelled"),
        "ours_total_s": ours[-1]["time/wall"] if ours else None,
    }


@dataclasses.dataclass(frozen=True)
class AccuracyPair:
    """One time-to-accuracy comparison: our experiment, the reference run against it, and the level."""

    ours: str  # configs/experiment/<ours>.yaml, run under the comparison's budget
    reference: str  # a peer or GP method of python -m selfteach.analysis.peers
    level: float | None = None  # off-grid mm; None: the reference's error at ``labels``
    labels: int = 251
    overrides: tuple[str, ...] = ()  # ours, after the comparison's budget (which keeps every phase to convergence)

    @property
    def name(self) -> str:
        """Our run as the table names it: the experiment and its overrides."""
        return " ".join((self.ours, *self.overrides))


# Full fits where results are read (adaptation.full_fit_every) and capped phases between them: the converged
# learner's schedule for a run whose tables read a net every 25 labels (docs/BENCHMARKS.md "Time to accuracy").
# A full fit that spends max_iterations grows too (the ensemble's often do: without it, it hardly grows).
FULL_FITS = ("adaptation.step_iterations=50", "adaptation.full_fit_every=25", "development.after_budget=true")

# The random row's runs: rvm1_random to 251 labels (its experiment's own budget otherwise) against the peer.
RANDOM_PAIR = AccuracyPair("rvm1_random", "skactiveml_random_std", overrides=("stopping.max_labels=251",))
TIME_TO_ACCURACY = (
    AccuracyPair("rvm1_random", "skactiveml_random_std"),
    AccuracyPair("rvm1_random", "skactiveml_random_std", overrides=FULL_FITS),
    AccuracyPair("rvm1_random_k5", "gp_random", level=1.0),
    AccuracyPair("rvm1_random_k5", "gp_random", level=1.0, overrides=FULL_FITS),
)


def time_to_accuracy(out: Path, seed: int = 0, pairs: Sequence[AccuracyPair] = TIME_TO_ACCURACY) -> list[dict]:
    """Every pair run (ours, then its reference, one process each, one after the other) into ``out``: a row each
    (:func:`accuracy_pair`), with both runs' curves (:data:`CURVE_KEYS`) for the figure."""
    from .methods import task_comparison

    budget = task_comparison("rvm1").budget()  # max_labels 251, no stop on G, final fit: the comparison's runs
    rows = []
    for i, pair in enumerate(pairs):
        ours_dir, ref_dir = out / f"{i}_{pair.ours}_seed{seed}", out / f"{i}_{pair.reference}_seed{seed}"
        ours_process_s, _, ours = launch(our_command(pair.ours, ours_dir, [*budget, *pair.overrides], seed), ours_dir)
        ref_process_s, _, reference = launch(peer_command(pair.reference, ref_dir, seed), ref_dir)
        row = {"ours_method": pair.name, "reference_method": pair.reference, "seed": seed, "labels": pair.labels}
        row.update(accuracy_pair(ours, reference, pair.level, pair.labels))
        row["level_from_reference"] = pair.level is None
        row["ours_process_s"], row["reference_process_s"] = ours_process_s, ref_process_s
        row["curves"] = {
            name: [{k: r[k] for k in CURVE_KEYS if k in r} for r in history if _read(r)]
            for name, history in ((pair.name, ours), (pair.reference, reference))
        }
        rows.append(row)
    return rows


def time_to_accuracy_figure(rows: Sequence[dict]):
    """The time-to-accuracy rows' off-grid error against seconds, a panel a pair (:func:`selfteach.figures.error_time_figure`)."""
    from .. import figures

    panels = {
        f"{r['ours_method']} against {r['reference_method']}, seed {r['seed']}": {
            m: [c] for m, c in r["curves"].items()
        }
        for r in rows
    }
    levels = {title: r["level"] for title, r in zip(panels, rows)}
    return figures.error_time_figure(panels, OFFGRID_KEY, "off-grid position error (mm)", levels)


def sweep(quick: bool, out: Path) -> dict:
    jobs = 4
    row: dict[str, float] = {"jobs": jobs}
    if importlib.util.find_spec("hydra_plugins.hydra_joblib_launcher") is None:
        raise ImportError(f"the sweep row runs the joblib launcher: {BENCH_HINT}")
    base = [
        sys.executable,
        "-m",
        "selfteach",
        "-m",
        "hydra/launcher=local_parallel",
        "+experiment=smoke",
        f"seed={','.join(str(i) for i in range(jobs))}",
        "logging.tensorboard=false",
        "logging.figures=false",
        "logging.save_model=false",
    ]
    if quick:
        base.append("stopping.max_steps=1")
    for n_jobs in (1, 2):
        start = time.perf_counter()
        done = subprocess.run(
            base + [f"hydra.launcher.n_jobs={n_jobs}", f"hydra.sweep.dir={out / str(n_jobs)}"],
            capture_output=True,
            text=True,
            cwd=PACKAGE_PARENT,
            env={**os.environ, "PYTHONPATH": str(PACKAGE_PARENT)},
        )
        if done.returncode != 0:
            raise RuntimeError(f"sweep with n_jobs={n_jobs} failed:\n{done.stderr[-2000:]}")
        row[f"seconds_n_jobs_{n_jobs}"] = time.perf_counter() - start
    row["speedup_2_vs_1"] = row["seconds_n_jobs_1"] / row["seconds_n_jobs_2"]
    return row


# ---------------------------------------------------------------------------------- output
def time_to_accuracy_lines(rows: Sequence[dict]) -> list[str]:
    """The table's lines of the time-to-accuracy rows (:func:`time_to_accuracy`)."""
    lines = []
    for a in rows:
        if a["level_from_reference"]:
            what = f"{a['reference_method']}'s error at {a['labels']} labels, {a['level']:.2f} mm off-grid"
            theirs = f"{a['reference_method']} to {a['reference_labels']} labels: {a['reference_s']:.1f} s"
        else:
            what = f"{a['level']:g} mm off-grid"
            theirs = (
                f"{a['reference_method']}: {a['reference_s']:.1f} s ({a['reference_labels']} labels)"
                if a["reference_s"] is not None
                else f"{a['reference_method']}: not reached"
            )
        ours = (
            f"{a['ours_s']:.1f} s ({a['ours_labels']} labels)"
            if a["ours_s"] is not None
            else f"not reached: {a['ours_final']:.2f} mm at {a['ours_final_labels']} labels"
        )
        ratio = f"{a['ratio']:.2f}x the time" if a["ratio"] is not None else "-"
        lines.append(f"| {a['ours_method']} to {what}, seed {a['seed']} | {ours} | {theirs} | {ratio} |")
    return lines


def gemm_lines(gm: dict) -> list[str]:
    lines = [
        f"| sgemm {gm['large_n']}^3, 1 thread | {gm['large_flops'] / 1e9:.1f} GFLOP/s | bound "
        f"{gm['bound_weight_updates_per_s']:.3g} weight mods/s (/6 FLOP) | - |",
        f"| sgemm (250x30)@(30x61) | {gm['small_flops'] / 1e9:.2f} GFLOP/s | large sgemm | {gm['small_vs_large']:.1%} |",
    ]
    if "large_flops_float64" in gm:
        lines.append(
            f"| dgemm {gm['large_n']}^3, 1 thread | {gm['large_flops_float64'] / 1e9:.1f} GFLOP/s | bound "
            f"{gm['bound_weight_updates_per_s_float64']:.3g} weight mods/s (/6 FLOP) | - |"
        )
    return lines


def adaptation_lines(rows: Sequence[dict]) -> list[str]:
    return [
        f"| adaptation {a['optimizer']} (N, h) = ({a['N']}, {a['h']}) | {a['weight_updates_per_s']:.3g} "
        f"weight mods/s ({a['ms_per_epoch']:.3f} ms/epoch) | {a.get('bound_dtype', 'float32')} GEMM bound | "
        f"{a['percent_of_bound']:.2f} % |"
        for a in rows
    ]


DRIVERS = (
    ("pass", "the pass alone (FlatMLP.loss_and_grad)"),
    ("ours", "our L-BFGS (selfteach.nets.lbfgs)"),
    ("scipy", "scipy L-BFGS-B, same pass"),
    ("torch", "torch.optim.LBFGS, same pass"),
)


def driver_lines(dr: dict) -> list[str]:
    return [
        f"| one evaluation at ({dr['N']}, {dr['h']}), {label}, m = {dr['history']} | {dr[k + '_ms']:.3f} ms | "
        f"float64 FLOP time {dr['bound_ms']:.3f} ms ({dr['flop'] / 1e6:.2f} MFLOP) | "
        f"{dr[k + '_percent_of_bound']:.1f} % of the bound |"
        for k, label in DRIVERS
    ]


def sklearn_lines(rows: Sequence[dict]) -> list[str]:
    return [
        f"| fit to sklearn's final objective, N = {c['N']}, h = {c['h']} (median of {c['seeds']} seeds; "
        f"reached {c['reached']}/{c['seeds']}) | ours {c['ours_s']:.3f} s ({c['ours_iterations']:.0f} it) | "
        f"MLPRegressor lbfgs {c['sklearn_s']:.3f} s ({c['sklearn_iterations']:.0f} it) | {c['ratio']:.2f}x |"
        for c in rows
    ]


def random_lines(rd: dict) -> list[str]:
    ours, peer = RANDOM_PAIR.ours, RANDOM_PAIR.reference
    return [
        f"| {ours} to {rd['ours_labels']} labels, seed 0 | {rd['ours_wall_s']:.1f} s wall "
        f"({rd['ours_offgrid_mm']:.1f} mm off-grid) | {peer} {rd['peer_wall_s']:.1f} s "
        f"({rd['peer_offgrid_mm']:.1f} mm) | {rd['ours_vs_peer']:.2f}x |"
    ]


def per_pattern_lines(pp: dict) -> list[str]:
    return [
        f"| adaptation sgd per pattern (batch_size 1) at ({pp['N']}, {pp['h']}) | {pp['ms_per_epoch']:.1f} ms/epoch | "
        f"full batch {pp['full_batch_ms_per_epoch']:.3f} ms/epoch | full batch "
        f"{pp['full_batch_vs_per_pattern']:.0f}x as fast |"
    ]


def evaluation_lines(v: dict) -> list[str]:
    return [
        f"| evaluation of a step ({v['grid']} grid + {v['offgrid']} off-grid, h = 61) | {v['ms_per_step']:.2f} ms "
        f"(cached FK) | chain FK: {v['chain_ms_per_step']:.2f} ms | {v['chain_vs_cached']:.1f}x |"
    ]


def teacher_lines(t: dict) -> list[str]:
    return [
        f"| teacher, {t['targets']} targets in one batch | {t['batch_labels_per_s']:,.0f} labels/s | "
        f"one at a time ({t['singles_timed']} timed): {t['single_labels_per_s']:,.0f} labels/s | "
        f"{t['batch_vs_single']:.1f}x |"
    ]


def creation_lines(rows: Sequence[dict]) -> list[str]:
    return [
        f"| creation, {c['children']:,} children from {c['parents']} parents | {c['offspring_per_s']:,.0f} offspring/s "
        f"| DEAP loop {c['deap_offspring_per_s']:,.0f}/s | {c['vs_deap']:.0f}x |"
        for c in rows
    ]


def end_to_end_lines(e: dict) -> list[str]:
    lines = [
        f"| {e['experiment']} end to end: {e['steps']} steps ({e['stop_reason']}), T = "
        f"{e['weight_updates']:.3g} | {e['wall_time']:.1f} s wall | paper's T 1.16e10 | "
        f"T = {e['weight_updates_vs_paper']:.3g}x the paper's |"
    ]
    lines += [f"| - {p} | {e[p + '_seconds']:.2f} s | wall | {e[p + '_fraction']:.1%} |" for p in PHASES]
    lines.append(
        f"| - phase timers summed | {sum(e[p + '_seconds'] for p in PHASES):.2f} s | wall | "
        f"{e['timers_sum_vs_wall']:.1%} |"
    )
    lines.append(f"| - evaluation per step | {e['evaluation_ms_per_step']:.2f} ms | - | - |")
    return lines


def sweep_lines(s: dict) -> list[str]:
    return [
        f"| sweep of {s['jobs']} smoke jobs, n_jobs 2 | {s['seconds_n_jobs_2']:.1f} s | n_jobs 1: "
        f"{s['seconds_n_jobs_1']:.1f} s | {s['speedup_2_vs_1']:.2f}x |"
    ]


def scaling_lines(steps: Sequence[dict]) -> list[str]:
    lines = [
        "",
        "seconds per selection step against |D| and h (a sample of the run's steps):",
        "",
        "| step | \\|D\\| | h | epochs | s/step | adaptation s |",
        "|---|---|---|---|---|---|",
    ]
    pick = sorted({round(i * (len(steps) - 1) / 7) for i in range(8)}) if steps else []
    for i in pick:
        s = steps[i]
        lines.append(
            f"| {s['step']} | {s['train_size']} | {s['hidden']} | {s['epochs']} | {s['seconds']:.3f} | "
            f"{s['adaptation_seconds']:.3f} |"
        )
    return lines


def machine() -> str:
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = math.nan
    cpu = (
        next(
            (
                line.split(":", 1)[1].strip()
                for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")
            ),
            "?",
        )
        if Path("/proc/cpuinfo").is_file()
        else "?"
    )
    return f"{cpu}, {os.cpu_count()} cores, load average {load:.2f}, torch {torch.__version__}, 1 intra-op thread"


# ------------------------------------------------------------------------------------ the rows
@dataclasses.dataclass
class Bench:
    """What a row's measurement reads: the run's options, the RV-M1 task (where a row needs it) and the results
    of the rows measured before it (``results``: the gemm row's bound for the adaptation rows)."""

    quick: bool
    work_dir: Path
    end_to_end_settings: ExperimentSettings | None
    task: IKTask | None
    results: dict

    @property
    def arm(self) -> IKTask:
        """The RV-M1 task of a row that asked for it (``Row.task``)."""
        if self.task is None:
            raise ValueError("this row measures on the RV-M1 task: its Row needs task=True")
        return self.task


@dataclasses.dataclass(frozen=True)
class Row:
    """One row of the benchmark: what it measures, what it needs, when the table has it, how it prints.

    ``measure`` returns the results it adds (its ``name``, and for end_to_end also ``scaling``); ``lines`` of
    each result key (:data:`LINES`) print it. ``needs``: rows whose results it reads, measured with it even
    where ``--rows`` does not name them. ``when``: in the default table always; ``sweep`` with the sweep (the
    joblib launcher); ``sklearn`` with scikit-learn; ``full`` with scikit-learn and not quick; ``sgd`` where
    the per-pattern SGD optimizer exists."""

    name: str
    measure: Callable[[Bench], dict]
    needs: tuple[str, ...] = ()
    task: bool = False  # measured on the RV-M1 task (IKTask of the default TaskSettings)
    when: str = "always"


def _adaptation(b: Bench) -> dict:
    gm = b.results["gemm"]
    bounds = gm["bound_weight_updates_per_s"], gm["bound_weight_updates_per_s_float64"]
    return {"adaptation": adaptation(b.arm, *bounds, b.quick)}


def _end_to_end(b: Bench) -> dict:
    if b.end_to_end_settings is None:
        raise ValueError("the end_to_end row needs its run's settings (end_to_end_overrides)")
    row, steps = end_to_end(b.end_to_end_settings, b.work_dir / "run")
    return {"end_to_end": row, "scaling": steps}


# The rows, in the order they are measured (the runs of other processes last): ``measure(rows=...)``
# (``scripts/bench.py --rows``) runs only those named, with what they need.
BENCH_ROWS: tuple[Row, ...] = (
    Row("gemm", lambda b: {"gemm": gemm(b.quick)}),
    Row("adaptation", _adaptation, needs=("gemm",), task=True),
    Row(
        "driver",
        lambda b: {"driver": driver(b.arm, b.results["gemm"]["large_flops_float64"], b.quick)},
        ("gemm",),
        True,
    ),
    Row("sklearn", lambda b: {"sklearn": versus_sklearn(b.arm, b.quick)}, task=True, when="sklearn"),
    Row(
        "per_pattern",
        lambda b: {"per_pattern": per_pattern(b.arm, b.results["adaptation"], b.quick)},
        needs=("gemm", "adaptation"),
        task=True,
        when="sgd",
    ),
    Row("evaluation", lambda b: {"evaluation": evaluation(b.arm, b.quick)}, task=True),
    Row("teacher", lambda b: {"teacher": teacher(b.arm, b.quick)}, task=True),
    Row("creation", lambda b: {"creation": creation(b.arm, b.quick)}, task=True),
    Row("end_to_end", _end_to_end),
    Row("sweep", lambda b: {"sweep": sweep(b.quick, b.work_dir / "sweep")}, when="sweep"),
    Row("random", lambda b: {"random": random_vs_peer(b.work_dir / "random")}, when="full"),
    Row(
        "time_to_accuracy",
        lambda b: {"time_to_accuracy": time_to_accuracy(b.work_dir / "time_to_accuracy")},
        when="full",
    ),
)
ROWS = tuple(row.name for row in BENCH_ROWS)
# The table's lines, in its order: a result key and how it prints (its lines where the results hold it).
LINES: tuple[tuple[str, Callable[[Any], list[str]]], ...] = (
    ("gemm", gemm_lines),
    ("adaptation", adaptation_lines),
    ("driver", driver_lines),
    ("sklearn", sklearn_lines),
    ("random", random_lines),
    ("time_to_accuracy", time_to_accuracy_lines),
    ("per_pattern", per_pattern_lines),
    ("evaluation", evaluation_lines),
    ("teacher", teacher_lines),
    ("creation", creation_lines),
    ("end_to_end", end_to_end_lines),
    ("sweep", sweep_lines),
    ("scaling", scaling_lines),  # the table's second part, printed even where the run had no steps
)


def table(r: dict) -> str:
    """The benchmark table of :func:`measure`'s results (or an earlier run's --json file): :data:`LINES` in order."""
    lines = [
        f"machine: {r['machine']}",
        "",
        "| figure | measured | reference (same run) | ratio |",
        "|---|---|---|---|",
    ]
    for key, lines_of in LINES:
        value = r.get(key)
        if value or (key == "scaling" and key in r):
            lines += lines_of(value)
    return "\n".join(lines)


def chosen_rows(
    quick: bool, rows: Sequence[str] | None = None, with_sweep: bool = True, with_sklearn: bool = True
) -> list[Row]:
    """The rows :func:`measure` runs, in :data:`BENCH_ROWS`' order: those named in ``rows`` and what they need,
    or (``rows`` None) those whose ``when`` the options let in."""
    if rows is not None:
        if unknown := [name for name in rows if name not in ROWS]:
            raise ValueError(f"unknown bench rows {unknown}; the rows are {', '.join(ROWS)}")
        wanted = set(rows) | {need for row in BENCH_ROWS if row.name in rows for need in row.needs}
        return [row for row in BENCH_ROWS if row.name in wanted]
    allowed = {
        "always": True,
        "sweep": with_sweep,
        "sklearn": with_sklearn,
        "full": with_sklearn and not quick,
        "sgd": "sgd" in OPTIMIZERS,
    }
    return [row for row in BENCH_ROWS if allowed[row.when]]


def measure(
    quick: bool,
    work_dir: Path,
    end_to_end_settings: ExperimentSettings | None,
    *,
    with_sweep: bool = True,
    with_sklearn: bool = True,
    command: str = "",
    rows: Sequence[str] | None = None,
) -> dict:
    """Every row of the table (:data:`BENCH_ROWS`, :func:`chosen_rows`), in one process on one intra-op thread:
    the figures :func:`table` prints.

    ``work_dir`` receives the runs (end to end, the sweep, the random and time-to-accuracy rows);
    ``end_to_end_settings`` is the end-to-end row's run (:func:`end_to_end_overrides`). ``with_sklearn``
    needs the ``peers`` extra, ``with_sweep`` the joblib launcher; the random and time-to-accuracy rows run
    only in the full table with scikit-learn. ``rows`` (names of :data:`ROWS`) runs only those, whatever the
    flags say, and the rows they read (the gemm row where a row is measured against its bound).
    """
    chosen = chosen_rows(quick, rows, with_sweep, with_sklearn)
    if any(row.name == "end_to_end" for row in chosen) and end_to_end_settings is None:
        raise ValueError("the end_to_end row needs its run's settings (end_to_end_overrides)")
    torch.set_num_threads(1)
    task = cast(IKTask, IKTask.from_settings(TaskSettings())) if any(row.task for row in chosen) else None
    r: dict = {"quick": quick, "machine": machine(), "command": command}
    bench = Bench(quick, work_dir, end_to_end_settings, task, r)
    for row in chosen:
        r.update(row.measure(bench))
    return r


# ------------------------------------------------------------------------------- the headline
HEADLINE_EXPERIMENT = "rvm1"  # the README's main job: make train = selfteach-train +experiment=rvm1
# A headline run's figures, the summary.json key of each: the band spreads these over seeds.
HEADLINE_FIGURES = {
    "hidden": "hidden",
    "train_size": "train_size",
    "labelled": "labelled",
    "weight_updates": "weight_updates",
    "offgrid_mm": "offgrid_position_error_mm",
    "grid_mm": "grid_position_error_mm",
    "grid_G": "grid_G",
    "steps": "steps",
    "wall_time": "wall_time",
}


def headline_command(seed: int, run_dir: Path, python: str = sys.executable) -> list[str]:
    """The README's main job for one seed as a command line (figures and TensorBoard off: no record changes)."""
    return [
        python,
        "-m",
        "selfteach",
        f"+experiment={HEADLINE_EXPERIMENT}",
        f"seed={seed}",
        f"hydra.run.dir={run_dir}",
        "logging.figures=false",
        "logging.tensorboard=false",
    ]


def headline_figures(summary: dict) -> dict:
    """The headline's figures of one run's summary.json (:data:`HEADLINE_FIGURES`) and its stop reason."""
    row = {name: summary[key] for name, key in HEADLINE_FIGURES.items()}
    row["stop_reason"] = summary["stop_reason"]
    return row


def headline(seeds: Sequence[int], out: Path, python: str = sys.executable) -> list[dict]:
    """The README's main job for each seed, one process after another into ``out/seed<S>``: a row each."""
    rows = []
    for seed in seeds:
        run_dir = out / f"seed{seed}"
        cmd = headline_command(seed, run_dir, python)
        start = time.perf_counter()
        env = {**os.environ, "PYTHONPATH": str(PACKAGE_PARENT)}
        done = subprocess.run(cmd, capture_output=True, text=True, cwd=PACKAGE_PARENT, env=env)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
        seconds = time.perf_counter() - start
        summary = json.loads((run_dir / "summary.json").read_text())
        rows.append({"seed": seed, **headline_figures(summary), "process_s": seconds})
    return rows


def band(rows: Sequence[dict]) -> dict[str, tuple[float, float, float]]:
    """(min, median, max) over the rows of every headline figure."""
    return {
        name: (min(v), statistics.median(v), max(v)) for name in HEADLINE_FIGURES for v in [[r[name] for r in rows]]
    }


def _headline_cells(row: dict) -> list[str]:
    return [
        f"{row['hidden']:g}",
        f"{row['train_size']:g} / {row['labelled']:g}",
        f"{row['weight_updates']:.3g}",
        f"{row['offgrid_mm']:.1f}",
        f"{row['grid_mm']:.1f}",
        f"{row['grid_G']:.3f}",
        f"{row['steps']:g}",
        f"{row['wall_time']:.1f}",
    ]


def headline_table(rows: Sequence[dict]) -> str:
    """Markdown: a line per seed, then the band's min, median and max."""
    lines = [
        f"machine: {machine()}",
        "",
        "| seed | h | \\|D\\| / labelled | T | off-grid mm | grid mm | G | steps | wall s | stop |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['seed']} | " + " | ".join(_headline_cells(r)) + f" | {r['stop_reason']} |")
    spread = band(rows)
    for i, label in enumerate(("min", "median", "max")):
        cells = _headline_cells({name: values[i] for name, values in spread.items()})
        lines.append(f"| {label} | " + " | ".join(cells) + " | |")
    return "\n".join(lines)
