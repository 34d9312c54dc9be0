"""Adaptation (selfteach.nets.adaptation): a phase reaches the precision and counts T; L-BFGS needs far fewer
evaluations than SGD and stops by its rules; a phase that converges above the precision grows the net."""

import math

import pytest
import torch
from helpers import toy

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets.adaptation import NonFiniteLossError, NoOptimizerState, make_adaptation
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP


def test_lbfgs_reaches_the_precision_with_far_fewer_evaluations_than_sgd():
    x, y = toy(16)

    def fresh():
        return GrowingMLP(6, 4, [8], generator=torch.Generator().manual_seed(1), dtype=torch.float64)

    lbfgs = make_adaptation(AdaptationSettings(optimizer="lbfgs", precision=0.05, max_iterations=5000))
    net = fresh()
    res = lbfgs.train(net, lbfgs.make_optimizer(net), x, y)
    assert res.reached and res.max_unit_error <= 0.05
    assert (y - net(x).detach()).abs().max().item() <= 0.05  # the weights were written back into the network
    sgd = make_adaptation(
        AdaptationSettings(optimizer="sgd", learning_rate=1.0, momentum=0.9, precision=0.05, max_iterations=20000)
    )
    net2 = fresh()
    res2 = sgd.train(net2, sgd.make_optimizer(net2), x, y)
    assert res2.reached
    assert res.epochs * 5 < res2.epochs, (res.epochs, res2.epochs)  # function evaluations, each a full pass
    assert res.weight_updates == res.epochs * len(x) * net.num_weights


def test_lbfgs_stops_when_the_objective_stops_falling():
    x, y = toy(16)
    y = torch.rand(16, 4, generator=torch.Generator().manual_seed(9), dtype=torch.float64)  # not learnable by h=1
    net = GrowingMLP(6, 4, [1], generator=torch.Generator().manual_seed(1), dtype=torch.float64)
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.01, max_iterations=5000, rtol=1e-4, stop_at_precision=False)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y)
    assert res.converged and not res.reached
    assert res.iterations < 5000
    assert isinstance(ad.make_optimizer(net), NoOptimizerState)


def test_growth_fires_when_a_phase_converges_above_the_precision():
    x, y = toy(16)
    net = GrowingMLP(
        6,
        4,
        [1],
        max_hidden=31,
        generator=torch.Generator().manual_seed(0),
        dtype=torch.float64,
        output_activation="identity",
    )
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.05, max_iterations=20000, stop_at_precision=False, atol=1e-3)
    )
    dev = Development(DevelopmentSettings(nu=5))
    res = ad.train(net, ad.make_optimizer(net), x, y, dev)
    assert res.grown, "a 1-unit net cannot fit this set to 0.05: it must grow"
    assert res.reached and res.max_unit_error <= 0.05
    assert net.hidden_sizes[0] == 1 + 5 * len(res.grown) < 31  # grew only as far as needed


def test_no_growth_when_the_precision_is_reached_or_the_cap_is_one_stage():
    x, y = toy(16)
    net = GrowingMLP(
        6, 4, [12], generator=torch.Generator().manual_seed(0), dtype=torch.float64, output_activation="identity"
    )
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.05, max_iterations=20000, stop_at_precision=False, atol=1e-3)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5)))
    assert res.reached and not res.grown and net.hidden_sizes == [12]
    small = GrowingMLP(
        6, 4, [1], generator=torch.Generator().manual_seed(0), dtype=torch.float64, output_activation="identity"
    )
    res = ad.train(small, ad.make_optimizer(small), x, y, Development(DevelopmentSettings(nu=2, max_stages_per_step=1)))
    assert len(res.grown) == 1 and small.hidden_sizes == [3]


def test_a_spent_budget_grows_the_net_only_with_after_budget():
    x, y = toy(16)

    def run(after_budget):
        net = GrowingMLP(
            6, 4, [1], generator=torch.Generator().manual_seed(0), dtype=torch.float64, output_activation="identity"
        )
        ad = make_adaptation(AdaptationSettings(optimizer="lbfgs", precision=0.05, max_iterations=30, rtol=1e-9))
        dev = Development(DevelopmentSettings(nu=5, after_budget=after_budget))
        return net, ad.train(net, ad.make_optimizer(net), x, y, dev)

    net, res = run(False)
    assert (res.stop_reason, res.iterations, res.grown, net.hidden_sizes) == ("iterations", 30, [], [1])
    net, res = run(True)  # a 1-unit net is far from 0.05 after 30 iterations: the spent budget grows it, once
    assert (res.stop_reason, res.iterations, net.hidden_sizes) == ("iterations", 30, [6])
    assert res.grown == [(30, [6])] and not res.reached


