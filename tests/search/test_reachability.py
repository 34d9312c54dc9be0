"""Reachability-aware creation (METHOD.md §5.8, selfteach.search.reachability): a child in a region found
unreachable is skipped unasked, never one among reachable examples, and creation is never starved."""

import pytest
import torch

from selfteach.build import build_learner
from selfteach.cli import compose_settings
from selfteach.config.settings import ReachabilitySettings
from selfteach.search.reachability import Reachability

LOW, HIGH = torch.zeros(3), torch.ones(3)


class _FlagsEverything(Reachability):
    def risk(self, positions, reachable, unreachable, low, high):
        return torch.ones(positions.shape[0], dtype=torch.float64)


def _grid(lo, hi, n=4):
    t = torch.linspace(0, 1, n, dtype=torch.float64)
    pts = torch.cartesian_prod(t, t, t)
    return torch.tensor(lo, dtype=torch.float64) + pts * (
        torch.tensor(hi, dtype=torch.float64) - torch.tensor(lo, dtype=torch.float64)
    )


@pytest.mark.parametrize("method", ["knn", "logistic", "shadow"])
def test_the_reachability_filter_skips_children_in_a_region_that_was_all_unreachable(method):
    reachable = _grid([0.0, 0.0, 0.0], [0.45, 1.0, 1.0])  # x < 0.5 reachable, x > 0.5 not
    unreachable = _grid([0.55, 0.0, 0.0], [1.0, 1.0, 1.0])
    children = torch.tensor([[0.8, 0.5, 0.5], [0.9, 0.1, 0.9], [0.7, 0.9, 0.2]], dtype=torch.float64)
    skip = Reachability(ReachabilitySettings(method=method)).probably_unreachable(
        children, reachable, unreachable, LOW, HIGH
    )
    assert skip.all()


RULES = {
    "knn": {},
    "logistic": {"method": "logistic"},
    "shadow": {"method": "shadow"},
    "knn_margin": {"margin": 2.0},
    "knn_trust": {"trust": 0.3},
    "shadow_margin_trust": {"method": "shadow", "margin": 2.0, "trust": 0.3},
    "logistic_quartic_calibrated": {"method": "logistic", "degree": 4, "balanced": False},
    "logistic_margin_trust": {"method": "logistic", "margin": 2.0, "trust": 0.3},
}


@pytest.mark.parametrize("rule", RULES)
def test_the_reachability_filter_never_drops_a_child_among_reachable_examples(rule):
    reachable = _grid([0.0, 0.0, 0.0], [0.45, 1.0, 1.0], n=6)
    unreachable = _grid([0.55, 0.0, 0.0], [1.0, 1.0, 1.0], n=6)
    children = torch.tensor([[0.2, 0.5, 0.5], [0.1, 0.1, 0.9], [0.3, 0.9, 0.2]], dtype=torch.float64)
    # Their neighbourhoods hold only reachable examples: the 3 nearest labelled ones, and every labelled
    # one within twice the distance of the nearest (what margin 2 looks at).
    d_reach, d_rej = torch.cdist(children, reachable), torch.cdist(children, unreachable)
    assert (d_reach.topk(3, dim=1, largest=False).values.max(dim=1).values < d_rej.min(dim=1).values).all()
    assert (2.0 * d_reach.min(dim=1).values < d_rej.min(dim=1).values).all()
    skip = Reachability(ReachabilitySettings(**RULES[rule])).probably_unreachable(
        children, reachable, unreachable, LOW, HIGH
    )
    assert not skip.any()
    # With nothing rejected yet nothing is skipped.
    assert (
        not Reachability(ReachabilitySettings(**RULES[rule]))
        .probably_unreachable(children, reachable, unreachable[:0], LOW, HIGH)
        .any()
    )


