"""The comparison: baseline configs compose and run, the sweep command is right, the report reads real runs."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from selfteach.analysis import compare, launch, methods, report, runs, tables
from selfteach.cli import CONFIG_DIR, compose_settings
from selfteach.run.experiment import run_experiment

ROOT = Path(__file__).resolve().parents[1]

BASELINES = ["rvm1_random", "rvm1_select_only", "rvm1_igs", "rvm1_passive", "rvm1_plus"]
TINY = [
    "task.input_code.units=4",
    "task.offgrid_targets=20",
    "adaptation.max_iterations=100",
    "stopping.max_steps=2",
    "logging.console=false",
    "logging.checkpoint=false",
    "logging.figures=false",
    "logging.tensorboard=false",
]


def test_every_method_has_a_config():
    shipped = {p.stem for p in (CONFIG_DIR / "experiment").glob("*.yaml")}
    assert methods.comparison_tasks() == ("rvm1", "planar3", "spirals")
    for task in methods.comparison_tasks():
        spec = methods.task_comparison(task)
        assert set(spec.experiments) <= shipped and set(spec.default) <= set(spec.experiments)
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
    learner = compose_settings(["+experiment=rvm1_real"])  # every baseline shares rvm1_real's learner
    s = compose_settings([f"+experiment={name}"])
    assert _differences(learner, s) == changed
    if name == "rvm1_passive":
        assert (s.method, s.development.enabled, s.network.hidden) == ("passive", False, [61])
    elif name != "rvm1_plus":
        assert (s.creation.source, s.selection.strategy) == (
            "pool",
            {"rvm1_random": "random", "rvm1_igs": "igs", "rvm1_select_only": "criticality"}[name.removesuffix("_box")],
        )
        assert s.creation.pool == ("box" if name.endswith("_box") else "reachable")


def test_the_shared_learner_differs_from_rvm1_only_in_its_outputs_inputs_and_adaptation():
    rvm1, real = compose_settings(["+experiment=rvm1"]), compose_settings(["+experiment=rvm1_real"])
    assert _differences(rvm1, real) == [
        "adaptation.max_iterations",
        "adaptation.precision",
        "adaptation.rtol",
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
    s = compose_settings(["+experiment=rvm1_plus"])
    assert s.name == "rvm1_plus" and s.creation.source == "genetic" and s.method == "incremental"
    assert _differences(compose_settings(["+experiment=rvm1"]), s) != ["name"]  # it changes something


@pytest.mark.parametrize("name", BASELINES)
def test_every_baseline_runs_two_selection_steps(tmp_path, name):
    s = compose_settings([f"+experiment={name}", *TINY])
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


def test_first_reached_takes_the_first_step_at_the_level():
    history = [
        {"grid/G": 0.1, "e": 90.0, "search/labelled": 5},
        {"grid/G": 0.6, "e": 40.0, "search/labelled": 9},
        {"grid/G": None, "e": 20.0, "search/labelled": 12},
        {"grid/G": 0.8, "e": 30.0, "search/labelled": 20},
    ]
    assert tables.first_reached(history, "grid/G", 0.6) == 9
    assert tables.first_reached(history, "grid/G", 0.7) == 20
    assert tables.first_reached(history, "grid/G", 0.9) is None
    assert tables.first_reached(history, "e", 25.0, below=True) == 12
    assert tables.first_reached(history, "e", 50.0, below=True, budget="grid/G") == 0.6


def test_sweep_command_runs_every_method_and_seed(tmp_path):
    cmd = launch.sweep_command(tmp_path, ["rvm1", "rvm1_random"], [0, 1, 2], ["stopping.max_seconds=9"], jobs=1)
    assert cmd[1:5] == ["-m", "selfteach", "--multirun", "+experiment=rvm1,rvm1_random"]
    assert "seed=0,1,2" in cmd and f"hydra.sweep.dir={tmp_path}" in cmd
    assert cmd[-1] == "stopping.max_seconds=9"  # the caller's overrides come last and win
    assert cmd.index("logging.figures=false") < cmd.index("stopping.max_seconds=9")  # no per-run figures
    assert not any(c.startswith("hydra/launcher=") for c in cmd)
    if launch.joblib_available():
        parallel = launch.sweep_command(tmp_path, ["rvm1"], [0], jobs=2)
        assert "hydra.launcher.n_jobs=2" in parallel
    with pytest.raises(ValueError, match="seed"):
        launch.sweep_command(tmp_path, ["rvm1"], [])


def _tiny_run(sweep, name, seed):
    s = compose_settings([f"+experiment={name}", f"seed={seed}", *TINY])
    run_dir = sweep / f"{name}_seed{seed}"
    summary = run_experiment(s, run_dir)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(dataclasses.asdict(s)))  # as train.py writes it
    return summary


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    """Two tiny runs of two methods, laid out as a sweep directory."""
    sweep = tmp_path_factory.mktemp("sweep")
    summaries = {"rvm1": _tiny_run(sweep, "rvm1", 0), "rvm1_random": _tiny_run(sweep, "rvm1_random", 0)}
    return sweep, summaries


def test_the_report_builds_its_table_from_two_tiny_runs(tiny_sweep):
    sweep, summaries = tiny_sweep
    comparison = runs.load_comparison(sweep)
    runs.add_coverage(comparison)
    assert list(comparison.runs) == ["rvm1", "rvm1_random"]  # configs/comparison/rvm1.yaml's order
    assert [len(r) for r in comparison.runs.values()] == [1, 1]
    table = tables.method_table(comparison).splitlines()
    assert len(table) == 4
    for line, name in zip(table[2:], ["rvm1", "rvm1_random"]):
        cells = [c.strip() for c in line.strip("|").split("|")]
        s = summaries[name]
        assert cells[0] == f"`{name}`" and cells[1] == "1"
        assert cells[2:5] == [str(s["labelled"]), str(s["train_size"]), str(s["labelled"] - s["train_size"])]
        assert cells[8] == f"{s['grid_G']:.3f}"
        assert cells[-1] == "max_steps 1"
        assert 0 < float(cells[11]) <= 1  # grid covered: within one grid step of D
    path = report.write_report(sweep, figure=True)
    text = path.read_text()
    assert "| `rvm1_random` |" in text and "## Examples labelled to first reach a level" in text
    assert "| `rvm1_random` | random examples from the reachable grid |" in text  # its experiment's own line
    assert (sweep / "comparison.png").read_bytes()[:4] == b"\x89PNG"
    saved = json.loads((sweep / "comparison.json").read_text())
    assert set(saved["labelled_to_reach"]) == {"rvm1", "rvm1_random"}


def test_threshold_table_says_not_reached(tiny_sweep):
    sweep, _ = tiny_sweep
    table = tables.threshold_table(runs.load_comparison(sweep), g_levels=[0.0, 0.999], error_levels=[1e6])
    rows = table.splitlines()[2:]
    # G >= 0 holds at the first step (1 example labelled); G >= 0.999 is out of reach in two steps.
    assert [r.split("|")[2].strip() for r in rows] == ["1", "1"]
    assert all(r.split("|")[3].strip() == "not reached" for r in rows)


def test_compare_script_rebuilds_a_report_from_a_sweep_dir(tiny_sweep):
    sweep, _ = tiny_sweep
    (sweep / "report.md").unlink(missing_ok=True)
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "compare.py"), "--from", str(sweep)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert (sweep / "report.md").is_file() and "rvm1_random" in (sweep / "report.md").read_text()


def test_report_of_an_empty_dir_fails(tmp_path):
    with pytest.raises(FileNotFoundError, match="no finished run"):
        report.write_report(tmp_path)


def test_value_at_reads_the_value_at_a_label_budget():
    history = [
        {"search/labelled": 1, "grid/G": 0.1},
        {"search/labelled": 6, "grid/G": 0.3},
        {"search/labelled": 11, "grid/G": 0.5, "stop_reason": None},
    ]
    assert tables.value_at(history, "grid/G", 6) == 0.3
    assert tables.value_at(history, "grid/G", 10) == 0.3
    assert tables.value_at(history, "grid/G", 0) is None  # before its first record
    assert tables.value_at(history, "grid/G", 12) is None  # it never spent that much
    history[-1]["stop_reason"] = "target_g"  # done early: its last value holds
    assert tables.value_at(history, "grid/G", 50) == 0.5


def test_at_budget_table_reads_each_method_at_equal_labels_and_queries(tmp_path):
    def run(method, seed, records):
        return runs.MethodRun(method, seed, tmp_path, {}, records)

    bred = [
        {"search/labelled": 1, "search/queries": 1, "offgrid/position_error_mm": 300.0},
        {"search/labelled": 11, "search/queries": 14, "offgrid/position_error_mm": 60.0},
        {"search/labelled": 51, "search/queries": 60, "offgrid/position_error_mm": 9.0, "stop_reason": "max_labels"},
    ]
    picked = [
        {"search/labelled": 1, "search/queries": 1, "offgrid/position_error_mm": 200.0},
        {"search/labelled": 11, "search/queries": 11, "offgrid/position_error_mm": 40.0},
        {"search/labelled": 51, "search/queries": 51, "offgrid/position_error_mm": 7.0, "stop_reason": "max_labels"},
    ]
    upfront = [
        {"search/labelled": 934, "search/queries": 1331, "offgrid/position_error_mm": 1.6, "stop_reason": "converged"}
    ]
    comparison = runs.Comparison(
        tmp_path,
        {"bred": [run("bred", 0, bred)], "picked": [run("picked", 0, picked)], "upfront": [run("upfront", 0, upfront)]},
    )
    rows = tables.at_budget_table(comparison, budgets=(11, 51)).splitlines()[2:]
    cells = {r.split("|")[1].strip(): [c.strip() for c in r.strip("|").split("|")[1:]] for r in rows}
    assert cells["`bred`"] == ["60.0", "9.0", "9.0 at 51"]
    assert cells["`picked`"] == ["40.0", "7.0", "7.0 at 51"]
    assert cells["`upfront`"] == ["–", "–", "1.6 at 934"]  # labelled everything first: no label budget
    by_query = tables.at_budget_table(comparison, budgets=(11, 51), budget="search/queries").splitlines()[2:]
    assert [c.strip() for c in by_query[0].strip("|").split("|")][1:3] == ["300.0", "60.0"]  # 14 queries > 11
    rows = tables.at_budget_rows(comparison, (11, 51), "offgrid/position_error_mm", "search/labelled")
    assert rows["bred"] == {"11": [60.0], "51": [9.0]} and rows["upfront"]["51"] == [None]


def test_sweep_commands_run_the_up_front_methods_on_their_own_rules(tmp_path):
    commands = launch.sweep_commands(
        tmp_path, ["rvm1", "rvm1_random", "rvm1_passive", "rvm1_select_only"], [0, 1], ["seed_examples=1"], jobs=1
    )
    assert len(commands) == 3
    first = commands[0]
    assert "+experiment=rvm1,rvm1_random" in first and "stopping.max_labels=251" in first
    assert first[-1] == "seed_examples=1"
    passive, select_only = commands[1], commands[2]
    assert "+experiment=rvm1_passive" in passive and not any("max_labels" in c for c in passive)
    assert "+experiment=rvm1_select_only" in select_only and "stopping.max_steps=51" in select_only
    assert all(f"hydra.sweep.dir={tmp_path}" in c for c in commands)  # one sweep dir, one report
    quick = launch.sweep_commands(tmp_path, ["rvm1", "rvm1_passive"], [0], quick=True, jobs=1)
    assert len(quick) == 2 and "stopping.max_labels=51" in quick[0] and "+experiment=rvm1" in quick[0]
    assert "+experiment=rvm1_passive" in quick[1] and not any("max_labels" in c for c in quick[1])


def test_a_missing_peer_extra_says_how_to_install_it(monkeypatch):
    from selfteach.analysis import peers

    monkeypatch.setitem(sys.modules, "skactiveml", None)  # as if scikit-activeml were not installed
    with pytest.raises(ImportError, match=r"pip install -e '\.\[peers\]'"):
        peers.require_peers()
    with pytest.raises(ImportError, match="peers"):
        compare.main(["--methods", "skactiveml_random", "--sweep-dir", "/nonexistent/never/made"])


def test_without_peers_the_sweep_runs_only_our_methods(tmp_path):
    """--peers is opt-in: the default methods hold no peer, and a peer's name never reaches Hydra."""
    from selfteach.analysis.peers import is_peer

    every = methods.task_comparison("rvm1").experiments
    assert not any(is_peer(m) for m in every)
    assert is_peer("skactiveml_gsi") and is_peer("skactiveml_random_std") and not is_peer("rvm1_igs")
    cmds = launch.sweep_commands(tmp_path, every, [0])
    assert not any("skactiveml" in c for cmd in cmds for c in cmd)


