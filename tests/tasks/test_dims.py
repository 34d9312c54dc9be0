"""Inputs of any dimension: the loop's paths on a task of five coordinates without a grid (``task=ball5``).

The ball task (selfteach/tasks/ball.py) answers a point of [-1, 1]^5 inside the ball |x| <= 1.2 with two
closed-form values; its 32 binary levels per coordinate make a grid of 33 million points, so it has none
and reads G on its reference set. Runs here are a few steps of a few seconds.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import torch

from selfteach.build import build_learner, build_task
from selfteach.cli import compose_settings
from selfteach.config.settings import ExperimentSettings, ReachabilitySettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.run.checkpoint import load_checkpoint
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import settings_problems
from selfteach.search.reachability import Reachability
from selfteach.tasks.ball import ball_values

BALL = ["task=ball5", "task.offgrid_targets=60", "logging.console=false", "logging.tensorboard=false"]


def _settings(*more: str) -> ExperimentSettings:
    return compose_settings([*BALL, *more])


def _strip(records):
    return [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in records]


def _same(a, b) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


@pytest.fixture(scope="module")
def task():
    return build_task(_settings())


def test_a_five_coordinate_task_without_a_grid_reads_g_on_its_reference_set(task):
    assert (task.dims, task.num_inputs, task.gridded) == (5, 25, False)
    assert task.space.levels is None and task.space.examples is task.offgrid
    assert task.grid_positions().shape == (60, 5) and task.space.num_points == 60
    radius = task.offgrid.positions.to(torch.float64).norm(dim=1)
    assert bool((radius <= 1.2 + 1e-6).all()) and float(radius.max()) > 0.8  # answered, and spread in the ball
    # the teacher's closed form: (mean sin(π x / 2), |x|² / r²); outside the ball no answer
    examples, answered = task.label(torch.tensor([[0.5, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0]]))
    assert answered.tolist() == [True, False]
    assert examples.values[0].tolist() == pytest.approx([math.sin(math.pi / 4) / 5, 0.25 / 1.44], abs=1e-6)
    assert examples.inputs.shape == (1, 25)
    # five lows and highs are a valid box; a sixth low without a high is named
    s = _settings()
    assert settings_problems(s) == []
    s.task.workspace_low = [*s.task.workspace_low, 0.0]
    assert any(p.startswith("task.workspace_low/high: need one low and one high") for p in settings_problems(s))
    # without a grid, what labels every input up front (eq. 10 from a pool, passive training) is refused,
    # named by the setting; a pool of random or greedy picks samples the box
    for change in ("creation.source=pool", "method=passive"):
        problems = settings_problems(_settings(change))
        assert len(problems) == 1 and problems[0].startswith("task.grid: without a grid"), problems
    for strategy in ("random", "igs"):
        assert settings_problems(_settings("creation.source=pool", f"selection.strategy={strategy}")) == []


def test_a_run_reads_its_grid_metrics_on_the_reference_set(tmp_path):
    summary = run_experiment(_settings("stopping.max_steps=2", "logging.figures=false"), tmp_path / "run")
    assert summary["grid_points"] == summary["grid_reachable"] == 60
    assert summary["grid_G"] == summary["offgrid_G"] and summary["grid_value_error"] == summary["offgrid_value_error"]
    assert summary["queries"] > 1
    from selfteach import load_model

    model = load_model(tmp_path / "run")  # the model file answers points of five coordinates, and only those
    assert model.predict(torch.zeros(4, 5)).shape == (4, 2)
    with pytest.raises(ValueError, match=r"shape \(N, 5\), one column per coordinate"):
        model.predict(torch.zeros(4, 3))


@pytest.mark.parametrize("genes", ["code", "real"])
def test_creation_breeds_fresh_five_coordinate_children_in_the_box(task, genes):
    learner = build_learner(_settings(f"creation.genes={genes}", "creation.immigrants=50"), task)
    creation, train = learner.creation, task.offgrid.take(torch.arange(8))
    counts = type(learner.counts)()
    g = torch.Generator().manual_seed(3)
    positions, inputs = creation.fresh_children(train, torch.ones(8), train.inputs, g, counts)
    assert positions.shape[1] == 5 and inputs.shape[1] == 25 and positions.shape[0] > 0
    assert bool(((positions >= task.low) & (positions <= task.high)).all())
    assert counts.bred == max(creation.offspring, creation.brood) + 50
    # every child is fresh: none is a parent, none twice
    assert not any(bool((inputs == row).all(dim=1).any()) for row in train.inputs)
    assert torch.unique(inputs, dim=0).shape[0] == inputs.shape[0]
    # children differ from their parents by the operators, so they move off the parents' points
    near = torch.cdist(positions.double(), train.positions.double()).min(dim=1).values
    assert float(near.max()) > 0.05


def test_immigrants_without_a_grid_draw_every_level_of_every_coordinate_uniformly(task):
    learner = build_learner(_settings(), task)
    genomes = learner.creation.random_genomes(3200, torch.Generator().manual_seed(0))
    levels = task.input_code.value_to_level(task.coordinates(task.genomes_to_positions(genomes)[0]).double())
    levels = levels.round().long()
    assert genomes.shape == (3200, 25)
    for axis in range(5):  # 32 levels, 100 expected each: a multinomial's counts within 50..150
        counts = torch.bincount(levels[:, axis], minlength=32)
        assert counts.shape[0] == 32 and int(counts.min()) > 50 and int(counts.max()) < 150, (axis, counts)
    # the coordinates are drawn independently: no two axes move together
    corr = torch.corrcoef(levels.double().t())
    assert float((corr - torch.eye(5, dtype=torch.float64)).abs().max()) < 0.1


def test_the_reachability_rules_learn_the_ball_from_the_teachers_answers(task):
    g = torch.Generator().manual_seed(1)
    points = torch.rand(600, 5, generator=g, dtype=torch.float64) * 2 - 1
    answered = torch.isfinite(ball_values(points, 1.2)).all(dim=1)
    seen, held = points[:400], points[400:]
    ok, truth = answered[:400], ~answered[400:]
    majority = max(float(truth.double().mean()), 1 - float(truth.double().mean()))
    accuracy = {}
    for method in ("knn", "logistic", "shadow"):
        rule = Reachability(ReachabilitySettings(enabled=True, method=method))
        skip = rule.probably_unreachable(held, seen[ok], seen[~ok], task.low, task.high)
        accuracy[method] = float((skip == truth).double().mean())
    # measured: knn and shadow 0.78, logistic 0.92 (a quadric boundary, which the ball is), the majority 0.62
    assert accuracy["logistic"] > 0.88 and accuracy["knn"] > majority + 0.1 and accuracy["shadow"] > majority + 0.1
    # a point at the box's corner, far outside, is judged unreachable; the centre reachable
    rule = Reachability(ReachabilitySettings(enabled=True, method="logistic"))
    corner_centre = torch.tensor([[1.0] * 5, [0.0] * 5], dtype=torch.float64)
    risk = rule.unreachable_probability(corner_centre, seen[ok], seen[~ok], task.low, task.high)
    assert float(risk[0]) > 0.9 and float(risk[1]) < 0.1


def _committee(steps: int) -> ExperimentSettings:
    return _settings(
        "+experiment=rvm1_committee",
        *BALL,
        f"stopping.max_steps={steps}",
        "creation.committee.max_iter=40",
        "adaptation.max_iterations=100",
        "creation.schedule=every_step",
        "creation.genes=real",
        "creation.reachability.method=logistic",
    )


def test_a_committee_run_on_five_coordinates_resumes_bit_identically():
    """The committee scores five-coordinate children, the rule skips some, and a run stopped after 2 steps and
    resumed for a third gives the records, sets and counts of one run of 3 (the learner's state round trip)."""
    straight = build_learner(_committee(3))
    straight.run()
    records = straight.history
    corr = [r["search/criticality_rank_corr"] for r in records if r["stop_reason"] is None]
    assert any(math.isfinite(c) for c in corr)  # the committee's estimates reached the record
    assert straight.counts.queries > 20 and straight.training_set.positions.shape[1] == 5
    assert straight.counts.skipped > 0 and straight.counts.unreachable > 0  # the rule met the ball's edge
    first = build_learner(_committee(2))
    first.run()
    second = build_learner(_committee(3))
    second.load_state_dict(first.state_dict())
    assert second.resume()
    second.run()
    a, b = _strip(straight.history), _strip(second.history)
    assert len(a) == len(b) == 3
    for ra, rb in zip(a, b):
        assert ra.keys() == rb.keys() and all(_same(ra[k], rb[k]) for k in ra), ra["step"]
    for name in ("positions", "values", "inputs", "targets", "generation"):
        assert torch.equal(getattr(straight.training_set, name), getattr(second.training_set, name)), name
        assert torch.equal(getattr(straight.candidates, name), getattr(second.candidates, name)), name
    assert torch.equal(straight.rejected, second.rejected) and straight.counts == second.counts


def test_a_five_coordinate_run_resumed_from_its_checkpoint_file_is_bit_identical(tmp_path: Path):
    quick = ("logging.figures=false", "adaptation.max_iterations=100")
    through = run_experiment(_settings("stopping.max_steps=4", *quick), tmp_path / "through")
    run = tmp_path / "halves"
    run_experiment(_settings("stopping.max_steps=2", *quick), run)
    saved = load_checkpoint(run)
    assert saved.step == 2 and saved.learner["train"]["positions"].shape[1] == 5
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 4
    summary = run_experiment(again, run)

    def lines(d: Path):
        import json

        return [_strip([json.loads(x)])[0] for x in (d / "metrics.jsonl").read_text().splitlines()]

    assert lines(run) == lines(tmp_path / "through")
    assert {k: v for k, v in summary.items() if k not in WALL_CLOCK_KEYS} == {
        k: v for k, v in through.items() if k not in WALL_CLOCK_KEYS
    }


def test_a_box_of_five_coordinates_is_drawn_on_pairs_of_axes(task):
    from selfteach.figures import axis_pairs, run_figures

    assert axis_pairs(5) == [(0, 1), (2, 3), (4, 0)] and axis_pairs(6) == [(0, 1), (2, 3), (4, 5)]
    learner = build_learner(_settings("stopping.max_steps=1", "adaptation.max_iterations=50"), task)
    learner.run()
    d = learner.training_set
    figures = run_figures(learner.history, d.positions, d.generation, d.values, task, "ball5")
    assert set(figures) == {"fig8_growth", "fig9_projections"}
    panels = [ax for ax in figures["fig9_projections"].axes if ax.get_xlabel()]
    assert [(ax.get_xlabel(), ax.get_ylabel()) for ax in panels] == [("x1", "x2"), ("x3", "x4"), ("x5", "x1")]


def test_the_new_tasks_provide_every_member_of_the_interface(task):
    from selfteach.tasks.interface import Task, missing_members

    pose = build_task(compose_settings(["+experiment=pose6_position", "task.offgrid_targets=5"]))
    for t in (task, pose):
        assert missing_members(t) == [] and isinstance(t, Task), type(t).__name__
    assert pose.dims == 3 and pose.teacher.label(torch.zeros(1, 3, dtype=torch.float64))[0].shape == (1, 6)
