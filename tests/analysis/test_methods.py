"""The comparison's methods (selfteach.analysis.methods): each is an experiment config that changes only what it
tests, and runs; configs/comparison/<task>.yaml names each task's methods, budgets and default set; every method
is drawn in a style of its own."""

from __future__ import annotations

import dataclasses
import json

import pytest
from helpers import TINY_OVERRIDES, composed, slow_except

from selfteach.analysis import methods
from selfteach.cli import CONFIG_DIR, compose_settings
from selfteach.run.experiment import run_experiment

BASELINES = ["rvm1_random", "rvm1_select_only", "rvm1_igs", "rvm1_passive", "rvm1_plus"]


def test_every_method_has_a_config():
    shipped = {p.stem for p in (CONFIG_DIR / "experiment").glob("*.yaml")}
    assert {"rvm1", "planar3", "spirals", "pose6", "pose6_position", "rvm1_lessons"} <= set(methods.comparison_tasks())
    assert methods.comparison_tasks()[0] == "rvm1"
    for task in methods.comparison_tasks():
        spec = methods.task_comparison(task)
        assert {m.config for m in spec.methods.values()} <= shipped and set(spec.default) <= set(spec.experiments)
    assert set(BASELINES) <= set(methods.task_comparison("rvm1").experiments)


def _differences(a, b, prefix=""):
    """Dotted keys where two settings dataclasses differ."""
    out = []
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if dataclasses.is_dataclass(x):
            out += _differences(x, y, f"{prefix}{f.name}.")
        elif x != y:
            out.append(f"{prefix}{f.name}")
    return sorted(out)


@pytest.mark.parametrize(
    "name, changed",
    [
        ("rvm1_random", ["creation.source", "name", "selection.strategy"]),
        ("rvm1_igs", ["creation.source", "name", "selection.strategy"]),
        ("rvm1_random_box", ["creation.pool", "creation.source", "name", "selection.strategy"]),
        ("rvm1_igs_box", ["creation.pool", "creation.source", "name", "selection.strategy"]),
        ("rvm1_select_only", ["creation.source", "name", "stopping.max_queries"]),
        ("rvm1_plus", ["creation.brood", "name"]),
        (
            "rvm1_passive",
            [
                "adaptation.atol",
                "adaptation.max_iterations",
                "adaptation.rtol",
                "development.enabled",
                "method",
                "name",
                "network.hidden",
                "stopping.max_queries",
                "stopping.max_steps",
            ],
        ),
    ],
)
def test_a_baseline_changes_only_what_it_tests(name, changed):
    learner = composed("+experiment=rvm1_real")  # every baseline shares rvm1_real's learner
    s = composed(f"+experiment={name}")
    assert _differences(learner, s) == changed
    if name == "rvm1_passive":
        assert (s.method, s.development.enabled, s.network.hidden) == ("passive", False, [61])
    elif name != "rvm1_plus":
        assert (s.creation.source, s.selection.strategy) == (
            "pool",
            {"rvm1_random": "random", "rvm1_igs": "igs", "rvm1_select_only": "criticality"}[name.removesuffix("_box")],
        )
        assert s.creation.pool == ("box" if name.endswith("_box") else "reachable")