def test_speed_table_gives_t_and_wall_time_to_first_reach_each_error(tmp_path):
    def run(method, seed, records):
        return runs.MethodRun(method, seed, tmp_path, {}, records)

    def history(errors, t_step, wall_step):
        return [
            {"offgrid/position_error_mm": e, "net/weight_updates": t_step * (i + 1), "time/wall": wall_step * (i + 1)}
            for i, e in enumerate(errors)
        ]

    comparison = runs.Comparison(
        tmp_path,
        {
            "fast": [
                run("fast", 0, history([30.0, 8.0, 4.0], 1e6, 1.0)),
                run("fast", 1, history([9.0, 6.0], 3e6, 3.0)),
            ],
            "slow": [run("slow", 0, history([40.0, 20.0, 12.0], 1e7, 10.0))],
            # a GP or a scikit-learn peer: it reaches 5 mm, but counts no weight modifications of ours
            "gp": [run("gp", 0, [{"offgrid/position_error_mm": 3.0, "time/wall": 1.0}])],
            # the peers' and the GP's records hold the key with null (summary.json and metrics.jsonl alike)
            "peer": [
                run("peer", 0, [{"offgrid/position_error_mm": 3.0, "net/weight_updates": None, "time/wall": 1.0}])
            ],
        },
    )
    rows = tables.speed_rows(comparison, (25.0, 5.0))
    assert rows["fast"]["≤ 25 mm"] == ([2e6, 3e6], [2.0, 3.0])  # each seed's first step at or below 25 mm
    assert rows["fast"]["≤ 5 mm"] == ([3e6, None], [3.0, None])
    assert rows["slow"]["≤ 25 mm"] == ([2e7], [20.0]) and rows["slow"]["≤ 5 mm"] == ([None], [None])
    lines = tables.speed_table(comparison, (25.0, 5.0)).splitlines()
    assert lines[2] == "| `fast` | 2.50e+06 (2 s) | 3.00e+06 (3 s) (1/2) |"
    assert lines[3] == "| `slow` | 2.00e+07 (20 s) | not reached |"
    assert lines[4] == "| `gp` | – | – |"
    assert lines[5] == "| `peer` | – | – |"