def test_growth_stops_when_more_units_no_longer_help():
    x, y = toy(16)
    y = torch.rand(16, 4, generator=torch.Generator().manual_seed(9), dtype=torch.float64) * 0.01 + 0.5
    y[:, 0] = torch.rand(16, generator=torch.Generator().manual_seed(2), dtype=torch.float64)  # noise: the inputs
    x[:, :] = 1.0  # say nothing about y, so no number of units fits it
    net = GrowingMLP(6, 4, [1], max_hidden=200, generator=torch.Generator().manual_seed(0), dtype=torch.float64)
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.01, max_iterations=20000, stop_at_precision=False)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5, min_gain=0.05)))
    assert len(res.grown) == 1 and net.hidden_sizes == [6]  # the first stage did not help: no second


def test_lbfgs_stops_once_d_is_fitted_exactly():
    x, y = toy(16)

    def run(atol):
        net = GrowingMLP(
            6, 4, [12], generator=torch.Generator().manual_seed(0), dtype=torch.float64, output_activation="identity"
        )
        ad = make_adaptation(
            AdaptationSettings(
                optimizer="lbfgs", precision=0.05, max_iterations=3000, stop_at_precision=False, atol=atol, rtol=1e-12
            )
        )
        return ad.train(net, ad.make_optimizer(net), x, y)

    fitted, endless = run(1e-3), run(0.0)
    assert fitted.converged and math.sqrt(fitted.error / 64) <= 1e-3
    assert fitted.iterations * 3 < endless.iterations == 3000  # without atol it runs to the budget


@pytest.mark.parametrize("optimizer,lr,batch", [("sgd", 1.0, 0), ("sgd", 0.5, 1), ("sgd", 1.0, 3), ("adam", 0.05, 0)])
def test_adaptation_reaches_precision_and_counts_T(optimizer, lr, batch):
    x, y = toy(dtype=torch.float32)
    net = GrowingMLP(6, 4, [8], generator=torch.Generator().manual_seed(1))
    ad = make_adaptation(
        AdaptationSettings(
            learning_rate=lr, momentum=0.9, batch_size=batch, precision=0.2, max_iterations=3000, optimizer=optimizer
        ),
        torch.Generator().manual_seed(2),
    )
    opt = ad.make_optimizer(net)
    before = float(((y - net(x).detach()) ** 2).sum())
    res = ad.train(net, opt, x, y)
    assert res.reached and res.max_unit_error <= 0.2 < 1.0
    assert res.error < before
    assert res.weight_updates == res.epochs * len(x) * net.num_weights


def test_adaptation_grows_a_stalled_network_and_keeps_training():
    x, y = toy(16, dtype=torch.float32)
    net = GrowingMLP(6, 4, [1], max_hidden=11, generator=torch.Generator().manual_seed(0))
    with torch.no_grad():
        untrained = float(((y - net(x)) ** 2).sum())
    ad = make_adaptation(AdaptationSettings(learning_rate=1.0, momentum=0.9, precision=0.05, max_iterations=2000))
    dev = Development(DevelopmentSettings(nu=5, interval=50, tolerance=1e-3))
    res = ad.train(net, ad.make_optimizer(net), x, y, dev)
    assert [h for _, h in res.grown] == [[6], [11]]
    assert net.hidden_sizes == [11]
    # learned: a tenth of the untrained net's error (measured: untrained 14.4, trained below 0.5)
    assert res.error < 0.1 * untrained


def test_adaptation_stops_on_non_finite_error():
    x, y = toy(dtype=torch.float32)
    net = GrowingMLP(6, 4, [4])
    with torch.no_grad():
        net.layers[0].weight[0, 0] = float("nan")
    ad = make_adaptation(AdaptationSettings())
    with pytest.raises(NonFiniteLossError, match="nan"):
        ad.train(net, ad.make_optimizer(net), x, y)