@pytest.mark.parametrize("task", ["pose6", "pose6_position"])
def test_the_pose_methods_change_only_what_they_test(task):
    """Each pose method is its task's self-teaching run with one thing changed: the pool (random samples of the
    box, or the oracle's reachable ones, picked at random), the ensemble, the committee, or (pose6) growth in
    depth; the comparison's quick budget and its reach reference fit its methods."""
    base = composed(f"+experiment={task}")
    pool = ["creation.pool", "creation.source", "name", "selection.strategy"]
    changes = {
        f"{task}_random_box": pool,
        f"{task}_random": ["creation.source", "name", "selection.strategy"],  # pool: reachable, the default
        f"{task}_k5": ["name", "network.members"],
        f"{task}_committee": ["creation.committee.size", "name"],
    }
    if task == "pose6":
        depth = ["development.deepen_at", "development.max_layers", "name", "network.max_hidden"]
        changes |= {"pose6_deep": depth, "pose6_deep_wide": sorted([*depth, "development.new_layer"])}
    for name, changed in changes.items():
        s = composed(f"+experiment={name}")
        assert _differences(base, s) == changed, name
        assert s.task.grid is False
    spec = methods.task_comparison(task)
    # pose6's small-budget study: the oracle's picks under one change of the learner each (rows of overrides)
    study = {"pose6_random_k5": ["network.members=5"], "pose6_random_decay": ["adaptation.weight_decay=0.001"]}
    study["pose6_random_deep"] = ["development.max_layers=2", "development.deepen_at=20", "development.new_layer=20"]
    study["pose6_random_deep"].append("network.max_hidden=100")
    if task == "pose6_position":  # its row that grows in depth, as pose6_deep_wide
        study = {"pose6_position_deep": ["network.max_hidden=100", "development.max_layers=2"]}
        study["pose6_position_deep"] += ["development.deepen_at=50", "development.new_layer=20"]
    assert set(spec.experiments) == {task, *changes, *study} and spec.reach == f"{task}_random_box"
    for name, overrides in study.items():
        base_experiment = "pose6_random" if task == "pose6" else task
        assert spec.methods[name].experiment == base_experiment and list(spec.methods[name].overrides) == overrides
    assert spec.methods[f"{task}_random_box"].pool == "box" and spec.peers == ("gp_random_box", "gp_random")
    assert not any(o.startswith("task.input_code") for o in spec.quick)  # the real input code keeps its unit


def test_the_shared_learner_differs_from_rvm1_only_in_its_outputs_inputs_and_adaptation():
    rvm1, real = composed("+experiment=rvm1"), composed("+experiment=rvm1_real")
    assert _differences(rvm1, real) == [
        "adaptation.max_iterations",
        "adaptation.precision",
        "adaptation.rtol",
        "adaptation.step_iterations",
        "adaptation.stop_at_precision",
        "adaptation.weight_decay",
        "name",
        "network.hidden",
        "network.input_scaling",  # what the net reads and emits (METHOD.md §9)
        "network.inputs",
        "network.target_scaling",
        "stopping.target_g",
        "task.output_code.kind",
        "task.output_code.levels",
        "task.output_code.units",
    ]
    assert rvm1.adaptation.optimizer == real.adaptation.optimizer == "lbfgs"
    # a group chosen on the command line wins over the experiment's choice
    assert compose_settings(["+experiment=rvm1_random", "adaptation=sgd"]).adaptation.optimizer == "sgd"


def test_plus_extends_rvm1():
    s = composed("+experiment=rvm1_plus")
    assert s.name == "rvm1_plus" and s.creation.source == "genetic" and s.method == "incremental"
    assert _differences(composed("+experiment=rvm1"), s) != ["name"]  # it changes something


@pytest.mark.parametrize("name", slow_except(BASELINES, "rvm1_random"))
def test_every_baseline_runs_two_selection_steps(tmp_path, name):
    s = compose_settings([f"+experiment={name}", *TINY_OVERRIDES])
    summary = run_experiment(s, tmp_path)
    assert summary["steps"] == 2 and summary["stop_reason"] == "max_steps"
    history = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert [r["step"] for r in history] == [1, 2]
    reachable = summary["grid_reachable"]
    if name == "rvm1_passive":  # the whole reachable grid, from the start, on a fixed net
        assert summary["train_size"] == summary["labelled"] == reachable
        assert summary["hidden"] == 61
        assert history[1]["net/weight_updates"] > history[0]["net/weight_updates"] > 0
    else:
        assert summary["train_size"] == 1 + s.selection.lam  # the last step stops before it selects
    if name == "rvm1_select_only":  # criticality needs every candidate's label
        assert summary["labelled"] == reachable and summary["queries"] == summary["grid_points"]
    if name in ("rvm1_random", "rvm1_igs"):  # only the picked ones are labelled
        assert summary["labelled"] == summary["queries"] == summary["train_size"]