def test_the_report_leads_with_queries_and_states_the_final_fit(tmp_path):
    history = [
        {"step": 1, "search/labelled": 1, "search/queries": 1, "train/final_fit": 0, "offgrid/position_error_mm": 90.0},
        {
            "step": 2,
            "search/labelled": 11,
            "search/queries": 13,
            "train/final_fit": 3,
            "offgrid/position_error_mm": 9.0,
        },
        {
            "step": 3,
            "search/labelled": 11,
            "search/queries": 13,
            "train/final_fit": 0,
            "offgrid/position_error_mm": 7.0,
            "stop_reason": "max_labels",
        },
    ]
    for i, r in enumerate(history):  # the keys every run's records hold
        r.update({"net/hidden": 1, "grid/G": 0.1 * i, "grid/position_error_mm": r["offgrid/position_error_mm"]})
        r.update({"net/weight_updates": 1e6 * (i + 1), "time/wall": float(i + 1), "train/size": r["search/labelled"]})
    run_dir = tmp_path / "rvm1_reach_seed0"
    run_dir.mkdir()
    (run_dir / "config.yaml").write_text("name: rvm1_reach\nseed: 0\n")
    (run_dir / "summary.json").write_text(json.dumps({"stop_reason": "max_labels"}))
    (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in history))
    text = report.write_report(tmp_path, figure=False, coverage=False).read_text()
    assert text.index("equal numbers of teacher queries") < text.index("equal numbers of examples labelled")
    assert "1 of the runs that a budget stopped" in text and "Convergence speed" in text


