"""Tasks beyond one robot (METHOD.md §8): every task config runs, the README's own task runs as written, the
two-spirals teacher and its class-balanced reproductivity (eq. 11), and what a task kind may not be."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from helpers import ROOT

from selfteach.build import build_learner, build_task
from selfteach.cli import CONFIG_DIR, compose_settings
from selfteach.config.settings import ExperimentSettings
from selfteach.run.experiment import run_experiment
from selfteach.run.model_io import load_model
from selfteach.run.validation import ConfigError, settings_problems, validate_settings
from selfteach.tasks.codes import vector_code
from selfteach.tasks.spirals import SpiralsTask, spiral_class, spiral_points
from selfteach.tasks.task import FunctionTeacher, GridTask, task_class

TASKS = sorted(p.stem for p in (CONFIG_DIR / "task").glob("*.yaml"))
SMALL = [
    "task.offgrid_targets=10",
    "stopping.max_steps=2",
    "logging.tensorboard=false",
    "logging.console=false",
    "logging.checkpoint=false",
    "logging.figures=false",
]


# ------------------------------------------------------------------ every task config, two selection steps
@pytest.mark.parametrize("task", TASKS)
def test_every_task_config_composes_and_runs_two_selection_steps(task, tmp_path):
    assert {"rvm1", "planar3", "spirals"} <= set(TASKS)
    extra = ["task.params.reference_levels=20"] if task == "spirals" else []
    s = compose_settings(["+experiment=converged", f"task={task}", "task.input_code.units=6", *SMALL, *extra])
    summary = run_experiment(s, tmp_path)
    assert summary["steps"] == 2 and summary["stop_reason"] == "max_steps"
    lines = [json.loads(x) for x in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert [r["step"] for r in lines] == [1, 2]
    names = type(build_task(s)).metric_names
    assert all(f"grid/{k}" in lines[-1] and f"offgrid/{k}" in lines[-1] for k in names)
    assert math.isfinite(summary["objective"]) and summary["objective_key"].startswith("offgrid_")


# ------------------------------------------------------------------------ the README's task, as written
def _readme_examples() -> dict[str, str]:
    text = (ROOT / "docs" / "TASKS.md").read_text()
    return {m.group(1): m.group(2) for m in re.finditer(r"<!-- example: (\S+) -->\n```\w*\n(.*?)```", text, re.S)}


@pytest.mark.slow
def test_the_readme_example_task_runs_as_written(tmp_path):
    blocks = _readme_examples()
    assert {"my_tasks.py", "my_configs/task/dome.yaml", "command"} <= set(blocks)
    for name, body in blocks.items():
        if name != "command":
            (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / name).write_text(body)
    command = blocks["command"].strip()
    assert command.startswith("PYTHONPATH=. selfteach-train ")
    exe = shutil.which("selfteach-train") or str(Path(sys.executable).parent / "selfteach-train")
    # the package under test first (the README's PYTHONPATH=. puts the example's folder on the path)
    command = command.replace("PYTHONPATH=.", f"PYTHONPATH=.:{ROOT}", 1)
    command = command.replace("selfteach-train", exe, 1) + (
        f" hydra.run.dir={tmp_path / 'run'} logging.tensorboard=false logging.checkpoint=false"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    budget = int(re.search(r"stopping\.max_labels=(\d+)", command).group(1))
    assert summary["stop_reason"] == "max_labels" and summary["labelled"] == budget  # a hard budget
    # the dome has no answer off the unit disc: the teacher refused the grid's corners
    assert 0 < summary["grid_reachable"] < summary["grid_points"] == 21 * 21
    assert "offgrid_value_error" in summary and (tmp_path / "run" / "fig8_growth.png").is_file()
    # A learning bound no constant answer meets: the best constant height (the reference set's median, which
    # minimises the mean absolute error) misses by about 0.2 on average; the net must do at least 3x better.
    bounds = _dome_bounds(tmp_path)
    assert summary["offgrid_value_error"] < bounds["best constant"] / 3


def _dome_bounds(tmp_path) -> dict[str, float]:
    """The README task's reference set (as dome.yaml builds it) scored by the best constant answer and by an
    untrained net."""
    import sys

    blocks = _readme_examples()
    (tmp_path / "my_tasks.py").write_text(blocks["my_tasks.py"])
    sys.path.insert(0, str(tmp_path))
    try:
        s = compose_settings(
            [
                "+experiment=converged",
                "task=rvm1",
                "task.kind=my_tasks:DomeTask",
                "task.workspace_low=[-1.0,-1.0,0.0]",
                "task.workspace_high=[1.0,1.0,0.0]",
                "task.input_code.units=20",
                "task.output_code.kind=real",
                "task.output_code.units=1",
                "task.output_code.levels=11",
                "task.offgrid_targets=200",
            ]
        )
        task = build_task(s)
        learner = build_learner(s, task)
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("my_tasks", None)
    from selfteach.tasks.metrics import evaluate

    heights = task.offgrid.values.double()[:, 0]
    return {
        "best constant": float((heights - heights.median()).abs().mean()),
        "untrained": evaluate(learner.network, task.offgrid, task)["value_error"],
    }


def test_no_constant_answer_and_no_untrained_net_meets_the_readme_task_bound(tmp_path):
    """The bound above is one only learning moves past: the best constant answer is at 3x it, as far as a
    constant 0.7 (0.195: the old bound of 0.25 let it pass), and an untrained net is farther still."""
    bounds = _dome_bounds(tmp_path)
    assert 0.15 < bounds["best constant"] < 0.25
    assert bounds["untrained"] > bounds["best constant"]


# --------------------------------------------------------------------------------------- two spirals
def test_the_spirals_teacher_labels_lang_and_witbrocks_points_with_their_classes():
    points, classes = spiral_points()
    assert points.shape == (194, 2)
    assert torch.allclose(points[0], torch.tensor([0.0, 6.5], dtype=torch.float64))  # i = 0: (r sin 0, r cos 0)
    assert torch.allclose(
        points[96], 6.5 * 8 / 104 * torch.tensor([math.sin(6 * math.pi), math.cos(6 * math.pi)], dtype=torch.float64)
    )
    i = torch.arange(97, dtype=torch.float64)  # Lang & Witbrock's formula, point by point
    r = 6.5 * (104 - i) / 104
    assert torch.allclose(
        points[:97], torch.stack([r * torch.sin(i * math.pi / 16), r * torch.cos(i * math.pi / 16)], 1)
    )
    assert torch.equal(spiral_class(points), classes)
    more, _ = spiral_points(50, 6.5, 5.0)  # five turns: the radii stay positive, falling to 8/104 of 6.5
    assert float(more.norm(dim=1).min()) == pytest.approx(6.5 * 8 / 104)
    # a point just off a spiral keeps its class; mirrored through the origin it takes the other one
    g = torch.Generator().manual_seed(0)
    near = points + 0.05 * torch.randn(points.shape, generator=g, dtype=torch.float64)
    assert torch.equal(spiral_class(near), classes)
    assert torch.equal(spiral_class(-near), 1 - classes)


def test_spirals_task_reference_grid_and_categories():
    s = compose_settings(["+experiment=spirals", "task.input_code.units=8", "task.params.reference_levels=30"])
    task = build_task(s)
    assert isinstance(task, SpiralsTask) and task.has_categories and task.num_categories == 2
    assert len(task.offgrid) == 900 and task.space.num_reachable == task.space.num_points == 81
    assert 0.4 < float(task.offgrid.angles.mean()) < 0.6  # the two classes share the plane about equally
    assert torch.equal(task.categories(task.offgrid), task.offgrid.angles[:, 0].long())
    # accuracy of outputs that are the teacher's classes, then of their flip
    right = task.output_code.encode(task.offgrid.angles)
    assert task.metrics(right, task.offgrid)["accuracy"] == 1.0
    assert task.metrics(1.0 - right, task.offgrid)["accuracy"] == 0.0


def test_class_balanced_reproductivity_of_the_spirals_gives_eq11_probabilities():
    s = compose_settings(["+experiment=spirals", "task.input_code.units=8", "task.params.reference_levels=10"])
    task = build_task(s)
    learner = build_learner(s, task)
    creation = learner.creation
    assert creation.reproductivity == "class_balanced"
    # A fabricated D: three examples of class 0, one of class 1 (positions on the spirals' points).
    points, classes = spiral_points()
    pick = torch.tensor([0, 5, 9, 97 + 3])  # class 1, 1, 1 (first spiral), class 0 (second)
    positions = task.positions_of(points[pick])
    train, answered = task.label(positions)
    assert answered.all() and task.categories(train).tolist() == [1, 1, 1, 0]
    e = torch.tensor([1.0, 1.0, 2.0, 5.0], dtype=torch.float64)
    # eq. 11: N = 4, M = 2; R_1 = 1/2 (1 - 3/4) = 1/8, R_0 = 1/2 (1 - 1/4) = 3/8; within a class in
    # proportion to e: [1/4, 1/4, 1/2] and [1]: raw [1/32, 1/32, 2/32, 12/32], normalised [1, 1, 2, 12]/16.
    r = creation.parent_probabilities(train, e)
    assert torch.allclose(r, torch.tensor([1.0, 1.0, 2.0, 12.0], dtype=torch.float64) / 16)
    # ... while eq. 15 would give e / sum(e)
    creation.reproductivity = "general"
    assert torch.allclose(creation.parent_probabilities(train, e), e / e.sum())


@pytest.mark.slow
def test_spirals_experiment_runs_and_its_model_loads(tmp_path):
    s = compose_settings(
        [
            "+experiment=spirals",
            "task.input_code.units=8",
            "task.params.reference_levels=20",
            "stopping.max_steps=3",
            "logging.tensorboard=false",
            "logging.console=false",
        ]
    )
    summary = run_experiment(s, tmp_path)
    assert summary["steps"] == 3 and summary["unreachable"] == 0
    assert summary["objective_key"] == "offgrid_error_rate"
    assert summary["objective"] == pytest.approx(1.0 - summary["offgrid_accuracy"])
    assert (tmp_path / "fig_spirals.png").is_file() and (tmp_path / "fig8_growth.png").is_file()
    assert not (tmp_path / "fig10_joint_space.png").exists()  # no arm, no joint space
    model = load_model(tmp_path)
    assert model.joints == ["class"] and model.task.kind == "spirals"
    again = model.build_task()
    assert isinstance(again, SpiralsTask) and len(again.offgrid) == 400
    # scripts/evaluate.py reads any task's model: the grid and fresh random points
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "evaluate.py"), str(tmp_path), "--targets", "50"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    report = json.loads(done.stdout)
    assert report["fresh"]["examples"] == 50 and 0.0 <= report["fresh"]["accuracy"] <= 1.0
    assert report["grid"]["accuracy"] == pytest.approx(summary["grid_accuracy"], abs=1e-6)


# --------------------------------------------------------------------------------- bad tasks, named
def test_an_unknown_task_kind_is_named():
    s = compose_settings(["+experiment=converged", "task.kind=nosuchtask"])
    with pytest.raises(ConfigError, match=r"task\.kind: 'nosuchtask' is not a known task"):
        validate_settings(s)
    s = compose_settings(["+experiment=converged", "task.kind=no_such_module:Task"])
    with pytest.raises(ConfigError, match=r"task\.kind: cannot import module 'no_such_module'"):
        validate_settings(s)
    with pytest.raises(ValueError, match="has no 'Nothing'"):
        task_class("selfteach.tasks.task:Nothing")
    with pytest.raises(ValueError, match="not a task class"):
        task_class("selfteach.tasks.task:coded_axes")


def test_bad_spirals_params_and_class_balanced_without_categories_are_named():
    s = compose_settings(["+experiment=spirals", "task.params.turns=-1", "+task.params.colour=red"])
    with pytest.raises(ConfigError) as err:
        validate_settings(s)
    text = str(err.value)
    assert "task.params.turns: must be a finite number > 0" in text and "task.params.colour: is not a setting" in text
    s = compose_settings(["+experiment=rvm1", "creation.reproductivity=class_balanced"])
    with pytest.raises(
        ConfigError,
        match=r"creation\.reproductivity: 'class_balanced' \(eq\. 11\) needs a task "
        r"with categories; the task 'ik' \(IKTask\) defines none",
    ):
        validate_settings(s)


def test_a_function_teacher_counts_nan_rows_as_unanswered_and_checks_its_shape():
    t = FunctionTeacher(lambda p: torch.where(p[:, 0] > 0, p[:, 0], torch.nan), ["v"], [0.0], [1.0])
    values, answered = t.label(torch.tensor([[0.5, 0, 0], [-0.5, 0, 0]], dtype=torch.float64))
    assert answered.tolist() == [True, False] and values[:, 0].tolist() == [0.5, 0.0]
    wrong = FunctionTeacher(lambda p: p[:, :2], ["v"], [0.0], [1.0])
    with pytest.raises(ValueError, match=r"returned shape \(2, 2\) for 2 positions; expected \(2, 1\)"):
        wrong.label(torch.zeros(2, 3, dtype=torch.float64))
    with pytest.raises(ValueError, match="low < high"):
        FunctionTeacher(lambda p: p, ["v"], [1.0], [1.0])
    with pytest.raises(NotImplementedError, match="make_teacher"):
        GridTask.make_teacher({})


def test_examples_carry_their_generation_through_take_cat_and_a_state():
    """Each example keeps the step it joined D or C in: new examples are of generation 0, ``of_generation``
    sets it, ``take`` and ``cat`` carry it row by row, and ``as_dict``/``from_dict`` round-trip it."""
    from selfteach.tasks.examples import Examples

    def batch(n: int, first: float) -> Examples:
        x = torch.arange(first, first + n, dtype=torch.float64).unsqueeze(1)
        return Examples(x.expand(n, 3), x, x.expand(n, 2), x)

    seeds, bred = batch(2, 0.0), batch(3, 10.0).of_generation(4)
    assert seeds.generation.tolist() == [0, 0] and seeds.generation.dtype == torch.long
    both = Examples.cat([seeds, bred])
    assert both.generation.tolist() == [0, 0, 4, 4, 4]
    picked = both.take(torch.tensor([3, 0]))
    assert picked.generation.tolist() == [4, 0] and picked.positions[:, 0].tolist() == [11.0, 0.0]
    again = Examples.from_dict(picked.as_dict())
    assert all(torch.equal(getattr(again, f), getattr(picked, f)) for f in ("positions", "generation"))
    state = picked.as_dict()
    del state["generation"]
    with pytest.raises(ValueError, match="generation"):
        Examples.from_dict(state)  # a state without generations is not silently of generation 0


@pytest.mark.parametrize(
    "low, high",
    [([0.0, 2.0, 0.0], [1.0, 1.0, 0.0]), ([0.0, 0.0], [1.0, 1.0, 1.0]), ([0.5, 0.5, 0.0], [0.5, 0.5, 0.0])],
)
def test_a_task_built_without_settings_is_told_what_validation_says(low, high):
    # GridTask asks the rule validation asks of task.workspace_low/high (one function, not a copy of it)
    s = ExperimentSettings()
    s.task.workspace_low, s.task.workspace_high = low, high
    (problem,) = settings_problems(s)
    teacher = FunctionTeacher(lambda p: p[:, :1], ["v"], [0.0], [1.0])
    code = vector_code("thermometer", 4, [0.0], [1.0])
    with pytest.raises(ValueError) as err:
        GridTask(teacher, code, code, workspace_low=low, workspace_high=high)
    assert problem == f"task.{err.value}"
    with pytest.raises(ValueError, match="offgrid_targets: must be an integer >= 0, got -1"):
        GridTask(teacher, code, code, offgrid_targets=-1)
