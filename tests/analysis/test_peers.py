"""Our iGS against the published one: scikit-activeml's GreedySamplingTarget(method="GSi").

Optional: ``pip install -e '.[peers]'``; skipped where scikit-activeml is absent.
"""

from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from helpers import TINY_TASK

from selfteach.search.selection import greedy_sampling

skactiveml = pytest.importorskip("skactiveml")
from skactiveml.pool import GreedySamplingTarget  # noqa: E402
from skactiveml.regressor import SklearnRegressor  # noqa: E402
from sklearn.linear_model import LinearRegression  # noqa: E402  (scikit-activeml brings scikit-learn)


@pytest.mark.parametrize("seed,labelled,pool,batch", [(0, 3, 40, 5), (1, 7, 60, 10), (2, 20, 100, 8)])
def test_our_igs_picks_what_scikit_activemls_gsi_picks(seed, labelled, pool, batch):
    rng = np.random.default_rng(seed)
    X = rng.random((labelled + pool, 3))
    y_true = np.sin(3 * X[:, 0]) + X[:, 1] * X[:, 2] + 0.1 * rng.standard_normal(len(X))
    y = np.full(len(X), np.nan)
    y[:labelled] = y_true[:labelled]
    reg = SklearnRegressor(LinearRegression()).fit(X, y)  # the fixed state: one fitted regressor
    theirs = GreedySamplingTarget(method="GSi").query(X, y, reg, fit_reg=False, batch_size=batch)
    cand = torch.from_numpy(X[labelled:])
    ours = greedy_sampling(
        cand,
        torch.from_numpy(reg.predict(X[labelled:])).unsqueeze(1),
        torch.from_numpy(X[:labelled]),
        torch.from_numpy(y[:labelled]).unsqueeze(1),
        batch,
    )
    assert (ours.numpy() + labelled).tolist() == theirs.tolist()


# --------------------------------------------------------------- the peers in the compare harness


def test_the_peer_task_is_the_shared_learners_task():
    from selfteach.analysis.peers import peer_task_settings
    from selfteach.cli import compose_settings

    assert peer_task_settings() == compose_settings(["+experiment=rvm1_real"]).task
    assert peer_task_settings(TINY_TASK) == compose_settings(["+experiment=rvm1_real", *TINY_TASK]).task


@pytest.fixture(scope="module")
def peer_sweep(tmp_path_factory):
    """Two tiny peer runs (random and GSi, 31 labels on the 5 x 5 x 5 grid), laid out as a sweep directory."""
    from selfteach.analysis.peers import peer_settings, peer_task_settings, run_peer

    sweep = tmp_path_factory.mktemp("peers")
    task = peer_task_settings(TINY_TASK)
    summaries = {
        m: run_peer(peer_settings(m, 0, max_labels=31), task, sweep / f"{m}_seed0")
        for m in ("skactiveml_random", "skactiveml_gsi_std")
    }
    return sweep, summaries


