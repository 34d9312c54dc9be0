"""The self-teaching loop on a small budget: it learns, grows, and writes what a user reads; its phase timers
add up to the wall time; logging.eval_every skips evaluation between the steps it names."""

import json
import math
import subprocess
import sys

import pytest
import torch
from helpers import ROOT, slow_except, tiny

import selfteach.loop.records as records_module
from selfteach import load_model
from selfteach.build import build_learner, build_task, seed_everything
from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.learner import PHASES
from selfteach.run.checkpoint import load_checkpoint
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.search.selection import Selection, criticality, select_most_critical
from selfteach.tasks.metrics import evaluate


def small_settings(**stopping) -> ExperimentSettings:
    """A 5 x 5 x 5 grid (82 reachable points), short adaptation phases, an easy growth trigger."""
    s = ExperimentSettings()
    s.task.input_code.units = 4
    s.task.offgrid_targets = 50
    s.adaptation.max_iterations = 500
    s.development.interval = 50
    s.development.tolerance = 1e-4
    s.development.max_stages_per_step = 1
    s.stopping.max_steps = 8
    for k, v in stopping.items():
        setattr(s.stopping, k, v)
    return s


@pytest.fixture(scope="module")
def learned():
    learner = build_learner(small_settings())
    records = []
    learner.run(records.append)
    return learner, records


def test_learning_improves_g_and_position_error(learned):
    learner, records = learned
    first, last = records[0], records[-1]
    assert last["grid/G"] >= first["grid/G"] + 0.2
    assert last["grid/position_error_mm"] <= 0.5 * first["grid/position_error_mm"]
    assert last["offgrid/position_error_mm"] <= 0.5 * first["offgrid/position_error_mm"]


def test_the_network_grows_and_d_grows_by_lambda(learned):
    learner, records = learned
    # h starts at 1 and every development stage adds exactly ν units, at most one stage a step here.
    nu, hidden = learner.development.nu, 1
    for r in records:
        assert 0 <= r["net/grown"] <= learner.development.max_stages_per_step
        hidden += nu * r["net/grown"]
        assert r["net/hidden"] == hidden
    assert hidden == learner.network.hidden_sizes[0] > 1  # it grew on this budget
    sizes = [r["train/size"] for r in records]
    assert sizes[0] == 1
    assert all(b - a == learner.selection.lam for a, b in zip(sizes, sizes[1:]))
    assert learner.stop_reason == "max_steps" and len(records) == 8


def test_counters_and_generations_are_consistent(learned):
    learner, records = learned
    last = records[-1]
    assert last["search/queries"] == last["search/labelled"] + last["search/unreachable"]
    # every labelled example is either in D or still a candidate
    assert last["search/labelled"] == len(learner.training_set) + len(learner.candidates)
    generation = learner.training_set.generation.tolist()
    assert generation == sorted(generation) and generation[0] == 0 and generation[-1] == learner.step - 1
    # C's candidates were bred in a step of this run and have not been selected
    assert all(0 < g <= learner.step for g in learner.candidates.generation.tolist())
    # D holds distinct grid points, each labelled consistently with the teacher
    assert torch.unique(learner.training_set.inputs, dim=0).shape[0] == len(learner.training_set)
    reached = learner.task.teacher.forward(learner.training_set.angles.double())
    assert (reached - learner.training_set.positions.double()).norm(dim=1).max() <= 1e-3 + 1e-6
    # T (METHOD.md §5.6): every epoch presents |D| examples to every weight. A step that did not grow spent
    # exactly epochs x |D| x weights; one that grew lies between the counts at its start and end widths.
    ins, outs = learner.task.num_inputs, learner.task.num_outputs
    weights = lambda h: (ins + 1) * h + (h + 1) * outs  # noqa: E731
    T, hidden, grew = 0, 1, 0
    for r in records:
        spent, low, high = r["net/weight_updates"] - T, weights(hidden), weights(r["net/hidden"])
        per_weight = r["train/epochs"] * r["train/size"]
        if r["net/grown"]:
            grew += 1
            assert per_weight * low < spent < per_weight * high, r["step"]
        else:
            assert spent == per_weight * low, r["step"]
        T, hidden = r["net/weight_updates"], r["net/hidden"]
    assert grew and learner.weight_updates == T and learner.epochs == sum(r["train/epochs"] for r in records)


def test_stopping_rules_are_recorded():
    learner = build_learner(small_settings(max_queries=12))
    summary = learner.run()
    assert summary["stop_reason"] == "max_queries" and summary["queries"] >= 12
    learner = build_learner(small_settings(target_g=0.0))
    assert learner.run()["stop_reason"] == "target_g" and learner.step == 1


