"""The lessons tables as comparisons (configs/comparison/*_lessons.yaml): each budget of movements a run of its
own, each row an experiment under its overrides, run by selfteach-compare into the runs scripts/lessons_table.py
made by hand, with the table's own columns (selfteach.analysis.lessons)."""

from __future__ import annotations

import json
import math

import pytest
import torch
from helpers import ROOT, composed, records, without_wall

from selfteach.analysis import compare, launch, lessons, methods
from selfteach.cli import compose_settings
from selfteach.run.experiment import run_experiment

LESSONS = ("rvm1_lessons", "planar3_free_lessons", "planar3_lessons")
# What scripts/lessons_table.py ran every row under (its COMMON, QUIET and coverage), before it was a comparison.
LESSONS_TABLE = [
    "stopping.target_g=1.1",
    "stopping.max_seconds=900",
    "stopping.final_fit=true",
    "stopping.max_queries=100000",
    "logging.figures=false",
    "logging.tensorboard=false",
    "logging.checkpoint=false",
    "logging.console=false",
    "logging.coverage_mm=5",
]


def _same(value):
    """A record as exact text (NaN equal to NaN)."""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    if isinstance(value, dict):
        return {k: _same(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_same(v) for v in value]
    return value


def test_the_lessons_comparisons_run_each_budget_of_movements_as_a_run_of_its_own(tmp_path):
    for task in LESSONS:
        spec = methods.task_comparison(task)
        assert spec.runs_per_budget and spec.budget_key == "stopping.max_movements" and spec.budget_word == "movements"
        assert not any(o.startswith("stopping.max_movements=") for o in spec.budget())  # each run carries its own
    spec = methods.task_comparison("rvm1_lessons")
    assert len(spec.methods) == 29 and spec.columns == ("wasted_share", "movements_per_example")
    teacher = spec.methods["rvm1_movement_teacher"]
    assert (teacher.config, teacher.overrides) == ("rvm1_movement", ("lessons=teacher",))
    units = methods.budget_runs(spec, ["rvm1_movement_teacher", "rvm1_critic"], (51, 501))
    assert list(units.methods) == [f"{m}_m{b}" for m in ("rvm1_movement_teacher", "rvm1_critic") for b in (501, 51)]
    assert methods.split_budget_run(spec, "rvm1_movement_teacher_m501") == ("rvm1_movement_teacher", 501)
    commands = launch.sweep_commands(tmp_path, list(units.methods), [0, 1], ["seed_examples=1"], jobs=1, spec=units)
    assert len(commands) == 4  # a multirun per method and budget
    cmd = commands[[i for i, c in enumerate(commands) if "name=rvm1_movement_teacher_m51" in c][0]]
    assert cmd[cmd.index("--multirun") + 1] == "+experiment=rvm1_movement" and "seed=0,1" in cmd
    # its name, its override, its budget, then the comparison's budget and the caller's overrides (which win)
    tail = cmd[cmd.index("name=rvm1_movement_teacher_m51") :]
    assert tail[:3] == ["name=rvm1_movement_teacher_m51", "lessons=teacher", "stopping.max_movements=51"]
    assert tail[3:-1] == list(spec.budget()) and tail[-1] == "seed_examples=1"
    critic = next(c for c in commands if "name=rvm1_critic_m501" in c)
    assert "+experiment=rvm1_critic" in critic and "stopping.max_movements=501" in critic


@pytest.mark.parametrize(
    "old, new, match",
    [
        (
            "methods:\n",
            "methods:\n  planar3_movement_m5: {experiment: planar3_movement}\n",
            r"_m5'\] read as another's",
        ),
        ("columns: [wasted_share,", "columns: [wasted,", r"columns names \['wasted'\]; the columns are"),
        ("budget_key: stopping.max_movements", "budget_key: stopping.max_moves", "budget_key must be one of"),
        ("runs_per_budget: true", "runs_per_budget: yes please", "runs_per_budget must be true or false"),
        ("stopping.max_movements=21, ", "", r"quick must set stopping.max_movements"),
        ("    experiment: planar3_movement\n", "    experiment: planar3_movment\n", "no experiment config"),
        ('description: "goals at random', "description: [goals at random", r"description must be a line"),
    ],
)
def test_a_mistake_in_a_lessons_file_names_its_key(tmp_path, monkeypatch, old, new, match):
    import shutil

    copy = tmp_path / "configs"
    shutil.copytree(ROOT / "configs", copy)
    path = copy / "comparison" / "planar3_lessons.yaml"
    if "experiment: planar3_movement\n" in old:  # planar3_lessons has no method under overrides: give it one
        path.write_text(path.read_text() + "  planar3_teacher:\n    experiment: planar3_movement\n")
    assert old in path.read_text()
    path.write_text(path.read_text().replace(old, new, 1).replace('[goals at random in the box, no creation"', "[a]"))
    monkeypatch.setattr(methods, "config_dir", lambda: copy)
    methods.task_comparison.cache_clear()
    try:
        with pytest.raises(ValueError, match=match):
            methods.task_comparison("planar3_lessons")
    finally:
        methods.task_comparison.cache_clear()


def test_the_posture_columns_by_hand(tmp_path):
    # three examples: two within 20 mm of each other whose end yaws differ by 0.1 rad, one far away
    angles = [[0.1, 0.2, 0.3], [0.1, 0.2, 0.4], [1.0, 1.0, 1.0]]
    positions = [[0.10, 0.20, 0.0], [0.11, 0.20, 0.0], [0.5, 0.5, 0.0]]
    (tmp_path / "training_set.json").write_text(json.dumps({"train_positions": positions, "train_angles": angles}))
    assert lessons.yaw_disagreement(tmp_path) == pytest.approx(0.1 * 180 / math.pi)
    assert math.isnan(lessons.yaw_disagreement(tmp_path, radius=0.005))  # no two examples that near
    summary = {"labelled": 11, "queries": 30, "movements": 40}
    assert lessons.movements_per_example(summary) == 4.0  # the lessons past the seed
    assert lessons.movements_per_example({"labelled": 11, "queries": 30}) == 3.0  # a teacher: its queries


@pytest.mark.slow
def test_selfteach_compare_makes_the_lessons_table_from_the_runs_lessons_table_made(tmp_path):
    """A row of the redundant arm's table (an experiment under overrides of its own) at 6 and 11 movements: each cell's run has the records of the run that scripts/lessons_table.py started with the same overrides,
    and the report's first table has its columns: error / coverage per budget, waste, movements per example and
    the posture's two."""
    sweep = tmp_path / "sweep"
    args = ["task=planar3_free_lessons", "--methods", "planar3_free_movement_frontier"]
    rc = compare.main([*args, "--seeds", "0,", "--budgets", "6,11", "--jobs", "1", "--sweep-dir", str(sweep)])
    assert rc == 0
    done = sorted(p.parent.name for p in sweep.glob("*/summary.json"))
    assert done == [f"{m}_m{b}_seed0" for m in ("planar3_free_movement_frontier",) for b in (11, 6)]
    # lessons_table's command for the row "movement, frontier goals, 430 mm steps", M = 11, seed 0
    row = ["+experiment=planar3_free_movement", "exploration.goals=frontier", "exploration.frontier_step=0.43"]
    by_hand = tmp_path / "by_hand"
    summary = run_experiment(compose_settings([*row, "seed=0", "stopping.max_movements=11", *LESSONS_TABLE]), by_hand)
    ran = sweep / "planar3_free_movement_frontier_m11_seed0"
    assert _same(records(ran)) == _same(records(by_hand)) and len(records(ran)) > 2
    assert _same(without_wall(json.loads((ran / "summary.json").read_text()))) == _same(without_wall(summary))
    assert (ran / "training_set.json").read_text() == (by_hand / "training_set.json").read_text()
    text = (sweep / "report.md").read_text()
    table = text[text.index("at equal numbers of movements") :].split("\n\n")[2].splitlines()
    head = [c.strip() for c in table[0].strip("|").split("|")]
    assert head[:3] == ["method", "6 movements", "11 movements"]
    assert head[3:] == [
        "wasted at 11",
        "movements per learned example at 11",
        "end-yaw disagreement within 20 mm (°) at 11",
        "miss of the mean posture within 30 mm (mm) at 11",
    ]
    cells = dict(zip(head, (c.strip() for c in table[2].strip("|").split("|"))))
    assert cells["method"] == "`planar3_free_movement_frontier`"
    error, share = cells["11 movements"].split(" / ")
    assert float(error) == pytest.approx(summary["offgrid_position_error_mm"], abs=0.05)
    assert float(share) == pytest.approx(summary["offgrid_coverage"], abs=0.005)
    assert cells["wasted at 11"] == f"{summary['wasted_share']:.0%}"
    assert float(cells["end-yaw disagreement within 20 mm (°) at 11"]) == pytest.approx(
        lessons.yaw_disagreement(by_hand), abs=0.05
    )
    saved = json.loads((sweep / "comparison.json").read_text())
    assert saved["task"] == "planar3_free_lessons" and set(saved["at_budgets"]) == {"planar3_free_movement_frontier"}
    assert "| `planar3_free_movement_frontier` | movement, frontier goals, 430 mm steps" in text
    # rebuilt from the sweep dir alone, the report is the same comparison's
    (sweep / "report.md").unlink()
    assert compare.main(["--from", str(sweep)]) == 0
    assert "11 movements" in (sweep / "report.md").read_text()


def test_lessons_table_is_an_alias_of_selfteach_compare():
    """scripts/lessons_table.py, which the docs' commands name, hands its options to selfteach-compare."""
    argv = ["--arm", "planar3", "--seeds", "0", "--budgets", "101", "251", "--only", "planar3_movement", "--out", "D"]
    assert lessons.lessons_table_arguments(argv) == [
        "task=planar3_lessons",
        "--seeds",
        "0,",  # the seed 0, not a count of none
        "--jobs",
        "1",
        "--sweep-dir",
        "D",
        "--resume",
        "--budgets",
        "101,251",
        "--methods",
        "planar3_movement",
    ]
    assert compare._seeds("0,") == [0] and compare._seeds("3") == [0, 1, 2] and compare._seeds("5,6,7") == [5, 6, 7]
    assert lessons.lessons_table_arguments(["--seeds", "5", "6"])[:3] == ["task=rvm1_lessons", "--seeds", "5,6"]


def test_the_lessons_table_from_runs_by_hand(tmp_path):
    """Runs of two rows at 11 and 21 movements: the table lists them in the file's order (not the folders'), each
    budget's cell its own runs' final error / coverage, the waste and movements per example at the last."""
    from selfteach.analysis import report

    for method, errors in (("planar3_goal_babbling", (30.0, 20.0)), ("planar3_movement", (12.0, 6.0))):
        for budget, error in zip((11, 21), errors):
            for seed in (0, 1):
                run_dir = tmp_path / f"{method}_m{budget}_seed{seed}"
                run_dir.mkdir()
                config = f"name: {method}_m{budget}\nseed: {seed}\nlogging: {{coverage_mm: 5.0}}\n"
                (run_dir / "config.yaml").write_text(config)
                summary = {"stop_reason": "max_movements", "offgrid_position_error_mm": error + seed, "queries": 30}
                summary |= {
                    "offgrid_coverage": 0.25 * (1 + seed),
                    "wasted_share": 0.1,
                    "labelled": 11,
                    "movements": budget,
                }
                (run_dir / "summary.json").write_text(json.dumps(summary))
                record = {
                    "step": 1,
                    "search/labelled": 11,
                    "search/queries": budget,
                    "offgrid/position_error_mm": error,
                }
                (run_dir / "metrics.jsonl").write_text(json.dumps(record) + "\n")
    spec = methods.task_comparison("planar3_lessons")
    text = report.write_report(tmp_path, figure=False, coverage=False, spec=spec).read_text()
    assert "8 runs in" in text
    table = text[text.index("at equal numbers of movements") :].split("\n\n")[2].splitlines()
    assert table[0] == "| method | 11 movements | 21 movements | wasted at 21 | movements per learned example at 21 |"
    assert table[2] == "| `planar3_movement` | 12.5 ± 0.7 / 0.38 | 6.5 ± 0.7 / 0.38 | 10% ± 0% | 2.1 ± 0.0 |"
    assert table[3].startswith("| `planar3_goal_babbling` | 30.5 ± 0.7 / 0.38 | 20.5 ± 0.7 / 0.38 |")
    assert "| `planar3_movement` | movement (bred goals, own answers, no IK) |" in text
    saved = json.loads((tmp_path / "comparison.json").read_text())
    assert saved["at_budgets"]["planar3_movement"]["11"]["offgrid_position_error_mm"] == [12.0, 13.0]


def test_the_pose_posture_columns_by_hand(tmp_path):
    # poses (position, rotation vector): 0 and 1 within 20 mm and 3° (their postures 0.1 rad apart), 0 and 2 within
    # 20 mm but 10° apart (not one pose), 3 far away
    deg = math.pi / 180
    positions = [[0.1, 0.2, 0.3, 0, 0, 0], [0.11, 0.2, 0.3, 3 * deg, 0, 0], [0.1, 0.21, 0.3, 0, 10 * deg, 0]]
    positions.append([0.5, 0.5, 0.5, 0, 0, 0])
    angles = [[0.0] * 6, [0.1] + [0.0] * 5, [1.0] * 6, [2.0] * 6]
    (tmp_path / "training_set.json").write_text(json.dumps({"train_positions": positions, "train_angles": angles}))
    assert lessons.posture_disagreement(tmp_path) == pytest.approx(0.1 * 180 / math.pi)
    assert lessons.neighbour_pairs(torch.tensor(positions)).tolist() == [[0, 1]]
    assert lessons.neighbour_pairs(torch.tensor(positions), angle_deg=11).tolist() == [[0, 1], [0, 2], [1, 2]]
    assert math.isnan(lessons.posture_disagreement(tmp_path, radius=0.005))


def test_the_miss_of_the_mean_posture_tells_one_branch_from_two():
    """Lessons of one smooth posture family average to a posture of it (a miss of the curvature's, under a mm); the
    same poses taught half with postures turned by 0.6 rad about the base average to none (tens of mm)."""
    from selfteach.tasks.task import build_task_of

    task = build_task_of(composed("+experiment=pose6", "task.offgrid_targets=50").task)
    g = torch.Generator().manual_seed(0)
    # ten lessons about each reference pose: its posture moved by up to 0.03 rad a joint, the poses they reach
    centres = task.offgrid.angles.to(torch.float64).repeat_interleave(10, dim=0)
    angles = centres + 0.03 * (2 * torch.rand(centres.shape, generator=g, dtype=torch.float64) - 1)
    points = task.teacher.points_of(angles)
    one = lessons.posture_miss(task, points, angles)
    assert one < 1.0
    other = angles.clone()
    other[::2, 0] += 0.6  # half the lessons of each pose in another posture (the poses stay as they were)
    two = lessons.posture_miss(task, points, other)
    assert two > 20 * max(one, 0.5)