def test_a_peer_writes_rows_the_label_budget_table_reads(peer_sweep):
    from selfteach.analysis import runs, tables

    sweep, summaries = peer_sweep
    comparison = runs.load_comparison(sweep)
    assert list(comparison.runs) == ["skactiveml_gsi_std", "skactiveml_random"]
    for method, method_runs in comparison.runs.items():
        history = method_runs[0].history
        assert [r["search/labelled"] for r in history] == [1, 11, 21, 31]  # one example, then batches of 10
        assert all(r["search/queries"] == r["train/size"] == r["search/labelled"] for r in history)
        assert summaries[method]["labelled"] == 31 and summaries[method]["stop_reason"] == "max_labels"
    table = tables.at_budget_table(comparison, budgets=(11, 31)).splitlines()
    assert len(table) == 4
    for line in table[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[1] != "–" and cells[2] != "–"  # both budgets have a value
        assert float(cells[2]) == pytest.approx(summaries[cells[0].strip("`")]["offgrid_position_error_mm"], abs=0.05)


def test_a_peer_learns_below_an_untrained_bound(peer_sweep):
    """After 31 labels the off-grid error is well below that of the regressor fitted to the one seed example."""
    from selfteach.analysis import runs

    sweep, _ = peer_sweep
    for method, method_runs in runs.load_comparison(sweep).runs.items():
        history = method_runs[0].history
        untrained = history[0]["offgrid/position_error_mm"]  # one example: about the mean pose
        assert untrained > 100.0
        assert history[-1]["offgrid/position_error_mm"] < 0.5 * untrained, method


def test_the_peers_are_scored_like_our_methods(peer_sweep):
    """The same grid, off-grid targets, metrics and forward kinematics as selfteach.tasks.metrics.evaluate on
    our runs: a regressor that predicts the teacher's own angles scores G = 1 and 0 mm on both sets, one that
    predicts the middle of every joint range does not, and the keys are the learner's."""
    import dataclasses

    from selfteach.analysis.loop import Predictor, box_inputs, score
    from selfteach.analysis.peers import peer_task_settings
    from selfteach.tasks.metrics import metric_names
    from selfteach.tasks.task import IKTask

    task = IKTask.from_settings(peer_task_settings(TINY_TASK), dtype=torch.float64)
    grid, off = task.space.examples, task.offgrid
    grid_x, off_x = box_inputs(task, grid.positions), box_inputs(task, off.positions)
    table = {}
    for x, y in zip(np.concatenate([grid_x, off_x]), np.concatenate([grid.targets.numpy(), off.targets.numpy()])):
        table[tuple(np.round(x, 9))] = y

    class Oracle:
        def predict(self, X):
            return np.stack([table[tuple(np.round(x, 9))] for x in X])

    class Middle:
        def predict(self, X):
            return np.full((len(X), 4), 0.5)

    def _scores(model, task, grid, grid_x, off, off_x):
        return score(model, task, [("grid/", grid, grid_x), ("offgrid/", off, off_x)])

    scores = _scores(Oracle(), task, grid, grid_x, off, off_x)
    assert set(scores) == {f"{where}/{k}" for where in ("grid", "offgrid") for k in metric_names(task)}
    for where in ("grid", "offgrid"):
        assert scores[f"{where}/G"] == 1.0
        assert scores[f"{where}/position_error_mm"] < 1.5  # the teacher's own tolerance is 1 mm
        assert scores[f"{where}/angle_error_deg"] < 1e-6
    middle = _scores(Middle(), task, grid, grid_x, off, off_x)
    assert middle["grid/position_error_mm"] > 100 and middle["offgrid/position_error_mm"] > 100
    assert middle["grid/G"] < 0.2
    assert dataclasses.asdict(peer_task_settings(TINY_TASK))["offgrid_targets"] == 20 == len(off)
    assert isinstance(Predictor(Oracle())(torch.from_numpy(grid_x[:2])), torch.Tensor)


def test_compare_sends_peers_to_the_peer_runner(tmp_path):
    from selfteach.analysis import launch

    cmds = launch.peer_commands(
        tmp_path,
        ["skactiveml_random", "skactiveml_gsi_std"],
        [0, 1],
        ["stopping.max_labels=31", "task.offgrid_targets=20"],
    )
    assert len(cmds) == 4
    assert cmds[0][1:7] == ["-m", "selfteach.analysis.peers", "--method", "skactiveml_random", "--seed", "0"]
    assert cmds[-1][cmds[-1].index("--out") + 1] == str(tmp_path / "skactiveml_gsi_std_seed1")
    assert cmds[0][-2:] == ["stopping.max_labels=31", "task.offgrid_targets=20"]
    with pytest.raises(ValueError, match="not peers"):
        launch.peer_commands(tmp_path, ["rvm1_random"], [0])


def test_a_peer_name_says_its_scaling_and_its_pool():
    from selfteach.analysis.peers import is_peer, peer_name, peer_settings

    s = peer_settings("skactiveml_gsi_std_box", 3)
    assert (s.method, s.scaling, s.pool, s.seed) == ("skactiveml_gsi", "standard", "box", 3)
    assert peer_settings("skactiveml_random").pool == "reachable"
    assert peer_name(s) == "skactiveml_gsi_std_box" and is_peer("skactiveml_random_box")
    assert not is_peer("skactiveml_random_box_std")  # the suffixes come in one order


def test_a_box_pool_peer_pays_for_unreachable_picks_and_keeps_its_budgets(tmp_path):
    """From the box's whole grid an unreachable pick costs a query and brings no label; neither budget is
    exceeded, and only answered picks enter the training set."""
    import json

    from selfteach.analysis.peers import peer_settings, peer_task_settings, run_peer

    task = peer_task_settings(TINY_TASK)
    summary = run_peer(peer_settings("skactiveml_random_std_box", 0, max_labels=31, max_queries=33), task, tmp_path)
    history = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert max(r["search/queries"] for r in history) <= 33 and max(r["search/labelled"] for r in history) <= 31
    assert summary["unreachable"] > 0 and summary["queries"] == summary["labelled"] + summary["unreachable"]
    assert summary["stop_reason"] in ("max_labels", "max_queries") and summary["method"].endswith("_box")
    trained = json.loads((tmp_path / "training_set.json").read_text())
    assert len(trained["train_positions"]) == summary["labelled"]
    assert np.isfinite(np.array(trained["train_angles"])).all()


def test_the_reference_loop_fits_scores_records_and_keeps_its_budgets(tmp_path):
    """The loop that runs every reference, given a plain one (the mean of the labelled angles; the first open
    rows of the box's grid): it hands over the seed example, fits, scores and records every step, asks for
    no more than the budgets have left, and writes a run the report reads."""
    import json

    from selfteach.analysis.loop import run_reference
    from selfteach.analysis.peers import peer_task_settings
    from selfteach.tasks.task import IKTask

    class Mean:
        def __init__(self, y):
            self.y = y

        def predict(self, X):
            return np.tile(self.y, (len(X), 1))

    class FirstRows:
        name, box, centred = "first_rows", True, False
        settings = type("S", (), {"seed": 0, "seed_examples": 1, "batch": 10, "max_labels": 21, "max_queries": 25})

        def __init__(self):
            self.calls = []

        def begin(self, rng):
            self.calls.append("begin")

        def fit(self, X, Y):
            self.calls.append(len(X))
            return Mean(Y.mean(axis=0)), {"net/hidden": 0, "fit/rows": len(X)}

        def pick(self, model, X, Y, pool, batch):
            return np.flatnonzero(~pool.labelled & ~pool.wasted)[:batch]

        def summary(self, model):
            return {"hidden_sizes": [], "epochs": 0, "first": True}

    task = IKTask.from_settings(peer_task_settings(TINY_TASK), dtype=torch.float64)
    reference = FirstRows()
    summary = run_reference(reference, task, tmp_path, {"name": "first_rows", "seed": 0})
    history = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert reference.calls[0] == "begin" and reference.calls[1:] == [r["train/size"] for r in history]
    assert all(r["fit/rows"] == r["search/labelled"] for r in history)  # the fit's own fields, in its record
    assert history[0]["search/labelled"] == 1 and history[-1]["stop_reason"] in ("max_labels", "max_queries")
    assert max(r["search/queries"] for r in history) <= 25 and max(r["search/labelled"] for r in history) <= 21
    assert all(r["search/unreachable"] == r["search/queries"] - r["search/labelled"] for r in history)
    assert history[-1]["offgrid/position_error_mm"] > 10  # the mean pose is scored, not the teacher's answer
    assert summary["first"] and summary["method"] == "first_rows" and summary["unreachable"] > 0
    assert yaml.safe_load((tmp_path / "config.yaml").read_text()) == {"name": "first_rows", "seed": 0}


def test_a_peer_writes_its_run_files_atomically(tmp_path, monkeypatch):
    """The peers' run files go through write_atomically: when the rename fails, no half-written file is left."""
    pytest.importorskip("skactiveml")
    import selfteach.run.files as files
    from selfteach.analysis.peers import peer_settings, peer_task_settings, run_peer

    written = []
    real = files.write_atomically
    monkeypatch.setattr(
        files, "write_atomically", lambda path, data: written.append(Path(path).name) or real(path, data)
    )
    run_peer(peer_settings("skactiveml_random", max_labels=11), peer_task_settings(TINY_TASK), tmp_path / "run")
    assert written == ["config.yaml", "metrics.jsonl", "training_set.json", "summary.json"]
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == sorted(written)