def test_the_margin_and_trust_rules_flag_what_the_knn_rule_asks():
    reachable = torch.tensor([[0.1, 0.5, 0.5]], dtype=torch.float64)
    rejected = torch.tensor([[0.6, 0.5, 0.5]], dtype=torch.float64)
    children = torch.tensor(
        [
            [0.3, 0.5, 0.5],  # 0.2 from the reachable, 0.3 from the rejected
            [0.15, 0.5, 0.5],  # 0.05 and 0.45: clearly on the reachable side
            [0.1, 0.5, 0.95],
        ],
        dtype=torch.float64,
    )  # 0.45 and 0.67: far from both
    near = dict(k=1, radius=0.01)  # no neighbour near enough for the knn part
    assert (
        not Reachability(ReachabilitySettings(**near))
        .probably_unreachable(children, reachable, rejected, LOW, HIGH)
        .any()
    )
    assert Reachability(ReachabilitySettings(margin=2.0, **near)).probably_unreachable(
        children, reachable, rejected, LOW, HIGH
    ).tolist() == [
        True,
        False,
        True,
    ]
    assert Reachability(ReachabilitySettings(trust=0.3, **near)).probably_unreachable(
        children, reachable, rejected, LOW, HIGH
    ).tolist() == [
        False,
        False,
        True,
    ]


def test_the_shadow_rule_skips_what_lies_behind_a_rejected_target_and_nothing_in_front():
    reachable = torch.tensor(
        [[0.4, 0.5, 0.5], [0.6, 0.5, 0.5], [0.5, 0.4, 0.5], [0.5, 0.6, 0.5]], dtype=torch.float64
    )  # centroid (0.5, 0.5, 0.5)
    rejected = torch.tensor([[0.8, 0.5, 0.5]], dtype=torch.float64)
    children = torch.tensor(
        [
            [0.95, 0.5, 0.5],  # straight behind it: skipped
            [0.95, 0.55, 0.5],  # 6° off the ray, farther out: skipped (shadow_angle 20°)
            [0.7, 0.5, 0.5],  # in front of it: asked
            [0.95, 0.95, 0.5],  # 45° off the ray: asked
            [0.1, 0.5, 0.5],
        ],
        dtype=torch.float64,
    )  # the other side: asked
    rule = Reachability(ReachabilitySettings(method="shadow", radius=0.05))  # no neighbour near enough for the knn part
    assert rule.probably_unreachable(children, reachable, rejected, LOW, HIGH).tolist() == [
        True,
        True,
        False,
        False,
        False,
    ]
    assert (
        not Reachability(ReachabilitySettings(method="knn", radius=0.05))
        .probably_unreachable(children, reachable, rejected, LOW, HIGH)
        .any()
    )


def test_the_rule_never_starves_creation_when_it_flags_every_child():
    rule = Reachability(ReachabilitySettings(threshold=0.3))
    risk = torch.tensor([0.9, 0.5, 1.0, 0.4, 0.8], dtype=torch.float64)  # every one above the threshold
    skip = rule.keep_at_least(risk, 2)
    assert skip.tolist() == [True, False, True, False, True]  # the two least risky are asked after all
    assert rule.keep_at_least(torch.tensor([0.1, 0.9]), 1).tolist() == [False, True]  # enough kept: as flagged
    assert not rule.keep_at_least(risk, 10).any()  # asked for more than there are: all of them


@pytest.mark.parametrize("batch", [0, 5])
def test_a_round_asks_its_offspring_even_when_the_rule_flags_every_child(batch):
    s = compose_settings(["+experiment=rvm1_reach", "task.offgrid_targets=10"])
    learner = build_learner(s)
    creation = learner.creation
    creation.reachability = _FlagsEverything(ReachabilitySettings(batch=batch))
    calls = []
    label = learner.task.label
    learner.task.label = lambda positions: calls.append(len(positions)) or label(positions)
    rejected = learner.task.encode_positions(torch.tensor([[0.36, 0.24, 0.36]], dtype=learner.task.dtype))
    known = torch.cat([learner.training_set.inputs, rejected])
    counts = creation.round(
        learner.training_set,
        torch.ones(1),
        known,
        learner.generator,
        reachable=learner.training_set.inputs,
        unreachable=rejected,
    ).counts
    assert counts.queries == creation.offspring == 20
    assert calls == ([20] if batch == 0 else [5, 5, 5, 5])  # sub-batches: the teacher asked four times
    assert counts.skipped > 0


