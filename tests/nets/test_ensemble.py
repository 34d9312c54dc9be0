"""The ensemble as the network (METHOD.md §11, selfteach/nets/ensemble.py): K members trained as one batched model,
grown together, predicting their mean; carried by checkpoints, resume, model.pt and TensorBoard."""

from __future__ import annotations

import pytest
import torch
from helpers import LBFGS as CONVERGED
from helpers import SCALED, records, slow_except, tiny

from selfteach import load_model
from selfteach.build import build_learner
from selfteach.config.settings import AdaptationSettings, DevelopmentSettings, ExperimentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.development import Development
from selfteach.nets.ensemble import GrowingEnsemble, bootstrap_weights, members_of, network_from_state
from selfteach.nets.network import GrowingMLP
from selfteach.run.checkpoint import load_checkpoint
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.search.committee import Committee

LBFGS = {**CONVERGED, **SCALED}  # the shared learner on the tiny run


def ensemble(k: int = 3, hidden: int = 4, seed: int = 0, **kwargs) -> GrowingEnsemble:
    return GrowingEnsemble.build(
        k,
        3,
        2,
        hidden=[hidden],
        generator=torch.Generator().manual_seed(seed),
        member_generator=torch.Generator().manual_seed(seed + 100),
        dtype=torch.float64,
        output_activation="identity",
        **kwargs,
    )


def test_member_zero_is_the_single_net_and_the_run_stream_is_the_same_for_any_k():
    """K = 1 is today's GrowingMLP; with K > 1 member 0 draws what the single net drew and the run's
    generator ends where K = 1 leaves it (random picks, bred children: the same for any K)."""
    single_g, ens_g = torch.Generator().manual_seed(3), torch.Generator().manual_seed(3)
    single = GrowingMLP(3, 2, hidden=[4], generator=single_g, dtype=torch.float64)
    ens = GrowingEnsemble.build(
        4, 3, 2, hidden=[4], generator=ens_g, member_generator=torch.Generator().manual_seed(9), dtype=torch.float64
    )
    for a, b in zip(single.parameters(), ens.members[0].parameters()):
        assert torch.equal(a, b)
    assert not torch.equal(ens.members[1].layers[0].weight, ens.members[0].layers[0].weight)
    assert torch.equal(single_g.get_state(), ens_g.get_state())
    assert ens.num_weights == 4 * single.num_weights
    assert isinstance(build_learner(tiny(2)).network, GrowingMLP)  # network.members: 1, the default
    k5 = build_learner(tiny(2, network__members=5, **LBFGS))
    k1 = build_learner(tiny(2, **LBFGS))
    assert isinstance(k5.network, GrowingEnsemble) and k5.network.size == 5
    assert torch.equal(k5.generator.get_state(), k1.generator.get_state())


def test_the_prediction_is_the_members_mean():
    ens = ensemble(3)
    x = torch.rand(7, 3, dtype=torch.float64)
    each = torch.stack([m(x) for m in ens.members])
    assert torch.allclose(ens(x), each.mean(dim=0))
    assert torch.equal(ens.member_outputs(x), each)


def test_members_gradients_match_autograd_with_bootstrap_weights_and_decay():
    ens = ensemble(3, hidden=5)
    g = torch.Generator().manual_seed(1)
    x = torch.rand(11, 3, generator=g, dtype=torch.float64)
    y = torch.rand(11, 2, generator=g, dtype=torch.float64)
    c = bootstrap_weights(4, 3, 11)
    alpha = 1e-3
    flat = FlatMLP(ens, x, y, alpha, example_weights=c)
    loss = flat.loss_and_grad()
    total = 0.0
    for k, m in enumerate(ens.members):
        r = y - m(x)
        total = total + (c[k] * (r**2).sum(dim=1)).sum()
        total = total + alpha * sum((lin.weight**2).sum() for lin in m.layers)
    total.backward()
    assert torch.allclose(loss, total.detach())
    auto = []
    for m in ens.members:
        auto.append([(lin.weight.grad, lin.bias.grad) for lin in m.layers])
    for layer in range(2):
        for k in range(3):
            assert torch.allclose(flat.grad_weights[layer][k], auto[k][layer][0])
            assert torch.allclose(flat.grad_biases[layer][k], auto[k][layer][1])


