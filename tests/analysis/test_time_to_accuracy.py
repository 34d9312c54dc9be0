"""The benchmark's time-to-accuracy row (selfteach.analysis.bench): the seconds and labels a run needed to
first reach an off-grid error, read from fabricated records whose answer is known."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from selfteach.analysis import bench

KEY = bench.OFFGRID_KEY


def history(rows: list[tuple[float, int, float]]) -> list[dict]:
    """Records of (time/wall, search/labelled, off-grid error) as a run writes them, steps counted from 1."""
    return [
        {"step": i + 1, "time/wall": t, "search/labelled": n, KEY: e, "grid/G": 0.5} for i, (t, n, e) in enumerate(rows)
    ]


# ours: 5 labels a step, errors falling with a bump at 1.2 mm; step 3 not evaluated (NaN)
OURS = history([(2.0, 1, 40.0), (4.0, 6, 9.0), (6.0, 11, math.nan), (8.5, 16, 1.5), (9.0, 21, 1.2), (12.0, 26, 0.7)])


def test_time_to_error_is_the_first_record_at_or_below_the_level():
    assert bench.time_to_error(OURS, 1.5) == (8.5, 16)  # equal to the level counts as reached
    assert bench.time_to_error(OURS, 1.3) == (9.0, 21)
    assert bench.time_to_error(OURS, 1.0) == (12.0, 26)
    assert bench.time_to_error(OURS, 50.0) == (2.0, 1)
    assert bench.time_to_error(OURS, 0.5) is None  # never reached
    assert bench.time_to_error([], 1.0) is None


def test_time_to_error_passes_over_records_without_the_metric():
    nan_first = history([(1.0, 1, math.nan), (3.0, 6, 0.2)])
    assert bench.time_to_error(nan_first, 1.0) == (3.0, 6)
    missing = [{"time/wall": 1.0, "search/labelled": 1}, *history([(3.0, 6, 0.2)])]
    assert bench.time_to_error(missing, 1.0) == (3.0, 6)


def test_time_to_error_refuses_a_record_without_its_wall_time():
    broken = [{"step": 1, "search/labelled": 5, KEY: 0.5}]
    with pytest.raises(ValueError, match="time/wall"):
        bench.time_to_error(broken, 1.0)


def test_time_to_labels_is_the_first_evaluated_record_with_that_many_labels():
    assert bench.time_to_labels(OURS, 11) == (8.5, 16, 1.5)  # 11 labels: not evaluated, the next is
    assert bench.time_to_labels(OURS, 26) == (12.0, 26, 0.7)
    assert bench.time_to_labels(OURS, 27) is None


# the peer: batches of 10 to 31 labels, its own best error (1.1 mm) before its final one (1.3 mm)
PEER = history([(0.5, 1, 60.0), (1.0, 11, 5.0), (2.0, 21, 1.1), (4.0, 31, 1.3)])


def test_accuracy_pair_against_the_references_error_at_its_label_budget():
    row = bench.accuracy_pair(OURS, PEER, level=None, labels=31)
    assert row["level"] == 1.3  # the peer's error at 31 labels, not its best
    assert (row["reference_s"], row["reference_labels"]) == (4.0, 31)  # its time to 31 labels
    assert (row["ours_s"], row["ours_labels"]) == (9.0, 21)  # ours first at 1.2 <= 1.3
    assert row["ratio"] == pytest.approx(9.0 / 4.0)
    assert (row["ours_final"], row["ours_final_labels"], row["ours_total_s"]) == (0.7, 26, 12.0)


def test_accuracy_pair_at_a_fixed_level_and_when_ours_never_gets_there():
    row = bench.accuracy_pair(OURS, PEER, level=5.0)
    assert (row["ours_s"], row["ours_labels"], row["reference_s"], row["reference_labels"]) == (8.5, 16, 1.0, 11)
    assert row["ratio"] == pytest.approx(8.5)
    never = bench.accuracy_pair(OURS, PEER, level=0.5)
    assert never["ours_s"] is None and never["reference_s"] is None and never["ratio"] is None
    with pytest.raises(ValueError, match="never labelled 100"):
        bench.accuracy_pair(OURS, PEER, level=None, labels=100)


def test_the_row_runs_ours_then_its_reference_under_the_comparisons_budget(monkeypatch, tmp_path):
    launched = []
    runs = {"rvm1_random": OURS, "skactiveml_random_std": PEER}

    def fake_launch(cmd, run_dir: Path):
        launched.append(cmd)
        return 1.0, {}, runs[run_dir.name.split("_", 1)[1].removesuffix("_seed0")]  # <pair>_<method>_seed0

    monkeypatch.setattr(bench, "launch", fake_launch)
    pair = bench.AccuracyPair("rvm1_random", "skactiveml_random_std", labels=31)
    (row,) = bench.time_to_accuracy(tmp_path, pairs=[pair])
    ours_cmd, peer_cmd = launched
    assert "+experiment=rvm1_random" in ours_cmd and "stopping.max_labels=251" in ours_cmd
    assert "stopping.target_g=1.1" in ours_cmd  # no stop on G: the comparison's runs
    assert peer_cmd[peer_cmd.index("--method") + 1] == "skactiveml_random_std"
    assert (row["ours_s"], row["reference_s"], row["level"], row["level_from_reference"]) == (9.0, 4.0, 1.3, True)
    assert [r["time/wall"] for r in row["curves"]["rvm1_random"]] == [r["time/wall"] for r in OURS]
    line = bench.time_to_accuracy_lines([row])[0]
    assert line.startswith("| rvm1_random to skactiveml_random_std's error at 31 labels, 1.30 mm off-grid, seed 0 |")
    assert "| 9.0 s (21 labels) | skactiveml_random_std to 31 labels: 4.0 s | 2.25x the time |" in line
    assert line in bench.table({"machine": "m", "time_to_accuracy": [row]}).splitlines()
    fig = bench.time_to_accuracy_figure([row])
    assert len(fig.axes) == 1


def test_a_level_not_reached_reads_as_such_in_the_table():
    row = {
        "ours_method": "rvm1_random_k5",
        "reference_method": "gp_random",
        "seed": 0,
        "labels": 251,
        "level_from_reference": False,
        **bench.accuracy_pair(OURS, PEER, level=1.0),
    }
    (line,) = bench.time_to_accuracy_lines([row])
    assert line == ("| rvm1_random_k5 to 1 mm off-grid, seed 0 | 12.0 s (26 labels) | gp_random: not reached | - |")


def test_measure_runs_only_the_rows_asked_for(tmp_path):
    with pytest.raises(ValueError, match="unknown bench rows \\['nope'\\]; the rows are gemm"):
        bench.measure(True, tmp_path, None, rows=["nope"])
    with pytest.raises(ValueError, match="end_to_end row needs"):
        bench.measure(True, tmp_path, None, rows=["end_to_end"])
    r = bench.measure(True, tmp_path, None, rows=["teacher"])
    assert set(r) == {"quick", "machine", "command", "teacher"}
    assert "| teacher, 100 targets in one batch |" in bench.table(r)


# ours with full fits every 10 labels (adaptation.full_fit_every): the capped steps between them are flagged 0 and
# not evaluated, but a capped record that did hold an error must not be read as a result either
FULL = [
    {**r, "train/full_fit": f}
    for r, f in zip(
        history([(1.0, 1, 30.0), (2.0, 6, 0.9), (4.0, 11, 1.4), (4.5, 16, 0.8), (7.0, 21, 0.6)]), (0, 0, 1, 0, 1)
    )
]


def test_time_to_error_reads_only_full_fits_when_the_records_flag_them():
    assert bench.time_to_error(FULL, 1.5) == (4.0, 11)  # the capped step 2 at 0.9 mm is passed over
    assert bench.time_to_error(FULL, 1.0) == (7.0, 21)  # and so is the capped step 4 at 0.8
    assert bench.time_to_error(FULL, 50.0) == (4.0, 11)
    assert bench.time_to_labels(FULL, 12) == (7.0, 21, 0.6)  # 16 labels: capped, the next full fit is read
    row = bench.accuracy_pair(FULL, PEER, level=1.0)
    assert (row["ours_s"], row["ours_labels"], row["ours_final"]) == (7.0, 21, 0.6)
    capped_last = [
        *FULL,
        {**FULL[-1], "step": 6, "time/wall": 8.0, "search/labelled": 26, KEY: 0.1, "train/full_fit": 0},
    ]
    assert bench.accuracy_pair(capped_last, PEER, level=1.0)["ours_final"] == 0.6  # the last full fit's error


def test_a_pairs_overrides_follow_the_comparisons_budget_and_name_its_row(monkeypatch, tmp_path):
    launched = []

    def fake_launch(cmd, run_dir: Path):
        launched.append(cmd)
        return 1.0, {}, FULL if "+experiment=rvm1_random" in cmd else PEER

    monkeypatch.setattr(bench, "launch", fake_launch)
    pair = bench.AccuracyPair("rvm1_random", "skactiveml_random_std", level=1.0, overrides=bench.FULL_FITS)
    (row,) = bench.time_to_accuracy(tmp_path, pairs=[pair])
    ours_cmd = launched[0]
    budget = ours_cmd.index("adaptation.step_iterations=null")  # the comparison's: every phase to convergence
    assert all(ours_cmd.index(o) > budget for o in bench.FULL_FITS)  # ours come after it, so they hold
    assert row["ours_method"] == " ".join(("rvm1_random", *bench.FULL_FITS))
    assert (row["ours_s"], row["ours_labels"]) == (7.0, 21)
    assert [r["step"] for r in row["curves"][row["ours_method"]]] == [3, 5]  # the figure draws the full fits only