def test_the_default_set_is_small_and_every_method_is_one_flag_away():
    spec = methods.task_comparison("rvm1")
    assert methods.choose_methods(spec, None) == list(spec.default)
    assert {"rvm1", "rvm1_reach", "rvm1_random", "rvm1_random_box", "rvm1_reach_k5"} == set(spec.default)
    assert methods.choose_methods(spec, "all") == list(spec.experiments) and len(spec.experiments) == 23
    assert methods.choose_methods(spec, "rvm1_passive,gp_random") == ["rvm1_passive", "gp_random"]
    with pytest.raises(ValueError, match=r"--methods: unknown \['rvm1_ranodm'\]"):
        methods.choose_methods(spec, "rvm1,rvm1_ranodm")
    assert methods.choose_peers(spec, "default") == ["skactiveml_random", "skactiveml_gsi"]
    assert "gp_alc_box" in methods.choose_peers(spec, "all") and len(methods.choose_peers(spec, "all")) == 16
    with pytest.raises(ValueError, match="not peers"):
        methods.choose_peers(spec, "rvm1")
    # the other tasks run all their methods by default but the row that grows in depth, under their own budgets
    for task, last, deep in (("planar3", 101, "planar3_reach_deep"), ("spirals", 401, "spirals_plus_deep")):
        spec = methods.task_comparison(task)
        assert spec.experiments == (*spec.default, deep) and spec.budget()[0] == f"stopping.max_labels={last}"
        assert not spec.peers and not spec.up_front


def test_every_experiment_says_what_it_is_in_its_own_file():
    for path in sorted((CONFIG_DIR / "experiment").glob("*.yaml")):
        text = methods.description(path.stem)
        assert text and f"# description: {text}\n" in path.read_text(), path.name
    assert methods.description("skactiveml_gsi_std_box").startswith("scikit-activeml GreedySamplingTarget")
    assert methods.description("not_a_method") == ""


@pytest.fixture
def comparison_copy(tmp_path, monkeypatch):
    """A copy of configs/ whose comparison files a test may break; the readers' caches emptied around it."""
    import shutil

    copy = tmp_path / "configs"
    shutil.copytree(CONFIG_DIR, copy)
    monkeypatch.setattr(methods, "config_dir", lambda: copy)
    methods.task_comparison.cache_clear()
    yield copy / "comparison"
    methods.task_comparison.cache_clear()


@pytest.mark.parametrize(
    "old, new, match",
    [
        ("label_budgets:", "label_budget:", "unknown keys \\['label_budget'\\]"),
        ("rvm1_igs: {family: pool,", "rvm1_igs: {family: baseline,", r"methods.rvm1_igs.family must be one of"),
        ("rvm1_igs: {family: pool,", "rvm1_igz: {family: pool,", "no experiment config configs/experiment/rvm1_igz"),
        ("rvm1_igs: {family: pool,", "rvm1_igs: {family: pool, pol: box,", r"methods.rvm1_igs: unknown keys"),
        ("rvm1_igs: {family: pool, seconds: 40}", "rvm1_igs: {family: pool, seconds: 0}", r"igs.seconds must be a pos"),
        ("rvm1_igs: {family: pool, seconds: 40}", "rvm1_igs: {family: pool, seconds: 1 min}", r"igs.seconds must be a"),
        ("default: [rvm1,", "default: [rvm1_igz,", r"default names \['rvm1_igz'\]"),
        ("peers: [skactiveml_random,", "peers: [skactiveml_rand,", r"peers names \['skactiveml_rand'\]"),
        ("speed_levels: [25.0,", "speed_levels: [fast,", "speed_levels must be a non-empty list of numbers"),
    ],
)
def test_a_mistake_in_a_comparison_file_names_its_key(comparison_copy, old, new, match):
    path = comparison_copy / "rvm1.yaml"
    assert old in path.read_text()
    path.write_text(path.read_text().replace(old, new, 1))
    with pytest.raises(ValueError, match=match):
        methods.task_comparison("rvm1")


def test_every_method_of_every_comparison_is_drawn_in_a_style_of_its_own():
    """A colour per family, a line style per learner, a marker for the box pool; no two methods alike."""
    from selfteach.figures import method_styles

    names = [*methods.method_order(), *methods.choose_peers(methods.task_comparison("rvm1"), "all")]
    styles = method_styles({m: methods.method_kind(m) for m in names})
    looks = {(tuple(s["color"]), s["linestyle"], s["marker"]) for s in styles.values()}
    assert len(looks) == len(names)
    blue, orange = styles["rvm1"]["color"], styles["rvm1_random"]["color"]
    assert blue[2] > blue[0] and orange[0] > orange[2]  # self-teaching blue, pool baselines orange
    assert styles["rvm1_sgd"]["linestyle"] != styles["rvm1"]["linestyle"]
    assert styles["rvm1_reach_k5"]["linestyle"] == "--" and styles["rvm1_random_box"]["marker"] == "x"
    assert styles["rvm1_plus"]["color"] != styles["rvm1_reach"]["color"]
