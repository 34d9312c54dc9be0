"""Label-free criticality (METHOD.md §5.8): a batched committee fitted to D estimates eq. 10 without the teacher;
its gradient, its picks, the rank correlation it records, and a committee run resumed."""

import math

import pytest
import torch

from selfteach.build import build_learner
from selfteach.cli import compose_settings
from selfteach.config.settings import CommitteeSettings, ExperimentSettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.lbfgs import LBFGS
from selfteach.nets.network import GrowingMLP
from selfteach.run.validation import settings_problems
from selfteach.search.committee import Committee
from selfteach.search.creation import most_critical_novel
from selfteach.tasks.metrics import spearman


def _data(n=15, inputs=6, outputs=3, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = (torch.rand(n, inputs, generator=g, dtype=torch.float64) > 0.5).to(torch.float64)
    y = torch.rand(n, outputs, generator=g, dtype=torch.float64)
    return x, y, g


def _autograd(model: FlatMLP, x, y, weights, alpha):
    theta = model.theta.clone().requires_grad_(True)
    ws, bs = model._views(theta)
    outs = []
    for k in range(model.members):
        a = x
        for layer, (w, b) in enumerate(zip(ws, bs)):
            a = a @ w[k].t() + b[k]
            if layer < len(ws) - 1 or not model.identity_output:
                a = torch.sigmoid(a)
        outs.append(a)
    out = torch.stack(outs)
    loss = (weights.unsqueeze(2) * (out - y) ** 2).sum() + alpha * sum((w**2).sum() for w in ws)
    loss.backward()
    return loss.detach(), theta.grad


@pytest.mark.parametrize(
    "identity,alpha,size,hidden",
    [(True, 0.0, 2, [7]), (True, 1e-2, 5, [7]), (False, 1e-3, 4, [7]), (True, 1e-3, 3, [5, 4]), (False, 0.0, 1, [6])],
)
def test_batched_gradient_equals_autograd_for_k_nets(identity, alpha, size, hidden):
    x, y, g = _data()
    weights = torch.randint(0, 3, (size, x.shape[0]), generator=g).to(torch.float64)  # bootstrap counts
    model = FlatMLP.batched([x.shape[1], *hidden, y.shape[1]], size, x, y, alpha, weights, identity)
    model.initialise(1.0, g)
    loss = model.loss_and_grad()
    ref_loss, ref_grad = _autograd(model, x, y, weights, alpha)
    assert float(loss) == pytest.approx(float(ref_loss), rel=1e-12)
    assert (model.grad - ref_grad).norm() <= 1e-6 * ref_grad.norm()


def test_the_batched_committee_predicts_what_k_separate_networks_with_its_weights_do():
    x, y, g = _data()
    model = FlatMLP.batched([x.shape[1], 5, y.shape[1]], 3, x, y, identity_output=True)
    model.initialise(1.0, g)
    pred = model.predict(x)
    model.loss_and_grad()
    assert torch.allclose(model.outputs, pred, rtol=1e-12, atol=1e-12)  # the pass's outputs are predict's
    for k in range(3):
        net = GrowingMLP(x.shape[1], y.shape[1], [5], dtype=torch.float64, output_activation="identity")
        with torch.no_grad():
            for lin, w, b in zip(net.layers, model.weights, model.biases):
                lin.weight.copy_(w[k])
                lin.bias.copy_(b[k])
            assert torch.allclose(net(x), pred[k], rtol=1e-12, atol=1e-12)


def test_lbfgs_fits_every_member_of_the_committee():
    x, y, g = _data(n=10)
    model = FlatMLP.batched([x.shape[1], 12, y.shape[1]], 4, x, y)
    model.initialise(0.5, g)
    before = float(model.loss_and_grad())
    LBFGS(model.theta, model.grad, model.loss_and_grad).minimize(300)
    assert float(model.loss_and_grad()) < 1e-3 * before
    assert ((model.predict(x) - y) ** 2).mean(dim=(1, 2)).max() < 1e-3  # each member, not only their sum


def test_spearman_is_one_for_a_monotone_map_and_minus_one_reversed():
    a = torch.tensor([0.3, 1.0, -2.0, 5.0, 4.0])
    assert spearman(a, a**3) == pytest.approx(1.0)
    assert spearman(a, -a) == pytest.approx(-1.0)
    assert math.isnan(spearman(a[:2], a[:2]))


def test_the_committee_ranks_criticality_better_than_chance_on_a_fabricated_case():
    """D covers x1 < 0.4 of a smooth map; the learner's net is fitted there. Far from D its error
    grows, and so does the committee's disagreement: the estimate ranks the true error (eq. 10)."""
    g = torch.Generator().manual_seed(1)

    def f(x):
        return torch.stack([torch.sin(3 * x[:, 0]) * x[:, 1], torch.cos(2 * x[:, 1]) + x[:, 0] ** 2], dim=1)

    train_x = torch.rand(30, 2, generator=g, dtype=torch.float64) * torch.tensor([0.4, 1.0], dtype=torch.float64)
    cand_x = torch.rand(200, 2, generator=g, dtype=torch.float64)
    net = Committee(CommitteeSettings(2, bootstrap=False, max_iter=300)).fit(
        train_x, f(train_x), g, hidden=8
    )  # "the learner"
    reference = net.predict(cand_x)[0]
    true = ((f(cand_x) - reference) ** 2).mean(dim=1)
    committee = Committee(CommitteeSettings(size=8, max_iter=300))
    model = committee.fit(train_x, f(train_x), g, hidden=8)
    for score in ("deviation", "variance"):
        committee.score = score
        rho = spearman(committee.estimate(model, cand_x, reference), true)
        assert rho > 0.4, (score, rho)  # chance is 0


def test_committee_picks_follow_the_estimate_and_the_distance():
    cand = torch.tensor([[0.0], [0.1], [0.9], [1.0]], dtype=torch.float64)
    low, high = torch.zeros(1), torch.ones(1)
    known = torch.tensor([[0.5]], dtype=torch.float64)
    est = torch.tensor([1.0, 1.0, 0.01, 0.01], dtype=torch.float64)
    # Novelty alone (power 0) takes both ends; with the estimate the critical left end comes first.
    assert most_critical_novel(cand, known, est, 2, low, high, power=0.0).tolist() == [0, 3]
    assert most_critical_novel(cand, known, est, 1, low, high, power=1.0).tolist() == [0]


# --------------------------------------------------------------------------------- the loop
def _committee_settings(steps: int) -> ExperimentSettings:
    return compose_settings(
        [
            "+experiment=rvm1_committee",
            f"stopping.max_steps={steps}",
            "task.offgrid_targets=50",
            "creation.committee.max_iter=60",
            "adaptation.max_iterations=200",
            "creation.schedule=every_step",
        ]
    )  # a creation phase in every step


@pytest.fixture(scope="module")
def two_steps():
    learner = build_learner(_committee_settings(3))
    records = []
    learner.run(records.append)
    return learner, records


def test_rvm1_committee_composes_and_runs_selection_steps(two_steps):
    learner, records = two_steps
    assert learner.creation.committee is not None and learner.creation.committee.size == 8
    assert learner.creation.reachability is not None and learner.creation.immigrants == 200
    assert [r["step"] for r in records] == [1, 2, 3]
    assert len(learner.training_set) == 1 + 2 * learner.selection.lam  # the seed and two steps' λ
    # Step 1 has one example in D (no committee: nothing to bootstrap); step 2's creation is ranked.
    assert math.isnan(records[0]["search/criticality_rank_corr"])
    assert math.isfinite(records[1]["search/criticality_rank_corr"])  # its value: the test below
    assert learner.counts.queries > 1 and learner.counts.labelled > 1
    for r in records:
        assert 0.0 <= r["search/wasted_share"] <= 1.0
        assert r["search/wasted_share"] == pytest.approx(r["search/unreachable"] / r["search/queries"])
    # Once the teacher has rejected targets, children near them are skipped unasked.
    assert learner.counts.unreachable > 0 and 0 < learner.counts.skipped < learner.counts.bred
    # Only the `offspring` best of each round's brood are asked.
    assert learner.counts.queries - 1 <= learner.creation.offspring * learner.creation.max_rounds


def test_the_recorded_rank_correlation_is_the_committees_estimate_against_eq10():
    """search/criticality_rank_corr of a step is Spearman's rho (scipy's) between the committee's estimates of
    the children labelled in that step's creation and their criticality (eq. 10) under the step's network,
    measured here as each round returns."""
    stats = pytest.importorskip("scipy.stats")
    learner = build_learner(_committee_settings(3))
    seen: dict[int, list[tuple[torch.Tensor, torch.Tensor]]] = {}
    round_ = learner.creation.round

    def watched(*args, **kwargs):
        out = round_(*args, **kwargs)
        new, estimates = out.examples, out.estimates
        if estimates is not None and len(new):
            with torch.no_grad():
                truth = ((new.targets - learner.model(new.inputs)) ** 2).mean(dim=1)  # the net as the loop sees it
            seen.setdefault(learner.step, []).append((estimates.clone(), truth))
        return out

    learner.creation.round = watched
    records = []
    learner.run(records.append)
    checked = 0
    for r in records:
        if r["step"] not in seen or r["stop_reason"] is not None:
            continue
        estimates = torch.cat([e for e, _ in seen[r["step"]]]).double().numpy()
        truth = torch.cat([t for _, t in seen[r["step"]]]).double().numpy()
        assert r["search/criticality_rank_corr"] == pytest.approx(stats.spearmanr(estimates, truth)[0], abs=1e-9)
        checked += 1
    assert checked >= 1


def test_rvm1_committee_resumes_bit_identically(two_steps):
    straight, _ = two_steps
    first = build_learner(_committee_settings(2))
    first.run()
    state = first.state_dict()
    second = build_learner(_committee_settings(3))
    second.load_state_dict(state)
    assert second.resume()
    second.run()

    def strip(history):
        return [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in history]

    a, b = strip(straight.history), strip(second.history)
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        assert ra.keys() == rb.keys()
        for k in ra:
            assert ra[k] == rb[k] or (isinstance(ra[k], float) and math.isnan(ra[k]) and math.isnan(rb[k])), k
    assert torch.equal(straight.training_set.inputs, second.training_set.inputs)


def test_committee_and_reachability_settings_are_validated_with_clear_messages():
    s = ExperimentSettings()
    s.creation.committee.size = 1
    s.creation.committee.score = "nope"
    s.creation.reachability.threshold = 1.5
    s.creation.immigrants = -1
    problems = "\n".join(settings_problems(s))
    assert "creation.committee.size: must not be 1 (0: off, else >= 2" in problems
    assert problems.count("creation.committee.size") == 1  # one rule, checked once (selfteach.config.ranges)
    assert "creation.committee.score: must be one of deviation, variance" in problems
    assert "creation.reachability.threshold" in problems and "creation.immigrants" in problems
    s = ExperimentSettings()
    r = s.creation.reachability
    r.method, r.batch, r.trust, r.margin, r.weight, r.shadow_angle = "nope", -1, -0.1, -1.0, -2.0, 90.0
    problems = "\n".join(settings_problems(s))
    for key in ("method", "batch", "trust", "margin", "weight", "shadow_angle"):
        assert f"creation.reachability.{key}" in problems, key
    s = ExperimentSettings()
    s.creation.committee.size = 4  # brood 0: nothing to score
    assert any("set creation.brood > creation.offspring" in p for p in settings_problems(s))