@pytest.mark.parametrize(
    "method,source,strategy",
    slow_except(
        [
            ("passive", "genetic", "criticality"),
            ("incremental", "pool", "criticality"),
            ("incremental", "pool", "random"),
            ("incremental", "pool", "igs"),
        ],
        ("incremental", "pool", "random"),
    ),
)
def test_baseline_modes_run_and_learn(method, source, strategy):
    """Each baseline labels what it should and learns: after 5 steps its off-grid error is below that of the
    best constant answer (the mean pose of the reachable grid) and its G above the untrained net's."""
    s = small_settings(max_steps=5)
    s.method, s.creation.source, s.selection.strategy = method, source, strategy
    learner = build_learner(s)
    task = learner.task
    untrained = evaluate(learner.network, task.offgrid, task)
    untrained_g = evaluate(learner.network, task.space.examples, task)["G"]
    mean_pose = task.space.examples.values.double().mean(0, keepdim=True).expand(len(task.offgrid), -1)
    constant_mm = float((task.teacher.forward(mean_pose) - task.offgrid.positions.double()).norm(dim=1).mean()) * 1e3
    assert constant_mm < untrained["position_error_mm"]
    summary = learner.run()
    assert summary["offgrid_position_error_mm"] < constant_mm
    assert summary["grid_G"] > untrained_g + 0.02
    reachable = task.space.num_reachable
    if method == "passive":
        assert summary["train_size"] == reachable and summary["labelled"] == reachable
        assert summary["queries"] == task.space.num_points
    else:
        assert summary["train_size"] == 1 + 4 * s.selection.lam
        expected = reachable if strategy == "criticality" else summary["train_size"]
        assert summary["labelled"] == expected
        assert summary["train_size"] + summary["candidates"] == reachable


@pytest.mark.slow
def test_train_script_writes_logs_metrics_and_a_model(tmp_path):
    run_dir = tmp_path / "run"
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "train.py"),
            "+experiment=smoke",
            f"hydra.run.dir={run_dir}",
            "logging.console=true",
            "logging.figures=false",  # tests/test_figures.py checks a run's figures; here they would cost seconds
            "selection.lam=4",
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert "s=   3" in out.stdout and "stopped: max_steps" in out.stdout
    lines = (run_dir / "metrics.jsonl").read_text().splitlines()
    assert [json.loads(line)["step"] for line in lines] == [1, 2, 3]
    summary = json.loads((run_dir / "summary.json").read_text())
    for key in (
        "stop_reason",
        "hidden",
        "train_size",
        "labelled",
        "weight_updates",
        "grid_G",
        "grid_position_error_mm",
        "offgrid_position_error_mm",
        "wall_time",
    ):
        assert key in summary
    assert summary["train_size"] == 1 + 2 * 4
    assert "lam: 4" in (run_dir / "config.yaml").read_text()
    events = list((run_dir / "tb").glob("events.out.tfevents.*"))
    assert events and sum(e.stat().st_size for e in events) > 1000
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tb"))
    acc.Reload()
    assert [e.step for e in acc.Scalars("grid/G")] == [1, 2, 3]
    model = load_model(run_dir)
    angles = model.predict(torch.tensor([[0.25, 0.05, 0.15], [0.30, -0.10, 0.05]]))
    assert angles.shape == (2, 4) and torch.isfinite(angles).all()
    assert model.network.hidden_sizes == [summary["hidden"]]


class LeastCritical(Selection):
    """Selection turned upside down: the λ candidates the network already fits best (lowest eq. 10)."""

    def choose(self, network, cand_inputs, cand_targets, train_inputs, train_targets, generator, count=None):
        return select_most_critical(-criticality(network, cand_inputs, cand_targets), count or self.lam)


def _selection_run(seed: int, least: bool) -> dict:
    # Candidates: the whole reachable 5 x 5 x 5 grid, labelled (creation.source: pool), so the only
    # difference between the two runs is which λ of them selection moves into D. A fixed net fitted
    # well by Adam each step makes D's content, not the optimiser, decide what is learned.
    s = small_settings(max_steps=6)
    s.seed = seed
    s.creation.source = "pool"
    s.network.hidden = [10]
    s.development.enabled = False
    s.adaptation.optimizer, s.adaptation.learning_rate, s.adaptation.max_iterations = "adam", 0.05, 300
    learner = build_learner(s)
    if least:
        learner.selection = LeastCritical(s.selection)
    records = []
    learner.run(records.append)
    assert len(records) == 6 and records[-1]["train/size"] == 1 + 5 * learner.selection.lam
    return records[-1]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_selection_in_the_loop_picks_what_teaches_most(seed):
    # Measured (seeds 0, 1, 2): grid error 0.22-0.32 (most critical) vs 1.15-1.51 (least critical);
    # grid position error 46-60 mm vs 77-99 mm.
    most, least = _selection_run(seed, least=False), _selection_run(seed, least=True)
    assert least["grid/error"] >= 2.0 * most["grid/error"], (most["grid/error"], least["grid/error"])
    assert least["grid/position_error_mm"] >= 1.15 * most["grid/position_error_mm"]


