"""The reference loop's pool on a box that cannot be listed (``task.grid: false``): random samples of the box,
the box's asked when picked and wasted where unreachable, the oracle's all answered; and a GP run on it."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from selfteach.analysis.pool import Pool
from selfteach.cli import compose_settings
from selfteach.tasks.ball import ball_values
from selfteach.tasks.task import build_task_of


@pytest.fixture(scope="module")
def ball():
    return build_task_of(compose_settings(["task=ball5", "task.offgrid_targets=30"]).task, torch.float64)


def test_the_box_pool_asks_a_sample_only_when_it_is_picked_and_counts_the_wasted(ball):
    calls = []
    label = ball.label
    ball.label = lambda positions: calls.append(len(positions)) or label(positions)
    try:
        pool = Pool(ball, True, 2, np.random.RandomState(0), samples=200)
        assert calls == [] and pool.count == pool.queries == 2  # two seed examples, nothing asked
        assert pool.positions.shape == (202, 5) and np.isnan(pool.targets[2:]).all()
        x = pool.positions[2:]
        assert bool(((x >= -1) & (x <= 1)).all()) and float(x.mean(dim=0).abs().max()) < 0.2
        picks = np.arange(2, 62)
        pool.add(picks, 1)
        assert calls == [60]
    finally:
        ball.label = label
    inside = torch.isfinite(ball_values(pool.positions[picks], 1.2)).all(dim=1).numpy()
    assert 0 < inside.sum() < 60  # some of the box is out of the ball
    assert pool.queries == 62 and pool.count == 2 + inside.sum() and pool.wasted.sum() == 60 - inside.sum()
    assert np.isfinite(pool.targets[picks[inside]]).all() and np.isnan(pool.targets[picks[~inside]]).all()
    left, unasked, reason = pool.budget(max_labels=1000, max_queries=70)
    assert (left, reason) == (8, None) and unasked == 202 - pool.wasted.sum() - pool.count


def test_the_oracles_pool_holds_answered_samples_only(ball):
    pool = Pool(ball, False, 1, np.random.RandomState(1), samples=80)
    assert pool.answered.all() and np.isfinite(pool.targets).all() and len(pool.answered) == 81
    pool.add(np.arange(1, 41), 1)
    assert pool.wasted.sum() == 0 and pool.queries == pool.count == 41


def test_a_gp_run_on_random_samples_of_the_box_keeps_its_query_budget(tmp_path):
    pytest.importorskip("sklearn")
    from selfteach.analysis.gp import GPSettings, run_gp
    from selfteach.analysis.peers import peer_task_settings

    task = peer_task_settings(["task=ball5", "task.offgrid_targets=30"])
    assert task.kind == "ball" and task.grid is False and task.output_code.kind == "real"
    summary = run_gp(GPSettings("gp_random_box", max_queries=33, pool_samples=100), task, tmp_path)
    assert summary["queries"] == 33 and summary["unreachable"] > 0
    assert summary["queries"] == summary["labelled"] + summary["unreachable"]
    saved = json.loads((tmp_path / "training_set.json").read_text())
    assert len(saved["train_positions"]) == summary["labelled"]
    assert np.isfinite(np.asarray(saved["train_angles"])).all()
