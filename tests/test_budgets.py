"""Hard budgets, the box pool and the final fit (METHOD.md §10): what a run is allowed to spend, it never exceeds."""

from __future__ import annotations

import math

import pytest
import torch
from helpers import tiny

from selfteach.build import build_learner
from selfteach.config.errors import ConfigError
from selfteach.config.settings import SelectionSettings, StoppingSettings
from selfteach.learner import Budget
from selfteach.search.creation import CreationCounts
from selfteach.search.selection import Selection

# (creation.source, selection.strategy, extra changes): every way the loop asks the teacher.
METHODS = {
    "genetic": ("genetic", "criticality", {}),
    "genetic_immigrants": ("genetic", "criticality", {"creation__immigrants": 6, "creation__brood": 20}),
    "pool_random": ("pool", "random", {}),
    "pool_igs": ("pool", "igs", {}),
    "box_random": ("pool", "random", {"creation__pool": "box"}),
    "box_igs": ("pool", "igs", {"creation__pool": "box"}),
}


def _run(method: str, steps: int = 40, **changes):
    source, strategy, extra = METHODS[method]
    s = tiny(steps, creation__source=source, selection__strategy=strategy, **{**extra, **changes})
    s.adaptation.optimizer, s.adaptation.learning_rate = "adam", 0.05
    s.development.enabled = False
    s.stopping.target_g = 1.1
    learner = build_learner(s)
    records = []
    learner.run(records.append)
    return learner, records


@pytest.mark.parametrize("method", sorted(METHODS))
@pytest.mark.parametrize("budget", [7, 13])  # neither a multiple of λ = 5 nor of 20 offspring
def test_a_label_budget_is_never_exceeded(method, budget):
    learner, records = _run(method, stopping__max_labels=budget)
    labelled = [r["search/labelled"] for r in records]
    assert max(labelled) <= budget, labelled
    assert learner.counts.labelled == budget  # and it is spent: the last round asked for what was left
    assert learner.stop_reason == "max_labels"
    assert records[-1]["search/budget_left"] == 0


@pytest.mark.parametrize("method", sorted(METHODS))
def test_a_query_budget_is_never_exceeded(method):
    learner, records = _run(method, stopping__max_queries=12)
    assert max(r["search/queries"] for r in records) <= 12
    assert learner.counts.queries == 12 and learner.stop_reason == "max_queries"


def test_the_last_creation_round_asks_only_what_is_left_and_says_so():
    learner, records = _run("genetic", stopping__max_labels=13)
    # 1 seed example, then rounds of 20 offspring would overshoot: the cut round is recorded.
    assert records[-1]["search/budget_limited"] >= 1
    assert all(r["search/budget_limited"] == 0 for r in records if r["search/labelled"] == 1)


def test_the_box_pool_charges_unreachable_picks_as_queries():
    learner, _ = _run("box_random", stopping__max_labels=40)
    c = learner.counts
    grid = learner.task.space
    assert grid.num_points > grid.num_reachable  # the tiny box has unreachable targets
    assert c.unreachable > 0 and c.queries == c.labelled + c.unreachable
    assert learner.rejected.shape[0] == c.unreachable  # every wasted pick is remembered
    assert torch.isfinite(learner.training_set.targets).all() and len(learner.training_set) == c.labelled
    oracle, _ = _run("pool_random", stopping__max_labels=40)
    assert oracle.counts.unreachable == 0 and oracle.counts.queries == 40  # the reachable pool wastes nothing


def test_the_box_pool_holds_the_whole_grid():
    s = tiny(1, creation__source="pool", selection__strategy="random", creation__pool="box")
    learner = build_learner(s)
    assert len(learner.candidates) + len(learner.training_set) == learner.task.space.num_points
    unanswered = ~torch.isfinite(learner.candidates.targets).all(dim=1)
    assert int(unanswered.sum()) == learner.task.space.num_points - learner.task.space.num_reachable


