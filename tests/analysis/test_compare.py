"""The comparison's report (selfteach.analysis.report, tables, runs) from real and fabricated runs, and the
selfteach-compare command that rebuilds it from a sweep directory."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml
from helpers import ROOT, TINY_OVERRIDES

from selfteach.analysis import compare, report, runs, tables
from selfteach.cli import compose_settings
from selfteach.run.experiment import run_experiment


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


def _tiny_run(sweep, name, seed):
    s = compose_settings([f"+experiment={name}", f"seed={seed}", *TINY_OVERRIDES])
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


@pytest.mark.slow
def test_the_report_builds_its_table_from_two_tiny_runs(tiny_sweep):
    sweep, summaries = tiny_sweep
    comparison = runs.load_comparison(sweep)
    runs.add_coverage(comparison)
    assert list(comparison.runs) == ["rvm1", "rvm1_random"]  # configs/comparison/rvm1.yaml's order
    assert [len(r) for r in comparison.runs.values()] == [1, 1]
    table = tables.method_table(comparison).splitlines()
    assert len(table) == 4
    head = [c.strip() for c in table[0].strip("|").split("|")]
    for line, name in zip(table[2:], ["rvm1", "rvm1_random"]):
        cells = dict(zip(head, (c.strip() for c in line.strip("|").split("|"))))
        s = summaries[name]
        assert cells["method"] == f"`{name}`" and cells["runs"] == "1"
        assert [cells["labelled"], cells["trained on"], cells["labelled, never trained on"]] == [
            str(s["labelled"]),
            str(s["train_size"]),
            str(s["labelled"] - s["train_size"]),
        ]
        assert cells["G (grid)"] == f"{s['grid_G']:.3f}"
        # the arm's metrics (IKTask.metric_names): the angle error too, in degrees
        assert cells["angle error (°), off grid"] == f"{s['offgrid_angle_error_deg']:.2f}"
        assert cells["position error (mm), off grid"] == f"{s['offgrid_position_error_mm']:.1f}"
        assert cells["stopped by"] == "max_steps 1"
        assert 0 < float(cells["grid covered"]) <= 1  # grid covered: within one grid step of D
    path = report.write_report(sweep, figure=True)
    text = path.read_text()
    assert "| `rvm1_random` |" in text and "## Examples labelled to first reach a level" in text
    assert "| `rvm1_random` | random examples from the reachable grid |" in text  # its experiment's own line
    assert (sweep / "comparison.png").read_bytes()[:4] == b"\x89PNG"
    assert (sweep / "error_seconds.png").read_bytes()[:4] == b"\x89PNG" and "error_seconds.png" in text
    saved = json.loads((sweep / "comparison.json").read_text())
    assert set(saved["labelled_to_reach"]) == {"rvm1", "rvm1_random"}


@pytest.mark.slow
def test_threshold_table_says_not_reached(tiny_sweep):
    sweep, _ = tiny_sweep
    table = tables.threshold_table(runs.load_comparison(sweep), g_levels=[0.0, 0.999], error_levels=[1e6])
    rows = table.splitlines()[2:]
    # G >= 0 holds at the first step (1 example labelled); G >= 0.999 is out of reach in two steps.
    assert [r.split("|")[2].strip() for r in rows] == ["1", "1"]
    assert all(r.split("|")[3].strip() == "not reached" for r in rows)


@pytest.mark.slow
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


def test_a_missing_peer_extra_says_how_to_install_it(monkeypatch):
    from selfteach.analysis import peers

    monkeypatch.setitem(sys.modules, "skactiveml", None)  # as if scikit-activeml were not installed
    with pytest.raises(ImportError, match=r"pip install -e '\.\[peers\]'"):
        peers.require_peers()
    with pytest.raises(ImportError, match="peers"):
        compare.main(["--methods", "skactiveml_random", "--sweep-dir", "/nonexistent/never/made"])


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


def test_first_covered_by_hand():
    grid = np.array([[0, 0, 0], [1, 1, 1], [3, 0, 0], [5, 5, 5]])
    train = np.array([[0, 0, 0], [2, 0, 0]])
    # (0,0,0) and (1,1,1) are within one step of the seed (generation 0); (3,0,0) of the second
    # example (generation 4); (5,5,5) never.
    np.testing.assert_array_equal(runs.first_covered(grid, train, np.array([0, 4])), [0, 0, 4, np.inf])


def test_help_lists_every_task_that_has_a_comparison(capsys):
    """--help names the tasks of configs/comparison/ as it finds them (pose6 and pose6_position among them)."""
    with pytest.raises(SystemExit):
        compare.main(["--help"])
    line = next(x for x in capsys.readouterr().out.splitlines() if "task=spirals" in x)
    listed = line[line.index("(") + 1 : line.index(")")].split(", ")
    assert sorted(listed) == sorted(p.stem for p in (ROOT / "configs" / "comparison").glob("*.yaml"))
    assert {"pose6", "pose6_position"} <= set(listed)


def test_a_pose_report_shows_the_tasks_metrics_and_no_g(tmp_path):
    """A pose task's report takes its columns from PoseTask.metric_names: the orientation errors in degrees;
    it has no grid, so no G column, no G levels and no G table (its G would read 0.000)."""
    history = [
        {"step": i + 1, "search/labelled": n, "search/queries": n, "train/size": n, "net/hidden": 2, "grid/G": 0.0}
        | {"net/weight_updates": 1e6 * (i + 1), "time/wall": 1.0 + i, "offgrid/position_error_mm": e}
        | {"grid/position_error_mm": e, "offgrid/orientation_error_deg": d}
        for i, (n, e, d) in enumerate([(51, 40.0, 3.0), (101, 9.0, 0.4321)])
    ]
    history[-1]["stop_reason"] = "max_queries"
    summary = {"stop_reason": "max_queries", "objective_key": "offgrid_position_error_mm", "grid_G": 0.0}
    summary |= {"offgrid_position_error_mm": 9.0, "offgrid_orientation_error_deg": 0.4321}
    summary |= {"offgrid_orientation_error_median_deg": 0.25, "offgrid_angle_error_deg": 1.5}
    for seed in (0, 1):
        run_dir = tmp_path / f"pose6_seed{seed}"
        run_dir.mkdir()
        config = {"name": "pose6", "seed": seed, "task": {"kind": "pose", "grid": False, "name": "pose6"}}
        (run_dir / "config.yaml").write_text(yaml.safe_dump(config))
        (run_dir / "summary.json").write_text(json.dumps(summary))
        (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in history))
    text = report.write_report(tmp_path, figure=False, coverage=False).read_text()
    final = text[text.index("## Final values") :].split("\n\n")[1].splitlines()
    head = [c.strip() for c in final[0].strip("|").split("|")]
    cells = dict(zip(head, (c.strip() for c in final[2].strip("|").split("|"))))
    assert cells["orientation error (°), off grid"] == "0.43 ± 0.00"
    assert cells["orientation error median (°), off grid"] == "0.25 ± 0.00"
    assert cells["position error median (mm), off grid"] == "–"  # a metric of the task the summary lacks
    assert not any("G" in h for h in head) and "grid covered" not in head
    assert "G (grid) at equal" not in text and "G ≥" not in text
    # and at equal queries, as the comparison file asks (configs/comparison/pose6.yaml: metrics)
    at = text[text.index("## Off-grid orientation error (°) at equal numbers of teacher queries") :]
    assert next(x for x in at.splitlines() if x.startswith("| `pose6`")).startswith(
        "| `pose6` | 3.00 ± 0.00 | 0.43 ± 0.00 |"
    )