def test_write_back_puts_each_members_block_into_that_member():
    ens = ensemble(3)
    flat = FlatMLP(ens, torch.rand(5, 3, dtype=torch.float64), torch.rand(5, 2, dtype=torch.float64))
    flat.theta.copy_(torch.arange(flat.theta.numel(), dtype=torch.float64))
    flat.write_back()
    for k, m in enumerate(ens.members):
        assert torch.equal(m.layers[1].weight, flat.weights[1][k])
    with pytest.raises(ValueError, match="1 member"):
        FlatMLP(ens.members[0], flat.inputs, flat.targets).write_back(ens)


def test_growth_widens_every_member_in_place_and_keeps_each_members_function():
    ens = ensemble(3, hidden=4)
    x = torch.rand(9, 3, dtype=torch.float64)
    before = ens.member_outputs(x)
    linears = [list(m.layers) for m in ens.members]
    assert ens.grow(2) == 2
    assert ens.hidden_sizes == [6] and all(m.hidden_sizes == [6] for m in ens.members)
    assert all(list(m.layers) == old for m, old in zip(ens.members, linears))  # the same Linear modules
    assert torch.equal(ens.member_outputs(x), before)
    new_in = [m.layers[0].weight[4:] for m in ens.members]
    assert not torch.equal(new_in[1], new_in[2])  # each member draws its own new units


def test_the_ensemble_mean_beats_its_worst_member_on_a_fixed_small_problem():
    """Five members fitted together by the learner's own L-BFGS phase on 40 noisy samples of a smooth map."""
    g = torch.Generator().manual_seed(5)
    f = lambda x: torch.stack([torch.sin(3 * x[:, 0]) * x[:, 1], torch.cos(2 * x[:, 2]) + x[:, 0]], dim=1)  # noqa: E731
    x = 2 * torch.rand(40, 3, generator=g, dtype=torch.float64) - 1
    y = f(x) + 0.05 * torch.randn(40, 2, generator=g, dtype=torch.float64)
    test = 2 * torch.rand(500, 3, generator=g, dtype=torch.float64) - 1
    ens = ensemble(5, hidden=12, seed=2, init_scale=1.0)
    adaptation = make_adaptation(
        AdaptationSettings(
            optimizer="lbfgs", precision=1e-3, max_iterations=3000, stop_at_precision=False, weight_decay=1e-3
        )
    )
    result = adaptation.train(ens, adaptation.make_optimizer(ens), x, y)
    assert result.iterations > 100
    with torch.no_grad():
        member_mse = ((ens.member_outputs(test) - f(test)) ** 2).mean(dim=(1, 2))
        mean_mse = float(((ens(test) - f(test)) ** 2).mean())
        untrained = float(((ensemble(5, hidden=12, seed=2, init_scale=1.0)(test) - f(test)) ** 2).mean())
    assert mean_mse < float(member_mse.max())
    assert mean_mse < float(member_mse.mean())  # Krogh & Vedelsby: the mean's error is the members' less their spread
    assert mean_mse < 0.2 * untrained


def test_an_lbfgs_phase_grows_every_member_on_convergence():
    ens = ensemble(3, hidden=1)
    g = torch.Generator().manual_seed(0)
    x = torch.rand(30, 3, generator=g, dtype=torch.float64)
    y = torch.sin(4 * x[:, :2])
    adaptation = make_adaptation(AdaptationSettings(optimizer="lbfgs", precision=1e-3, max_iterations=400))
    development = Development(DevelopmentSettings(nu=2, max_stages_per_step=2))
    result = adaptation.train(ens, adaptation.make_optimizer(ens), x, y, development)
    assert result.grown and ens.hidden_sizes == [1 + 2 * len(result.grown)]
    assert all(m.hidden_sizes == ens.hidden_sizes for m in ens.members)


def test_bootstrap_counts_of_an_example_do_not_depend_on_the_size_of_d():
    small, large = bootstrap_weights(3, 4, 10), bootstrap_weights(3, 4, 600)
    assert torch.equal(large[:, :10], small)
    assert not torch.equal(large[0], large[1])
    assert 0.8 < float(large.mean()) < 1.2 and float((large == 0).double().mean()) > 0.25  # Poisson(1)


