"""The benchmark (selfteach.analysis.bench and its command), the run's phase timers and logging.eval_every."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
from helpers import ROOT
from helpers import tiny as shared_tiny

import selfteach.learner as learner_module
from selfteach.analysis import bench
from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.config.settings import ExperimentSettings
from selfteach.learner import PHASES
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings


def tiny(steps: int = 6) -> ExperimentSettings:
    return shared_tiny(steps, logging__tensorboard=True)  # the timers must cover TensorBoard's writes too


def positive(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value > 0


KEYS = {
    "gemm": ("large_flops", "small_flops", "small_vs_large", "bound_weight_updates_per_s"),
    "per_pattern": ("ms_per_epoch", "full_batch_ms_per_epoch", "full_batch_vs_per_pattern"),
    "evaluation": ("ms_per_step", "chain_ms_per_step", "chain_vs_cached"),
    "teacher": ("batch_labels_per_s", "single_labels_per_s", "batch_vs_single"),
    "end_to_end": (
        "wall_time",
        "weight_updates",
        "weight_updates_vs_paper",
        "timers_sum_vs_wall",
        "evaluation_ms_per_step",
        *(f"{p}_seconds" for p in PHASES),
        *(f"{p}_fraction" for p in PHASES),
    ),
}


def test_bench_quick_measures_every_ratio_and_its_command_prints_the_table(tmp_path):
    pytest.importorskip("deap")  # the creation reference (pip install -e ".[bench]")
    settings = compose_settings(bench.end_to_end_overrides(True, 60.0))
    r = json.loads(json.dumps(bench.measure(True, tmp_path, settings, with_sweep=False)))  # as --json writes it
    assert "sweep" not in r and "random" not in r  # the quick table leaves the random row out
    (tmp_path / "bench.json").write_text(json.dumps(r))
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "bench.py"), "--table", str(tmp_path / "bench.json")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert done.stdout.strip() == bench.table(r) and "| adaptation" in done.stdout
    for section, keys in KEYS.items():
        for key in keys:
            assert positive(r[section][key]), (section, key, r[section].get(key))
    from selfteach.nets.adaptation import OPTIMIZERS

    assert set(OPTIMIZERS) - set(bench.ADAPTATION_OPTIMIZERS) == {"lm"}  # a new optimiser gets its rows
    rows = r["adaptation"]
    assert [(a["optimizer"], a["N"], a["h"]) for a in rows] == [
        (o, n, h) for o in bench.ADAPTATION_OPTIMIZERS for n, h in bench.SIZES
    ]
    gm = r["gemm"]
    # every ratio is the quotient of the figures it names (a figure that is merely positive proves nothing)
    assert gm["small_vs_large"] == pytest.approx(gm["small_flops"] / gm["large_flops"])
    assert gm["bound_weight_updates_per_s"] == pytest.approx(gm["large_flops"] / 6)
    assert gm["bound_weight_updates_per_s_float64"] == pytest.approx(gm["large_flops_float64"] / 6)
    for a in rows:
        assert positive(a["weight_updates_per_s"]) and a["epochs"] >= 1
        # T per second counts weights x patterns for every epoch (L-BFGS: every function evaluation)
        assert a["weight_updates_per_s"] * a["seconds"] == pytest.approx(a["epochs"] * a["N"] * a["weights"])
        bound = gm["bound_weight_updates_per_s_float64" if a["optimizer"] == "lbfgs" else "bound_weight_updates_per_s"]
        assert a["percent_of_bound"] == pytest.approx(100 * a["weight_updates_per_s"] / bound)
    d = r["driver"]
    assert d["flop"] == 6 * d["N"] * d["weights"] and d["bound_ms"] == pytest.approx(
        d["flop"] / gm["large_flops_float64"] * 1e3
    )
    for k in ("ours", "scipy", "torch"):
        assert d[f"{k}_evaluations"] >= d["iterations"]  # every driver ran its iterations (ftol = gtol = 0)
        assert d[f"{k}_percent_of_bound"] == pytest.approx(100 * d["bound_ms"] / d[f"{k}_ms"])
    assert [(c["N"], c["h"]) for c in r["sklearn"]] == [(51, 21), (251, 61)]
    for c in r["sklearn"]:
        assert c["reached"] == c["seeds"] == 1  # ours reached the objective value sklearn's fit ends at
        assert c["ratio"] == pytest.approx(c["ours_s"] / c["sklearn_s"])
        assert c["sklearn_iterations"] >= 1 and c["ours_iterations"] >= 1
    assert [c["children"] for c in r["creation"]] == [20, 2000]
    for c in r["creation"]:
        assert positive(c["offspring_per_s"]) and positive(c["deap_offspring_per_s"])
        assert c["vs_deap"] == pytest.approx(c["offspring_per_s"] / c["deap_offspring_per_s"])
    e = r["end_to_end"]
    assert e["weight_updates_vs_paper"] == pytest.approx(e["weight_updates"] / 11.6e9)
    for p in PHASES:
        assert e[f"{p}_fraction"] == pytest.approx(e[f"{p}_seconds"] / e["wall_time"])
    assert e["steps"] == len(r["scaling"]) >= 1
    for s in r["scaling"]:
        assert positive(s["seconds"]) and s["train_size"] >= 1 and s["hidden"] >= 1


@pytest.mark.slow
def test_bench_sweep_times_four_jobs_at_one_and_two_at_once(tmp_path):
    row = bench.sweep(True, tmp_path)
    assert row["jobs"] == 4 and all(
        positive(row[k]) for k in ("seconds_n_jobs_1", "seconds_n_jobs_2", "speedup_2_vs_1")
    )
    assert len(list((tmp_path / "2").glob("*/summary.json"))) == 4


def test_phase_timers_add_up_to_the_wall_time(tmp_path):
    s = tiny(6)
    s.logging.tensorboard = True  # the callback's work (TensorBoard, checkpoints) must be counted too
    summary = run_experiment(s, tmp_path / "run")
    total = sum(summary[f"time_{p}"] for p in PHASES)
    assert all(summary[f"time_{p}"] > 0 for p in PHASES)
    assert abs(total - summary["wall_time"]) <= 0.05 * summary["wall_time"], (total, summary["wall_time"])
    records = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    for p in PHASES:  # cumulative seconds in every record
        column = [r[f"time/{p}"] for r in records]
        assert column == sorted(column) and column[-1] <= summary[f"time_{p}"]
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(tmp_path / "run" / "tb"))
    acc.Reload()
    assert [e.step for e in acc.Scalars("time/adaptation")] == [1, 2, 3, 4, 5, 6]


def counting(monkeypatch) -> list:
    calls = []
    real = learner_module.evaluate

    def evaluate(network, examples, task, prefix=""):
        calls.append(len(examples))
        return real(network, examples, task, prefix)

    monkeypatch.setattr(learner_module, "evaluate", evaluate)
    return calls


def test_eval_every_skips_evaluation_between_and_always_evaluates_the_last_step(monkeypatch):
    s = tiny(7)
    s.logging.eval_every = 3
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    calls = counting(monkeypatch)
    summary = learner.run()
    assert summary["stop_reason"] == "max_steps" and summary["steps"] == 7
    evaluated = [r["step"] for r in learner.history if not math.isnan(r["grid/G"])]
    assert evaluated == [3, 6, 7]  # every third step, and the step the run stops on
    assert len(calls) == 2 * 3  # grid and off-grid, on those steps only
    for r in learner.history:
        if r["step"] not in evaluated:
            assert all(math.isnan(r[k]) for k in r if k.startswith(("grid/", "offgrid/")))
    assert summary["grid_G"] == learner.history[-1]["grid/G"] and summary["evaluated_step"] == 7


def test_target_g_is_tested_on_evaluated_steps_only(monkeypatch):
    s = tiny(7)
    s.logging.eval_every = 2
    s.stopping.target_g = 0.0  # met by any evaluated network
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    calls = counting(monkeypatch)
    summary = learner.run()
    assert (summary["stop_reason"], summary["steps"], len(calls)) == ("target_g", 2, 2)


def test_eval_every_must_be_a_positive_integer():
    s = tiny()
    s.logging.eval_every = 0
    with pytest.raises(ConfigError, match="logging.eval_every"):
        validate_settings(s)


def test_the_levenberg_marquardt_probe_reaches_sklearn_s_objective_in_few_iterations(tmp_path):
    pytest.importorskip("sklearn")
    out = tmp_path / "lm.json"
    subprocess.run([sys.executable, str(ROOT / "probes" / "probe_lm.py"), "--quick", "--json", str(out)], check=True)
    (row,) = json.loads(out.read_text())
    assert row["lm_reached"] == 1 and row["lbfgs_reached"] == 1
    # a Gauss-Newton step with the right Jacobian needs tens of iterations where L-BFGS needs a thousand
    assert 0 < row["lm_iterations"] < row["lbfgs_iterations"] / 10


def test_the_bench_imports_without_its_extra_and_says_how_to_install_it(monkeypatch):
    code = "import sys; sys.modules['deap'] = None; import selfteach.analysis.bench"  # None: an ImportError
    subprocess.run([sys.executable, "-c", code], check=True)
    monkeypatch.setitem(sys.modules, "deap", None)
    with pytest.raises(ImportError, match=r"pip install -e '\.\[bench\]'"):
        bench.require_deap()