def test_rvm1_reach_with_five_offspring_is_not_starved():
    """A probe: creation.offspring=5 left seed 1 `exhausted` after 2 steps under the knn rule alone."""
    s = compose_settings(
        [
            "+experiment=rvm1_reach",
            "seed=1",
            "creation.offspring=5",
            "stopping.max_steps=8",
            "task.offgrid_targets=10",
            "adaptation.max_iterations=100",
        ]
    )
    learner = build_learner(s)
    learner.run()
    assert learner.stop_reason == "max_steps", learner.stop_reason


def _shell(points):
    """Reachable: within the 6-D shell 0.6 <= |x - centre| <= 0.8 about the unit cube's centre (about half of it)."""
    r = (points - 0.5).norm(dim=1)
    return (r >= 0.6) & (r <= 0.8)


def test_the_quartic_rule_learns_a_six_dimensional_shell_that_a_quadric_cannot():
    # A shell's two walls are one quartic, (r^2 - a^2)(b^2 - r^2) >= 0: no quadric separates it.
    g = torch.Generator().manual_seed(0)
    seen, held = (
        torch.rand(1500, 6, generator=g, dtype=torch.float64),
        torch.rand(2000, 6, generator=g, dtype=torch.float64),
    )
    ok, truth = _shell(seen), _shell(held)
    assert 0.3 < float(truth.double().mean()) < 0.7
    low, high = torch.zeros(6), torch.ones(6)

    def misjudged(**kw):
        # a light penalty: the shell's quartic is small on the cube (at most 0.02), its weights large
        rule = Reachability(ReachabilitySettings(method="logistic", threshold=0.5, l2=1e-6, **kw))
        return float((rule.probably_unreachable(held, seen[ok], seen[~ok], low, high) == truth).double().mean())

    assert misjudged(degree=4, balanced=False) < 0.1
    assert misjudged(degree=2) > 0.4  # no better than a constant guess (the smaller class's share)


def test_the_unweighted_rule_is_calibrated_to_the_share_the_teacher_rejected():
    # A teacher that rejects one query in eight wherever it is asked. Fitted with every answer weighted
    # the same (the intercept free), P(unreachable) averages to the rejected share of the answers; with
    # the classes weighted to equal mass it says one half, and a threshold of 0.5 means nothing.
    g = torch.Generator().manual_seed(1)
    seen = torch.rand(400, 6, generator=g, dtype=torch.float64)
    ok = torch.rand(400, generator=g) >= 0.125
    low, high = torch.zeros(6), torch.ones(6)
    share = float((~ok).double().mean())
    calibrated = Reachability(ReachabilitySettings(method="logistic", degree=1, balanced=False))
    assert float(calibrated.unreachable_probability(seen, seen[ok], seen[~ok], low, high).mean()) == pytest.approx(
        share, abs=1e-6
    )
    balanced = Reachability(ReachabilitySettings(method="logistic", degree=1, balanced=True))
    assert float(balanced.unreachable_probability(seen, seen[ok], seen[~ok], low, high).mean()) > 0.4


def test_the_margin_and_trust_rules_flag_what_the_logistic_rule_asks():
    reachable = _grid([0.0, 0.0, 0.0], [0.45, 1.0, 1.0])  # spacing 0.15 in x, 1/3 in y and z
    rejected = _grid([0.55, 0.0, 0.0], [1.0, 1.0, 1.0])
    children = torch.tensor([[0.15, 1 / 3, 1 / 3], [0.2, 0.5, 0.5]], dtype=torch.float64)  # 0 and 0.25 from D
    plain = Reachability(ReachabilitySettings(method="logistic"))
    assert not plain.probably_unreachable(children, reachable, rejected, LOW, HIGH).any()
    trusting = Reachability(ReachabilitySettings(method="logistic", trust=0.1))
    assert trusting.probably_unreachable(children, reachable, rejected, LOW, HIGH).tolist() == [False, True]
