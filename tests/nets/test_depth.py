"""Growth in depth (selfteach/nets/network.py ``insert``, nets/development.py's rule): a new top hidden layer is
inserted function preserving through a skip readout, every layer of a deep net widens function preserving, the
hand-written pass and the LM Jacobian know the skip readouts, the ensemble deepens as one net does, the state
round-trips, and the rule grows in width, then in depth, by the net's shape alone."""

from __future__ import annotations

import io

import pytest
import torch
from helpers import LBFGS, SCALED, tiny

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.development import Development
from selfteach.nets.ensemble import GrowingEnsemble, members_of, network_from_state
from selfteach.nets.lm import LevenbergMarquardt
from selfteach.nets.network import GrowingMLP
from selfteach.nets.scaling import ScaledNetwork, Scaling
from selfteach.run.validation import ConfigError, validate_settings

F64 = torch.float64


def net(hidden=(6,), seed=0, act="identity", **kwargs) -> GrowingMLP:
    return GrowingMLP(
        4,
        3,
        list(hidden),
        generator=torch.Generator().manual_seed(seed),
        dtype=F64,
        output_activation=act,
        init_scale=1.5,  # far from the linear part of the sigmoid: an approximate identity would show
        new_unit_scale=1.0,
        **kwargs,
    )


def batch(n=64, seed=1):
    return torch.rand(n, 4, generator=torch.Generator().manual_seed(seed), dtype=F64) * 4 - 2


def trained_like(network, seed=2, scale=0.7):
    """Perturb every weight (the zero blocks a growth left included), as training would have moved them."""
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for p in network.parameters():
            p.add_(scale * torch.randn(p.shape, generator=g, dtype=p.dtype))
    return network


@pytest.mark.parametrize("act", ["identity", "sigmoid"])
def test_insert_keeps_the_function_within_1e_10_and_the_old_layers(act):
    network, x = net(act=act), batch()
    before = network(x).detach()
    old_hidden, old_out = network.layers[0], network.layers[-1]
    old_weight = old_out.weight.detach().clone()

    assert network.insert(5) == 5

    assert network.hidden_sizes == [6, 5] and network.skip_layers == [0] and network.depth == 2
    assert (network(x) - before).abs().max() <= 1e-10
    assert network.layers[0] is old_hidden  # the old hidden layer is kept, not rebuilt
    assert torch.equal(network.skips[0], old_weight)  # the old output weights read the old top layer
    assert torch.count_nonzero(network.layers[-1].weight) == 0  # the new layer is read through zeros
    assert torch.count_nonzero(network.layers[1].weight) > 0  # its incoming weights are drawn
    # the new layer matters as soon as its outgoing weights move: the skip form is not a dead branch
    with torch.no_grad():
        network.layers[-1].weight.fill_(0.1)
    assert (network(x) - before).abs().max() > 1e-3


def test_insert_twice_then_widen_every_layer_keeps_the_function_within_1e_10():
    network, x = net(hidden=(6,)), batch()
    before = network(x).detach()
    network.insert(3)
    trained_like(network)  # the zero blocks are no longer zero: widening must still preserve
    before = network(x).detach()
    network.insert(4)
    assert network.hidden_sizes == [6, 3, 4] and network.skip_layers == [0, 1]
    for layer in (0, 1, 2, 0):
        assert network.grow(2, layer) == 2
        assert (network(x) - before).abs().max() <= 1e-10, layer
    assert network.hidden_sizes == [10, 5, 6]
    assert [tuple(s.shape) for s in network.skips] == [(3, 10), (3, 5)]


def test_widen_either_layer_of_a_two_layer_net_within_1e_10():
    for layer in (0, 1):
        network, x = trained_like(net(hidden=(5, 4))), batch()
        before = network(x).detach()
        network.grow(3, layer)
        assert (network(x) - before).abs().max() <= 1e-10


def test_without_function_preserving_an_insert_changes_the_function():
    network, x = net(function_preserving=False), batch()
    before = network(x).detach()
    network.insert(3)
    assert (network(x) - before).abs().max() > 1e-3


def test_a_net_that_never_inserted_is_the_plain_mlp_with_no_extra_state():
    network = net(hidden=(5, 4))
    assert network.skip_layers == [] and "skip_layers" not in network.state()
    assert not any(k.startswith("skips") for k in network.state_dict())


