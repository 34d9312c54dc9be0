"""A pool on a box that cannot be listed (``task.grid: false``): random samples of the box, drawn from the run's
generator (``creation.pool_samples`` at a time), each asked when picked and wasted where unreachable; the
oracle's samples asked as drawn, free. On the five-coordinate ball task (``task=ball5``), a few seconds."""

from __future__ import annotations

import math

import pytest
import torch

from selfteach.build import build_learner, build_task
from selfteach.cli import compose_settings
from selfteach.tasks.ball import ball_values

BALL = ["task=ball5", "task.offgrid_targets=40", "logging.console=false", "logging.tensorboard=false"]
POOL = ["creation.source=pool", "selection.strategy=random", "stopping.target_g=1.1", "adaptation.max_iterations=50"]


def _learner(pool: str, *more: str, task=None):
    s = compose_settings([*BALL, *POOL, f"creation.pool={pool}", *more])
    return build_learner(s, task)


@pytest.fixture(scope="module")
def task():
    return build_task(compose_settings(BALL))


def test_the_box_pool_is_unasked_random_samples_of_the_box_not_the_reference_set(task):
    learner = _learner("box", "creation.pool_samples=300", task=task)
    pool = learner.candidates
    assert len(pool) == 300 and learner.counts.queries == 1  # the seed example only: nothing asked yet
    assert bool(torch.isnan(pool.targets).all()) and bool(torch.isnan(pool.values).all())
    inside = (pool.positions >= task.low.to(pool.positions.dtype)) & (
        pool.positions <= task.high.to(pool.positions.dtype)
    )
    assert bool(inside.all())
    # uniform in the box: each coordinate's mean near the box's centre (0), its spread that of U(-1, 1)
    x = pool.positions.to(torch.float64)
    assert float(x.mean(dim=0).abs().max()) < 0.15 and float((x.std(dim=0) - 1 / math.sqrt(3)).abs().max()) < 0.1
    assert not bool((torch.cdist(x, task.offgrid.positions.double()).min(dim=1).values < 1e-9).any())
    # part of the box is outside the ball, so part of the pool would be wasted
    outside = ~torch.isfinite(ball_values(x, 1.2)).all(dim=1)
    assert 0.1 < float(outside.double().mean()) < 0.95
    # the run's generator draws it: the same seed, the same pool; another seed, another
    again = _learner("box", "creation.pool_samples=300", task=task)
    other = _learner("box", "creation.pool_samples=300", "seed=1", task=task)
    assert torch.equal(pool.positions, again.candidates.positions)
    assert not torch.equal(pool.positions, other.candidates.positions)


@pytest.mark.parametrize("budget", [23, 37])  # neither a multiple of λ = 5 nor of the 10 samples drawn at a time
def test_each_box_pick_is_a_query_and_an_unreachable_one_is_wasted_and_counted(task, budget):
    learner = _learner("box", "creation.pool_samples=10", f"stopping.max_queries={budget}", task=task)
    records = []
    learner.run(records.append)
    c = learner.counts
    assert learner.stop_reason == "max_queries" and c.queries == budget  # spent, never exceeded
    assert max(r["search/queries"] for r in records) <= budget
    assert c.unreachable > 0 and c.queries == c.labelled + c.unreachable
    assert learner.rejected.shape[0] == c.unreachable  # every wasted pick is remembered
    assert len(learner.training_set) == c.labelled and bool(torch.isfinite(learner.training_set.targets).all())
    inside = torch.isfinite(ball_values(learner.training_set.positions.double(), 1.2)).all(dim=1)
    assert bool(inside.all())  # D holds only answered points
    last = records[-1]
    assert last["search/unreachable"] == c.unreachable
    assert last["search/wasted_share"] == pytest.approx(c.unreachable / c.queries)
    # the pool was topped up as it ran out: more were drawn than one draw of 10
    assert len(learner.candidates) + c.queries - 1 > 10


def test_the_oracles_pool_holds_only_answered_samples_and_wastes_no_query(task):
    learner = _learner("reachable", "creation.pool_samples=40", "stopping.max_queries=31", task=task)
    assert bool(torch.isfinite(learner.candidates.targets).all()) and learner.counts.queries == 1
    learner.run()
    c = learner.counts
    assert c.unreachable == 0 and c.queries == c.labelled == 31 and learner.stop_reason == "max_queries"
    assert learner.rejected.shape[0] == 0


def test_a_box_pool_run_resumed_halfway_is_bit_identical(task):
    """A run stopped after 3 steps and resumed for 3 more gives the records, sets and counts of one run of 6: the
    pool's unasked samples and the generator that tops it up travel in the learner's state."""
    steps = ("creation.pool_samples=12", "stopping.max_queries=1000")
    straight = _learner("box", *steps, "stopping.max_steps=6", task=task)
    straight.run()
    first = _learner("box", *steps, "stopping.max_steps=3", task=task)
    first.run()
    second = _learner("box", *steps, "stopping.max_steps=6", task=task)
    second.load_state_dict(first.state_dict())
    assert second.resume()
    second.run()
    skip = ("time/", "wall")
    for ra, rb in zip(straight.history, second.history, strict=True):
        keys = [k for k in ra if not k.startswith(skip)]
        assert all(ra[k] == rb[k] or (ra[k] != ra[k] and rb[k] != rb[k]) for k in keys), ra["step"]
    for name in ("positions", "inputs", "targets"):
        assert torch.equal(getattr(straight.training_set, name), getattr(second.training_set, name)), name
        # the unasked candidates' targets are NaN: equal where both are
        torch.testing.assert_close(
            getattr(straight.candidates, name), getattr(second.candidates, name), rtol=0, atol=0, equal_nan=True
        )
    assert straight.counts == second.counts and straight.counts.unreachable > 0
