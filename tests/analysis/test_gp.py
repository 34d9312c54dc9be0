"""The Gaussian process beside the nets (selfteach/analysis/gp.py): a row of the comparison's tables.

Optional: ``pip install -e '.[peers]'``; skipped where scikit-learn is absent.
"""

import numpy as np
import pytest
import torch
from helpers import TINY_TASK

pytest.importorskip("sklearn")
pytest.importorskip("skactiveml")


@pytest.fixture(scope="module")
def gp_sweep(tmp_path_factory):
    """One tiny gp_random run (31 labels on the 5 x 5 x 5 grid) through the peer runner's command line."""
    from selfteach.analysis import peers

    sweep = tmp_path_factory.mktemp("gp")
    assert peers.main(["--method", "gp_random", "--seed", "0", "--out", str(sweep / "gp_random_seed0"),
                       "stopping.max_labels=31", *TINY_TASK]) == 0  # fmt: skip
    return sweep


def test_the_gp_row_appears_in_the_label_budget_table(gp_sweep):
    import json

    from selfteach.analysis import methods, runs, tables

    comparison = runs.load_comparison(gp_sweep)
    assert list(comparison.runs) == ["gp_random"]
    history = comparison.runs["gp_random"][0].history
    assert [r["search/labelled"] for r in history] == [1, 11, 21, 31]  # one example, then batches of 10
    summary = json.loads((gp_sweep / "gp_random_seed0" / "summary.json").read_text())
    table = tables.at_budget_table(comparison, budgets=(11, 31)).splitlines()
    row = [c.strip() for c in table[2].strip("|").split("|")]
    assert row[0].strip("`") == "gp_random"
    assert float(row[2]) == pytest.approx(summary["offgrid_position_error_mm"], abs=0.05)
    assert methods.description("gp_random").startswith("random picks")


def test_the_gp_learns_below_an_untrained_bound(gp_sweep):
    from selfteach.analysis import runs

    history = runs.load_comparison(gp_sweep).runs["gp_random"][0].history
    untrained = history[0]["offgrid/position_error_mm"]  # one example: the mean pose
    assert untrained > 100.0
    assert history[-1]["offgrid/position_error_mm"] < 0.2 * untrained


def test_the_gp_reads_the_nets_centred_coordinates_and_its_kernel_is_ard():
    from selfteach.analysis.gp import GPSettings, make_gp
    from selfteach.analysis.loop import box_inputs
    from selfteach.analysis.peers import peer_task_settings
    from selfteach.nets.scaling import Scaling
    from selfteach.tasks.task import IKTask

    task = IKTask.from_settings(peer_task_settings(TINY_TASK), dtype=torch.float64)
    grid = task.space.examples
    x = box_inputs(task, grid.positions, centred=True)
    nets = Scaling.of_code(task.input_code, "coordinates", "centred").features(grid.inputs)
    assert np.allclose(x, nets.numpy(), atol=1e-6)  # the same up to the float32 box of the code
    assert x.min() == pytest.approx(-1.0, abs=1e-6) and x.max() == pytest.approx(1.0, abs=1e-6)
    gp = make_gp(GPSettings(), 3).fit(x, grid.targets.numpy())
    assert len(gp.kernel_.k1.k2.length_scale) == 3  # one length scale per coordinate


def test_compare_sends_the_gp_to_the_peer_runner(tmp_path):
    from selfteach.analysis import launch

    cmds = launch.peer_commands(tmp_path, ["gp_random"], [0, 1], ["stopping.max_labels=31"])
    assert [c[c.index("--method") + 1] for c in cmds] == ["gp_random", "gp_random"]


def test_gp_alc_from_the_box_keeps_its_budgets_and_pays_for_unreachable_picks(tmp_path):
    """gp_alc_box: ALC picks from the box's whole grid; an unreachable pick costs a query and brings
    no label, neither budget is exceeded, and only answered picks enter the training set."""
    import json

    from selfteach.analysis.gp import gp_settings, run_gp
    from selfteach.analysis.peers import peer_task_settings

    summary = run_gp(
        gp_settings("gp_alc_box", 0, max_labels=31, max_queries=33), peer_task_settings(TINY_TASK), tmp_path
    )
    history = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert max(r["search/queries"] for r in history) <= 33 and max(r["search/labelled"] for r in history) <= 31
    assert summary["unreachable"] > 0 and summary["queries"] == summary["labelled"] + summary["unreachable"]
    trained = json.loads((tmp_path / "training_set.json").read_text())
    assert len(trained["train_positions"]) == summary["labelled"] and np.isfinite(trained["train_angles"]).all()
    with pytest.raises(ValueError, match="gp_random"):
        gp_settings("gp_nothing")


def test_gp_alc_picks_what_alc_scores_highest(tmp_path, monkeypatch):
    """The batch gp_alc asks is alc_batch's under the fitted kernel, not random picks."""
    from selfteach.analysis import alc, gp
    from selfteach.analysis.peers import peer_task_settings

    asked = []
    real = alc.alc_batch
    monkeypatch.setattr(alc, "alc_batch", lambda *a: asked.append(real(*a)) or asked[-1])
    summary = gp.run_gp(gp.gp_settings("gp_alc", 0, max_labels=21), peer_task_settings(TINY_TASK), tmp_path)
    assert summary["labelled"] == 21 and len(asked) == 2 and all(len(b) == 10 for b in asked)