def test_state_round_trip_of_a_two_layer_net_grown_in_depth():
    network = net(hidden=(5,), max_hidden=9)
    network.insert(2)
    network.grow(3, 1)
    network.grow(1, 0)
    trained_like(network)
    buffer = io.BytesIO()
    torch.save(network.state(), buffer)
    buffer.seek(0)
    g = torch.Generator().manual_seed(11)
    rebuilt = network_from_state(torch.load(buffer, weights_only=True), generator=g)
    x = batch()
    assert isinstance(rebuilt, GrowingMLP)
    assert rebuilt.hidden_sizes == [6, 5] and rebuilt.skip_layers == [0] and rebuilt.max_hidden == 9
    assert torch.equal(rebuilt(x), network(x))
    rebuilt.insert(2)  # it grows on after the restore, from the generator it was given
    assert rebuilt.hidden_sizes == [6, 5, 2] and rebuilt.skip_layers == [0, 1]


def test_bad_insert_and_skip_arguments_raise():
    with pytest.raises(ValueError, match="units"):
        net().insert(0)
    with pytest.raises(ValueError, match="max_hidden"):
        net(max_hidden=6).insert(7)
    with pytest.raises(ValueError, match="skip_layers"):
        net(hidden=(3, 2), skip_layers=[1])  # the top layer is read by the output layer itself
    with pytest.raises(ValueError, match="skip_layers"):
        net(hidden=(3,), skip_layers=[0])


def _autograd(networks, x, y, alpha, weights=None):
    total = 0.0
    for k, m in enumerate(networks):
        m.zero_grad(set_to_none=True)
        c = 1.0 if weights is None else weights[k].unsqueeze(1)
        decayed = [lin.weight for lin in m.layers] + list(m.skips)
        total = total + (c * (m(x) - y) ** 2).sum() + alpha * sum((w**2).sum() for w in decayed)
    total.backward()
    total = total.detach()
    return total.item()


@pytest.mark.parametrize("k, act", [(1, "identity"), (1, "sigmoid"), (3, "identity"), (3, "sigmoid")])
def test_the_hand_written_pass_and_the_lm_jacobian_know_the_skip_readouts(k, act):
    g = torch.Generator().manual_seed(3)
    if k == 1:
        network = net(act=act)
    else:
        network = GrowingEnsemble.build(
            k, 4, 3, generator=g, hidden=[6], member_generator=torch.Generator().manual_seed(4), dtype=F64,
            output_activation=act, init_scale=1.5, new_unit_scale=1.0,
        )  # fmt: skip
    network.insert(4)
    network.grow(2, 0)
    network.insert(3)
    trained_like(network)
    x, y = batch(20), torch.rand(20, 3, generator=g, dtype=F64)
    weights = None if k == 1 else torch.rand(k, 20, generator=g, dtype=F64)
    flat = FlatMLP(network, x, y, 0.01, example_weights=weights)
    loss = flat.loss_and_grad()
    ref = _autograd(members_of(network), x, y, 0.01, weights)
    assert float(loss) == pytest.approx(ref, rel=1e-12)
    for m, member in enumerate(members_of(network)):
        pairs = [(lin.weight.grad, w[m]) for lin, w in zip(member.layers, flat.grad_weights)]
        pairs += [(lin.bias.grad, b[m]) for lin, b in zip(member.layers, flat.grad_biases)]
        pairs += [(s.grad, r[m]) for s, r in zip(member.skips, flat.grad_skips)]
        for ref_grad, grad in pairs:
            assert torch.allclose(grad, ref_grad, rtol=1e-9, atol=1e-12)
    assert flat.num_weights == network.num_weights
    outputs = torch.stack([m(x) for m in members_of(network)]).detach()
    assert torch.allclose(flat.predict(x), outputs, atol=1e-12)
    # the LM Jacobian against central differences of the outputs, every entry of member 0 (skips included)
    lm = LevenbergMarquardt(flat)
    lm._evaluate()
    lm._jacobian()
    index = flat.member_index()[0]
    jac = lm.jac[0].reshape(-1, index.numel())
    eps, start = 1e-6, flat.theta.clone()
    numeric = torch.empty_like(jac)
    for c in range(index.numel()):
        flat.theta.copy_(start)
        flat.theta[index[c]] += eps
        up = flat.forward()[0].clone()
        flat.theta[index[c]] -= 2 * eps
        down = flat.forward()[0].clone()
        scale = 1.0 if weights is None else weights[0].sqrt().unsqueeze(1)
        numeric[:, c] = ((up - down) / (2 * eps) * scale).reshape(-1)
    flat.theta.copy_(start)
    assert (numeric - jac).abs().max() <= 1e-7