def test_missing_runs_are_the_ones_without_a_summary(tmp_path):
    for name in ("rvm1_seed0", "rvm1_seed1", "rvm1_random_seed1"):
        (tmp_path / name).mkdir()
    (tmp_path / "rvm1_seed0" / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed1" / "summary.json").write_text("{}")
    # rvm1_seed1 started but did not finish: it runs again
    assert launch.missing_runs(tmp_path, ["rvm1", "rvm1_random"], [0, 1]) == {"rvm1": [1], "rvm1_random": [0]}


def test_a_resumed_comparison_runs_only_what_is_missing(tmp_path, monkeypatch):
    (tmp_path / "rvm1_seed0").mkdir()
    (tmp_path / "rvm1_seed0" / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed0").mkdir()
    (tmp_path / "rvm1_random_seed0" / "summary.json").write_text("{}")
    ran = []

    class Done:
        returncode = 0

    monkeypatch.setattr(launch.subprocess, "run", lambda cmd, *a, **k: ran.append(list(cmd)) or Done())
    rc = launch.run_sweep(tmp_path, ["rvm1", "rvm1_random", "rvm1_passive"], [], [0, 1], jobs=1, resume=True)
    assert rc == 0
    multiruns = {(c[c.index("--multirun") + 1], c[c.index("--multirun") + 2]) for c in ran}
    # rvm1 and rvm1_random miss seed 1 (one multirun); rvm1_passive misses both, under its own rules
    assert multiruns == {("+experiment=rvm1,rvm1_random", "seed=1"), ("+experiment=rvm1_passive", "seed=0,1")}
    ran.clear()
    launch.run_sweep(tmp_path, ["rvm1"], [], [0, 1], jobs=1)  # without resume: everything again
    assert [c[c.index("--multirun") + 2] for c in ran] == ["seed=0,1"]


def test_progress_says_how_many_runs_finished_and_how_long_is_left():
    assert launch.progress_line(0, 10, 60.0) == "compare: 0/10 runs finished, 1.0 min so far"
    assert launch.progress_line(2, 10, 120.0) == "compare: 2/10 runs finished, 2.0 min so far, about 8.0 min left"
    # resumed with 4 done already: the estimate comes from this session's 2 runs in 2 min
    assert launch.progress_line(6, 10, 120.0, already=4) == (
        "compare: 6/10 runs finished, 2.0 min so far, about 4.0 min left"
    )
    assert launch.progress_line(10, 10, 600.0) == "compare: 10/10 runs finished, 10.0 min so far"


def test_an_unknown_task_has_no_comparison(capsys):
    with pytest.raises(SystemExit):
        compare.main(["task=nothing", "--sweep-dir", "/nonexistent/never/made"])
    assert "no comparison for task 'nothing'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        compare.main(["--resume"])


@pytest.mark.slow
def test_a_spirals_comparison_reports_the_tasks_own_metric(tmp_path):
    """selfteach-compare task=spirals runs the spirals' methods and reports their error rate, not mm."""
    rc = compare.main(["task=spirals", "--quick", "--seeds", "1", "--jobs", "1", "--sweep-dir", str(tmp_path)])
    assert rc == 0
    text = (tmp_path / "report.md").read_text()
    assert "## Off-grid error rate at equal numbers of teacher queries" in text
    assert all(f"| `{m}` |" in text for m in ("spirals", "spirals_plus", "spirals_random"))
    assert "position error (mm) at equal" not in text
    saved = json.loads((tmp_path / "comparison.json").read_text())
    assert saved["objective"] == "offgrid/error_rate" and set(saved["runs"]) == {
        "spirals",
        "spirals_plus",
        "spirals_random",
    }


def test_a_report_of_methods_without_hidden_units_or_weight_counts(tmp_path):
    """A GP's records hold no hidden units and no weight modifications (null in JSON): the report still builds,
    and the tables that need them say 'not reached' instead of failing."""
    history = [
        {
            "step": i + 1,
            "search/labelled": n,
            "search/queries": n,
            "train/size": n,
            "net/hidden": None,
            "net/weight_updates": None,
            "time/wall": float(i),
            "grid/G": g,
            "grid/position_error_mm": e,
            "offgrid/position_error_mm": e,
        }
        for i, (n, g, e) in enumerate([(1, 0.1, 200.0), (11, 0.6, 20.0), (21, 0.9, 4.0)])
    ]
    run_dir = tmp_path / "gp_random_seed0"
    run_dir.mkdir()
    (run_dir / "config.yaml").write_text("name: gp_random\nseed: 0\n")
    (run_dir / "summary.json").write_text(json.dumps({"stop_reason": "max_labels"}))
    (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in history))
    text = report.write_report(tmp_path, figure=False, coverage=False).read_text()
    speed = text[text.index("## Convergence speed") :].split("\n\n")[2]
    assert "| `gp_random` | – | – | – | – | – |" in speed  # no T to report: "–", not "not reached"
    assert tables.first_reached(history, "grid/G", 0.5) == 11.0


def test_progress_counts_only_the_comparisons_own_runs(tmp_path):
    """A sweep directory may hold other runs (an earlier comparison, a copied run): they are not this one's."""
    for name in ("rvm1_seed0", "rvm1_seed1", "other_seed0", "other_seed1", "rvm1_random_seed7"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed0").mkdir()  # started, not finished
    progress = launch._Progress(tmp_path, ["rvm1", "rvm1_random"], [0, 1], already=0)
    assert (progress.total, progress.done()) == (4, 2)
    assert progress.line().startswith("compare: 2/4 runs finished")


def test_an_error_rate_is_reported_to_three_decimals(tmp_path):
    """The spirals' metric is a rate in [0, 1]: one decimal would print every method as 0.4 ± 0.0."""
    history = [
        {"step": 1, "search/labelled": 51, "search/queries": 51, "offgrid/error_rate": 0.4567},
        {
            "step": 2,
            "search/labelled": 101,
            "search/queries": 101,
            "offgrid/error_rate": 0.1234,
            "stop_reason": "max_labels",
        },
    ]
    for i, r in enumerate(history):
        r.update({"net/hidden": 1, "grid/G": 0.5, "net/weight_updates": 1e6 * (i + 1), "time/wall": 1.0 + i})
        r["train/size"] = r["search/labelled"]
    run_dir = tmp_path / "spirals_seed0"
    run_dir.mkdir()
    (run_dir / "config.yaml").write_text("name: spirals\nseed: 0\n")
    summary = {"stop_reason": "max_labels", "objective_key": "offgrid_error_rate", "offgrid_error_rate": 0.1234}
    (run_dir / "summary.json").write_text(json.dumps(summary))
    (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in history))
    text = report.write_report(tmp_path, figure=False, coverage=False).read_text()
    queries = text[text.index("equal numbers of teacher queries") :]
    row = next(line for line in queries.splitlines() if line.startswith("| `spirals`"))
    assert "0.457" in row and "0.123" in row
    final = text[text.index("## Final values") :]
    assert "0.123" in next(line for line in final.splitlines() if line.startswith("| `spirals`"))


NINE = "rvm1,rvm1_plus,rvm1_reach,rvm1_committee,rvm1_random,rvm1_igs,rvm1_select_only,rvm1_passive,rvm1_sgd"
SWEEP = ["hydra.sweep.subdir=${name}_seed${seed}", "logging.console=false", "logging.checkpoint=false"]
SWEEP += ["logging.figures=false"]


def test_the_nine_method_set_runs_under_its_budgets_and_the_up_front_rules():
    """The nine methods of the benchmarked comparison (docs/BENCHMARKS.md), by name: the label budget for seven,
    their own rules for the two that label the whole grid first (configs/comparison/rvm1.yaml)."""
    spec = methods.task_comparison("rvm1")
    names = methods.choose_methods(spec, NINE)
    assert names == NINE.split(",")
    head = ["python", "-m", "selfteach", "--multirun"]
    seeds, where = "seed=0,1,2,3,4", "hydra.sweep.dir=DIR"
    budget = ["stopping.max_labels=251", "stopping.target_g=1.1", "stopping.max_seconds=900", "stopping.final_fit=true"]
    assert launch.sweep_commands("DIR", names, range(5), ["x=1"], jobs=1, python="python") == [
        [*head, "+experiment=rvm1,rvm1_plus,rvm1_reach,rvm1_committee,rvm1_random,rvm1_igs,rvm1_sgd", seeds, where]
        + [*SWEEP, *budget, "x=1"],
        [*head, "+experiment=rvm1_select_only", seeds, where, *SWEEP]
        + ["stopping.max_steps=51", "stopping.target_g=1.1", "stopping.max_seconds=900", "x=1"],
        [*head, "+experiment=rvm1_passive", seeds, where, *SWEEP, "stopping.max_seconds=900", "x=1"],
    ]


def test_the_default_set_is_small_and_every_method_is_one_flag_away():
    spec = methods.task_comparison("rvm1")
    assert methods.choose_methods(spec, None) == list(spec.default)
    assert {"rvm1", "rvm1_reach", "rvm1_random", "rvm1_random_box", "rvm1_reach_k5"} == set(spec.default)
    assert methods.choose_methods(spec, "all") == list(spec.experiments) and len(spec.experiments) == 19
    assert methods.choose_methods(spec, "rvm1_passive,gp_random") == ["rvm1_passive", "gp_random"]
    with pytest.raises(ValueError, match=r"--methods: unknown \['rvm1_ranodm'\]"):
        methods.choose_methods(spec, "rvm1,rvm1_ranodm")
    assert methods.choose_peers(spec, "default") == ["skactiveml_random", "skactiveml_gsi"]
    assert "gp_alc_box" in methods.choose_peers(spec, "all") and len(methods.choose_peers(spec, "all")) == 16
    with pytest.raises(ValueError, match="not peers"):
        methods.choose_peers(spec, "rvm1")
    # the other tasks run all their methods by default, under their own label budgets
    for task, last in (("planar3", 101), ("spirals", 401)):
        spec = methods.task_comparison(task)
        assert spec.default == spec.experiments and spec.budget()[0] == f"stopping.max_labels={last}"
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
        ("rvm1_igs: {family: pool}", "rvm1_igs: {family: baseline}", r"methods.rvm1_igs.family must be one of"),
        ("rvm1_igs: {family: pool}", "rvm1_igz: {family: pool}", "no experiment config configs/experiment/rvm1_igz"),
        ("rvm1_igs: {family: pool}", "rvm1_igs: {family: pool, pol: box}", r"methods.rvm1_igs: unknown keys"),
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