def test_the_converged_learner_learns_on_a_small_budget():
    """rvm1_real's learner (L-BFGS, real linear outputs, L2) on the 5 x 5 x 5 grid, 8 steps (36 examples):
    bounds an untrained net cannot meet (measured: 284 mm and G 0.01 after step 1, 42 mm and G 0.63 at the end)."""
    s = small_settings(max_steps=8)
    s.adaptation.optimizer = "lbfgs"
    s.network.output_activation = "identity"
    s.adaptation.stop_at_precision = False
    s.adaptation.precision, s.adaptation.weight_decay = 0.01, 1e-4
    s.task.output_code = CodeSettings("real", 1, 7)
    learner = build_learner(s)
    records = []
    learner.run(records.append)
    first, last = records[0], records[-1]
    # step 1 trains on the single seed example: its grid error is the untrained-like reference (~200 mm)
    assert first["grid/position_error_mm"] > 100
    assert last["grid/position_error_mm"] < 80 and last["grid/G"] > 0.5
    assert learner.network.dtype == torch.float64  # network.dtype auto


def test_unreachable_targets_are_counted_never_labelled():
    s = tiny(4)
    task = build_task(s)
    learner = build_learner(s, task, seed_everything(s.seed, 1))
    learner.run()
    c = learner.counts
    assert c.unreachable > 0  # the box holds points the arm cannot reach (43 of 125 on the grid)
    assert c.queries == c.labelled + c.unreachable
    assert len(learner.rejected) == c.unreachable
    for examples in (learner.training_set, learner.candidates):
        assert torch.isfinite(examples.angles).all()
        reached = task.teacher.forward(examples.angles.double())
        assert ((reached - examples.positions.double()).norm(dim=1) <= task.teacher.tolerance + 1e-6).all()
    from selfteach.search.genetics import rows_in

    assert not rows_in(learner.rejected, learner.training_set.inputs).any()
    assert not rows_in(learner.rejected, learner.candidates.inputs).any()
    _, reachable = task.teacher.label(task.input_code.decode(learner.rejected).double())
    assert not reachable.any()


def test_a_candidate_set_that_cannot_be_refilled_ends_the_run_as_exhausted(tmp_path):
    # Thermometer 1 unit per coordinate: 8 grid points, 4 reachable; the GA runs out in a few steps.
    s = tiny(50)
    s.task.input_code = CodeSettings("thermometer", 1)
    summary = run_experiment(s, tmp_path / "run")
    assert summary["stop_reason"] == "exhausted"
    assert summary["steps"] < 50
    assert summary["train_size"] + summary["candidates"] <= summary["grid_reachable"] == 4
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["stop_reason"] == "exhausted"
    assert load_checkpoint(tmp_path / "run").step == summary["steps"]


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


def test_step_iterations_caps_the_phases_between_steps_and_fits_the_last_step_fully():
    s = small_settings(max_steps=5)
    s.adaptation.optimizer, s.adaptation.stop_at_precision = "lbfgs", False
    s.network.output_activation = "identity"
    s.adaptation.precision, s.adaptation.step_iterations = 0.01, 5
    learner = build_learner(s)
    budgets, real = [], learner.adaptation.train

    def train(*args, budget=None, **kwargs):
        budgets.append((learner.step, budget))
        return real(*args, budget=budget, **kwargs)

    learner.adaptation.train = train
    summary = learner.run()
    assert summary["stop_reason"] == "max_steps"
    # steps 1-5 each a 5-iteration phase (none converges or reaches 0.01 so soon); the last goes on for 500
    assert budgets == [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5), (5, 500)]
    last = learner.history[-1]
    assert last["grid/G"] == evaluate(learner.model, learner.task.space.examples, learner.task)["G"]  # the fitted net
    assert last["net/weight_updates"] == summary["weight_updates"] == learner.weight_updates


def counting(monkeypatch) -> list:
    calls = []
    real = records_module.evaluate

    def evaluate(network, examples, task, prefix=""):
        calls.append(len(examples))
        return real(network, examples, task, prefix)

    monkeypatch.setattr(records_module, "evaluate", evaluate)
    return calls


def test_eval_every_skips_evaluation_between_and_always_evaluates_the_last_step(monkeypatch):
    s = tiny(7, logging__tensorboard=True)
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
    s = tiny(7, logging__tensorboard=True)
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