def test_write_back_fills_the_skip_readouts():
    network = net()
    network.insert(3)
    x, y = batch(8), torch.zeros(8, 3, dtype=F64)
    flat = FlatMLP(network, x, y)
    flat.theta.add_(0.25)
    flat.write_back()
    assert torch.equal(FlatMLP(network, x, y).theta, flat.theta)
    assert torch.equal(network.skips[0], flat.skips[0][0])


def test_the_target_refit_re_expresses_the_skip_readouts_too():
    core = net(hidden=(5,))
    core.insert(3)
    trained_like(core)
    model = ScaledNetwork(core, Scaling(target_scaling="standard"))
    x = batch(30)
    y = torch.randn(30, 3, generator=torch.Generator().manual_seed(5), dtype=F64) * 4 + 2
    model.refit_targets(y)
    before = model(x).detach()
    model.refit_targets(y * 3 - 1)  # a new scale: the same coded function
    assert (model(x) - before).abs().max() <= 1e-10


def ensemble(k=3, hidden=(6,)):
    return GrowingEnsemble.build(
        k, 4, 3, generator=torch.Generator().manual_seed(0), hidden=list(hidden),
        member_generator=torch.Generator().manual_seed(100), dtype=F64, output_activation="identity",
        init_scale=1.5, new_unit_scale=1.0,
    )  # fmt: skip


def test_the_ensemble_deepens_every_member_function_preserving_and_member_zero_as_the_single_net():
    ens, x = ensemble(), batch()
    before = ens.member_outputs(x).detach()
    assert ens.insert(4) == 4
    assert ens.hidden_sizes == [6, 4] and ens.skip_layers == [0] and ens.depth == 2
    assert all(m.hidden_sizes == [6, 4] and m.skip_layers == [0] for m in ens.members)
    assert (ens.member_outputs(x) - before).abs().max() <= 1e-10
    new = [m.layers[1].weight for m in ens.members]
    assert not torch.equal(new[0], new[1]) and not torch.equal(new[1], new[2])  # each member its own draws
    single = net(hidden=(6,), seed=0)  # member 0 draws from the run's generator exactly as the single net
    single.insert(4)
    assert torch.equal(single.layers[1].weight, new[0])
    ens.grow(2, 0)
    ens.grow(2, 1)
    assert (ens.member_outputs(x) - before).abs().max() <= 1e-10
    rebuilt = network_from_state(ens.state())
    assert isinstance(rebuilt, GrowingEnsemble) and rebuilt.skip_layers == [0]
    assert torch.equal(rebuilt(x), ens(x))


def development(**kwargs) -> Development:
    return Development(DevelopmentSettings(**{"nu": 2, **kwargs}))


def test_the_rule_widens_the_top_layer_to_deepen_at_then_inserts_then_widens_on_to_max_hidden():
    rule, network = development(max_layers=2, deepen_at=4), net(hidden=(2,), max_hidden=6)
    shapes = []
    while rule.can_grow(network):
        assert rule.grow(network) == 2
        shapes.append(network.hidden_sizes)
    assert shapes == [[4], [4, 2], [4, 4], [4, 6]]
    assert rule.grow(network) == 0 and rule.plan(network) is None
    assert network.skip_layers == [0]


def test_new_layer_sets_the_inserted_layers_units():
    rule, network = development(max_layers=2, deepen_at=4, new_layer=3), net(hidden=(4,), max_hidden=6)
    assert rule.plan(network) == ("insert", 0, 3)
    rule.grow(network)
    assert network.hidden_sizes == [4, 3]
    rule.grow(network)
    assert network.hidden_sizes == [4, 5]  # then ν a stage


def test_without_max_layers_the_rule_is_the_papers_one_layer():
    rule, network = development(), net(hidden=(2,), max_hidden=6)
    while rule.grow(network):
        pass
    assert network.hidden_sizes == [6] and network.depth == 1 and rule.plan(network) is None
    rule, network = development(layer=1), net(hidden=(2, 2), max_hidden=4)
    assert rule.plan(network) == ("widen", 1, 2)
    rule.grow(network)
    assert network.hidden_sizes == [2, 4]


def test_deepen_at_defaults_to_max_hidden_and_three_layers_chain():
    rule, network = development(max_layers=3), net(hidden=(2,), max_hidden=4)
    while rule.grow(network):
        pass
    assert network.hidden_sizes == [4, 4, 4] and network.skip_layers == [0, 1]