@pytest.mark.parametrize(
    "changes, key",
    [
        ({"method": "passive", "stopping__max_labels": 50}, "stopping.max_labels=50"),
        (
            {"creation__source": "pool", "selection__strategy": "criticality", "stopping__max_queries": 60},
            "stopping.max_queries=60",
        ),
    ],
)
def test_methods_that_label_the_grid_up_front_refuse_a_smaller_budget(changes, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.") + ".*up front"):
        build_learner(tiny(2, **changes))


def test_the_final_fit_trains_on_every_labelled_example():
    # 17 labels on this grid: the budget stops the run with one labelled candidate never trained on.
    plain, plain_records = _run("genetic", stopping__max_labels=17)
    fitted, records = _run("genetic", stopping__max_labels=17, stopping__final_fit=True)
    assert len(plain.candidates) > 0  # without it, labels paid for are left in C
    assert len(fitted.candidates) == 0 and len(fitted.training_set) == fitted.counts.labelled == 17
    assert len(records) == len(plain_records) + 1  # one more step, at the same labels
    assert records[-2]["train/final_fit"] == len(plain.candidates) and records[-2]["stop_reason"] is None
    assert records[-1]["search/labelled"] == records[-2]["search/labelled"] == 17
    assert records[-1]["stop_reason"] == "max_labels" and records[-1]["train/size"] == 17
    # up to that step the two runs are the same run
    assert [r["grid/G"] for r in records[:-2]] == [r["grid/G"] for r in plain_records[:-1]]


def test_no_final_fit_for_a_pool():
    learner, records = _run("pool_random", stopping__max_labels=13, stopping__final_fit=True)
    assert all(r["train/final_fit"] == 0 for r in records) and not learner.final_fitted


def test_selection_takes_a_count():
    g = torch.Generator().manual_seed(0)
    sel = Selection(SelectionSettings(5, "random"))
    x = torch.rand(30, 4, dtype=torch.float64)
    net = torch.nn.Linear(4, 2).double()
    assert len(sel.choose(net, x, x[:, :2], x[:3], x[:3, :2], g, count=2)) == 2
    assert len(sel.choose(net, x, x[:, :2], x[:3], x[:3, :2], g)) == 5
    assert not math.isnan(float(sel.choose(net, x, x[:, :2], x[:3], x[:3, :2], g, count=1)[0]))


def test_the_budget_says_what_is_left_and_why_a_run_stops():
    budget = Budget(StoppingSettings(target_g=0.9, max_queries=10, max_labels=8, max_steps=5, max_seconds=60.0))
    counts = CreationCounts(queries=7, labelled=6)
    assert budget.left(counts) == 2 and budget.spent(counts) is None  # the labels are nearer their end
    assert budget.stop_reason(math.nan, counts, 4, 1.0) is None  # an unevaluated step never meets target_g
    assert budget.stop_reason(0.95, counts, 5, 60.0) == "target_g"  # the first rule that holds
    assert budget.stop_reason(0.5, counts, 5, 60.0) == "max_steps"
    assert budget.stop_reason(0.5, counts, 4, 60.0) == "max_seconds"
    assert budget.empty_reason(counts) == "exhausted"  # nothing new to select with budget left
    counts.labelled = 8
    assert budget.left(counts) == 0 and budget.spent(counts) == budget.empty_reason(counts) == "max_labels"
    counts.queries = 10
    assert budget.stop_reason(0.5, counts, 5, 60.0) == "max_queries"
    assert budget.may_resume("max_queries") and not budget.may_resume("exhausted")
    assert not budget.final_fit_after("max_labels")  # stopping.final_fit is off
    assert Budget(StoppingSettings(final_fit=True)).final_fit_after("max_labels")
    assert not Budget(StoppingSettings(final_fit=True)).final_fit_after("target_g")


def test_seed_examples_over_a_budget_are_refused_as_such():
    with pytest.raises(ConfigError, match="stopping.max_labels=2 is below the 3 labels the seed examples cost"):
        build_learner(tiny(2, seed_examples=3, stopping__max_labels=2))
