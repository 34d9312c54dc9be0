"""The benchmark (selfteach.analysis.bench and scripts/bench.py, its command): every figure it reports and its sweep."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
from helpers import ROOT

from selfteach.analysis import bench
from selfteach.cli import compose_settings
from selfteach.learner import PHASES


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


@pytest.mark.slow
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


@pytest.mark.slow
def test_the_bench_imports_without_its_extra_and_says_how_to_install_it(monkeypatch):
    code = "import sys; sys.modules['deap'] = None; import selfteach.analysis.bench"  # None: an ImportError
    subprocess.run([sys.executable, "-c", code], check=True)
    monkeypatch.setitem(sys.modules, "deap", None)
    with pytest.raises(ImportError, match=r"pip install -e '\.\[bench\]'"):
        bench.require_deap()


def test_the_rows_are_data_read_by_one_function(tmp_path, monkeypatch):
    """measure runs the rows of BENCH_ROWS (what each needs first, the task only where one asks), table prints
    LINES in order: a row added to the data is measured and printed with no other change."""
    assert bench.ROWS == tuple(row.name for row in bench.BENCH_ROWS)
    assert set(bench.ROWS) <= {key for key, _ in bench.LINES} and len(bench.LINES) == len(bench.ROWS) + 1  # scaling
    assert [r.name for r in bench.chosen_rows(False, ["per_pattern"])] == ["gemm", "adaptation", "per_pattern"]
    assert "random" not in [r.name for r in bench.chosen_rows(True)]  # the full table's only
    assert "random" in [r.name for r in bench.chosen_rows(False)] and bench.RANDOM_PAIR.ours == "rvm1_random"
    with pytest.raises(ValueError, match=r"unknown bench rows \['gemmm'\]"):
        bench.chosen_rows(True, ["gemmm"])
    seen = []
    toy = bench.Row("toy", lambda b: seen.append(b.results["first"]) or {"toy": {"n": len(seen)}}, needs=("first",))
    first = bench.Row("first", lambda b: {"first": 7})
    monkeypatch.setattr(bench, "BENCH_ROWS", (first, toy))
    monkeypatch.setattr(bench, "ROWS", ("first", "toy"))
    monkeypatch.setattr(bench, "LINES", (("toy", lambda t: [f"| toy | {t['n']} | - | - |"]),))
    r = bench.measure(True, tmp_path, None, rows=["toy"])
    assert seen == [7] and r["toy"] == {"n": 1} and "first" in r
    assert bench.table(r).splitlines()[-1] == "| toy | 1 | - | - |"