def test_a_widening_stops_at_deepen_at_and_the_top_layer_widens_past_it_at_max_layers():
    rule, network = development(max_layers=2, deepen_at=5, nu=3), net(hidden=(1,), max_hidden=9)
    shapes = []
    while rule.grow(network):
        shapes.append(network.hidden_sizes)
    assert shapes == [[4], [5], [5, 3], [5, 6], [5, 9]]


def test_an_lbfgs_phase_grows_in_depth_on_convergence_and_lowers_the_error():
    g = torch.Generator().manual_seed(0)
    x = torch.rand(60, 4, generator=g, dtype=F64) * 2 - 1
    y = torch.stack([torch.sin(3 * x[:, 0] * x[:, 1]), torch.cos(2 * x[:, 2] + x[:, 3]), x[:, 0] * x[:, 3]], 1)
    adaptation = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=1e-4, max_iterations=3000, weight_decay=0.0)
    )
    shallow, deep = net(hidden=(2,), max_hidden=4), net(hidden=(2,), max_hidden=4)
    one = adaptation.train(shallow, adaptation.make_optimizer(shallow), x, y, development(max_stages_per_step=1))
    rule = development(max_layers=2, max_stages_per_step=2)
    result = adaptation.train(deep, adaptation.make_optimizer(deep), x, y, rule)
    assert [sizes for _, sizes in result.grown] == [[4], [4, 2]]
    assert deep.skip_layers == [0]
    # the shallow net's width, and a second layer of 2 on top: the error falls well below the shallow net's
    # (measured: 7.5 against 12.1)
    assert shallow.hidden_sizes == [4] and result.error < 0.75 * one.error


def test_growth_in_depth_is_refused_by_name_where_it_cannot_run():
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__max_layers=2))  # sgd keeps optimizer state on the output layer
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__deepen_at=10, **LBFGS, **SCALED))  # deepen_at without depth
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__max_layers=1, network__hidden=[3, 3], **LBFGS, **SCALED))
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__max_layers=2, network__max_hidden=None, **LBFGS, **SCALED))
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__new_layer=4, **LBFGS, **SCALED))  # new_layer without depth
    with pytest.raises(ConfigError, match="development.max_layers"):
        validate_settings(tiny(2, development__max_layers=2, development__new_layer=300, **LBFGS, **SCALED))
    validate_settings(tiny(2, development__max_layers=2, development__new_layer=20, **LBFGS, **SCALED))  # this runs


def test_a_run_grown_in_depth_resumes_bit_identical(tmp_path):
    from helpers import records

    from selfteach.config.settings import ExperimentSettings
    from selfteach.run.checkpoint import load_checkpoint
    from selfteach.run.experiment import run_experiment

    settings = {
        **LBFGS,
        **SCALED,
        "development__max_layers": 2,
        "development__deepen_at": 2,
        "development__nu": 2,
        "adaptation__precision": 0.005,
        "adaptation__max_iterations": 300,
    }
    run_experiment(tiny(6, **settings), tmp_path / "through")
    state = load_checkpoint(tmp_path / "through").learner["network"]
    assert len(state["hidden"]) == 2 and state["skip_layers"] == [0]  # it inserted a layer
    run = tmp_path / "halves"
    run_experiment(tiny(2, **settings), run)
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    run_experiment(again, run)
    assert records(run) == records(tmp_path / "through")
    assert [r["net/hidden"] for r in records(run)] != [records(run)[0]["net/hidden"]] * len(records(run))


def test_an_ensemble_run_grows_every_member_in_depth_and_its_model_predicts_the_mean(tmp_path):
    from selfteach import load_model
    from selfteach.run.checkpoint import load_checkpoint
    from selfteach.run.experiment import run_experiment

    settings = {
        **LBFGS,
        **SCALED,
        "network__members": 3,
        "development__max_layers": 2,
        "development__deepen_at": 2,
        "development__nu": 2,
        "adaptation__precision": 0.005,
        "adaptation__max_iterations": 300,
    }
    run_experiment(tiny(10, **settings), tmp_path)  # the members fill D for 6 steps, then grow
    state = load_checkpoint(tmp_path).learner["network"]
    assert len(state["members"]) == 3
    assert all(len(m["hidden"]) == 2 and m["skip_layers"] == [0] for m in state["members"])
    model = load_model(tmp_path)
    assert isinstance(model.core, GrowingEnsemble) and model.core.skip_layers == [0]
    positions = torch.tensor([[0.2, 0.0, 0.35], [0.15, 0.1, 0.4]])
    units = model.input_code.encode(positions[:, model.axes])
    assert torch.allclose(model.network(units), model.network.member_outputs(units).mean(dim=0))