def test_an_ensemble_needs_lbfgs_and_bootstrap_needs_an_ensemble():
    with pytest.raises(ConfigError, match="network.members"):
        validate_settings(tiny(2, network__members=3))  # sgd, the default
    with pytest.raises(ConfigError, match="network.bootstrap"):
        validate_settings(tiny(2, network__bootstrap=True, **LBFGS))
    with pytest.raises(ConfigError, match="network.members"):
        validate_settings(tiny(2, network__members=0, **LBFGS))


@pytest.mark.parametrize("bootstrap", slow_except([False, True], False))
def test_an_ensemble_run_resumed_is_bit_identical_and_its_model_file_predicts_the_mean(tmp_path, bootstrap):
    settings = {
        **LBFGS,
        "network__members": 3,
        "network__bootstrap": bootstrap,
        "adaptation__precision": 0.005,
        "adaptation__max_iterations": 300,
    }
    through = run_experiment(tiny(6, **settings), tmp_path / "through")
    assert through["hidden"] > 1  # it grew, so the members' shapes changed between the halves
    run = tmp_path / "halves"
    run_experiment(tiny(1, **settings), run)  # it grows after the restart: the members' generator is restored
    state = load_checkpoint(run).learner["network"]
    assert len(state["members"]) == 3
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    run_experiment(again, run)
    assert records(run) == records(tmp_path / "through")
    a, b = (network_from_state(load_checkpoint(r).learner["network"]) for r in (run, tmp_path / "through"))
    for ma, mb in zip(members_of(a), members_of(b)):
        for pa, pb in zip(ma.parameters(), mb.parameters()):
            assert torch.equal(pa, pb)
    last = records(run)[-1]
    assert last["net/members"] == 3 and last["offgrid/member_spread"] > 0
    model = load_model(run)
    assert isinstance(model.core, GrowingEnsemble) and model.core.size == 3
    positions = torch.tensor([[0.2, 0.0, 0.35], [0.15, 0.1, 0.4]])
    units = model.input_code.encode(positions[:, model.axes])
    assert torch.allclose(model.network(units), model.network.member_outputs(units).mean(dim=0))
    assert torch.isfinite(model.predict(positions, outside="clamp")).all()


def test_bootstrap_changes_the_members_fit():
    plain, boot = (
        build_learner(tiny(2, network__members=3, network__bootstrap=b, **LBFGS)).run()["offgrid_position_error_mm"]
        for b in (False, True)
    )
    assert plain != boot


def test_with_an_ensemble_the_committee_is_its_members(monkeypatch):
    """creation.committee with K > 1 scores candidates by the members' disagreement and fits no nets of its own."""

    def refuse(*args, **kwargs):
        raise AssertionError("the committee's own nets were fitted")

    monkeypatch.setattr(Committee, "fit", refuse)
    s = tiny(4, network__members=3, **LBFGS)
    s.creation.committee.size = 4
    s.selection.lam = 5
    learner = build_learner(s)
    learner.run()
    corr = [r["search/criticality_rank_corr"] for r in learner.history if r["stop_reason"] is None]
    assert corr and all(-1.0 <= c <= 1.0 for c in corr)
    x = learner.training_set.inputs[:3]
    members = learner.model.member_outputs(x)
    expected = members.var(dim=0, unbiased=False).mean(dim=1)
    assert torch.allclose(learner.creation.committee.disagreement(members, members.mean(dim=0)), expected)


def test_a_bootstrap_member_is_judged_only_on_the_examples_it_trains_on():
    """Precision and the fitted test read the units of the (member, example) pairs with weight > 0: an example
    a member never sees cannot keep a phase from ending or make the ensemble grow."""
    ens = ensemble(2)
    x = torch.rand(4, 3, dtype=torch.float64)
    with torch.no_grad():
        y = ens.member_outputs(x).mean(dim=0)
    y[0] += 5.0  # far from both members
    c = torch.ones(2, 4, dtype=torch.float64)
    flat = FlatMLP(ens, x, y, example_weights=c)
    flat.loss_and_grad()
    assert flat.unit_errors()[0] >= 5.0
    c[:, 0] = 0.0  # neither member trains on example 0
    flat = FlatMLP(ens, x, y, example_weights=c)
    flat.loss_and_grad()
    worst, rms = flat.unit_errors()
    members = ens.member_outputs(x).detach()[:, 1:]
    assert worst == pytest.approx(float((members - y[1:]).abs().max()))
    assert rms == pytest.approx(float(((members - y[1:]) ** 2).mean().sqrt()))
