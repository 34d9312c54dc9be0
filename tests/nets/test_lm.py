"""Levenberg-Marquardt (adaptation.optimizer=lm): its Jacobian, its minima, its stop reasons, its phases."""

import json
import subprocess
import sys

import pytest
import torch
from helpers import ROOT

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets import lm as lm_module
from selfteach.nets.adaptation import NoOptimizerState, make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.development import Development
from selfteach.nets.ensemble import GrowingEnsemble
from selfteach.nets.lm import LevenbergMarquardt
from selfteach.nets.network import GrowingMLP


def _data(n, n_in, n_out, seed=0):
    g = torch.Generator().manual_seed(seed)
    return torch.randn(n, n_in, generator=g, dtype=torch.float64), torch.randn(
        n, n_out, generator=g, dtype=torch.float64
    )


def _flat(sizes, members=1, n=9, identity=True, weights=False, alpha=1e-2, seed=0):
    x, y = _data(n, sizes[0], sizes[-1], seed)
    c = (
        torch.poisson(torch.ones(members, n), generator=torch.Generator().manual_seed(seed)).double()
        if weights
        else None
    )
    flat = FlatMLP.batched(sizes, members, x, y, alpha, example_weights=c, identity_output=identity)
    flat.initialise(0.7, torch.Generator().manual_seed(seed + 1))
    return flat


def _residuals(flat, theta):
    """√c (f − y) per member by autograd's ops, from a θ in FlatMLP's layout: (K, N, O)."""
    weights, biases = flat._views(theta)
    a = flat.inputs.unsqueeze(0).expand(flat.members, -1, -1)
    for layer, (w, b) in enumerate(zip(weights, biases)):
        a = a @ w.transpose(1, 2) + b.unsqueeze(1)
        if layer < len(weights) - 1 or not flat.identity_output:
            a = torch.sigmoid(a)
    r = a - flat.targets
    return r if flat.example_weights is None else r * flat.example_weights.sqrt()


@pytest.mark.parametrize(
    "sizes,members,identity,weights",
    [
        ([3, 5, 4], 1, True, False),
        ([3, 6, 2], 3, False, True),
        ([2, 4, 3, 2], 2, True, False),
        ([4, 7, 1], 1, False, True),
    ],
)
def test_the_jacobian_is_autograd_s(sizes, members, identity, weights):
    flat = _flat(sizes, members, identity=identity, weights=weights)
    lm = LevenbergMarquardt(flat)
    lm._evaluate()
    lm._jacobian()
    ref = torch.autograd.functional.jacobian(lambda t: _residuals(flat, t), flat.theta.clone())  # (K, N, O, θ)
    for k in range(members):
        assert torch.allclose(lm.jac[k], ref[k][..., lm.index[k]], rtol=1e-10, atol=1e-13), k


@pytest.mark.parametrize("n", [40, 6])  # more residuals than weights (normal equations) and fewer (Woodbury)
def test_it_reaches_a_stationary_point_of_the_penalised_objective(n):
    flat = _flat([3, 8, 2], n=n, alpha=1e-2)
    lm = LevenbergMarquardt(flat)
    assert lm.dual == (n * 2 < lm.n)
    start = float(flat.loss_and_grad())
    res = lm.minimize(500, check_every=5, rtol=1e-12)
    final = float(flat.loss_and_grad())  # the objective and gradient at the θ it left
    assert res.loss == pytest.approx(final, rel=1e-12)  # the reported F is the left point's
    assert final < 0.5 * start
    assert flat.grad.norm() < 1e-6 * (1.0 + final), (res, flat.grad.norm())


def test_members_are_minimised_independently():
    together = _flat([3, 6, 2], members=3, weights=True, n=20)
    alone = []
    for k in range(3):  # member k on its own: the same data, weights and initial θ
        one = FlatMLP.batched(
            [3, 6, 2],
            1,
            together.inputs,
            together.targets,
            1e-2,
            example_weights=together.example_weights[k, :, 0][None],
        )
        for w_one, w_all, b_one, b_all in zip(one.weights, together.weights, one.biases, together.biases):
            w_one[0].copy_(w_all[k])
            b_one[0].copy_(b_all[k])
        alone.append((one, LevenbergMarquardt(one).minimize(30, check_every=30, rtol=0.0)))
    res = LevenbergMarquardt(together).minimize(30, check_every=30, rtol=0.0)
    # each member took its own steps with its own damping (up to the rounding of batched products)
    assert res.loss == pytest.approx(sum(r.loss for _, r in alone), rel=1e-8)
    for k, (one, _) in enumerate(alone):
        for w_one, w_all in zip(one.weights, together.weights):
            assert torch.allclose(w_one[0], w_all[k], rtol=1e-6, atol=1e-6), k


def test_every_stop_reason_on_purpose():
    def fresh():
        return _flat([3, 6, 2], n=30)

    assert LevenbergMarquardt(fresh()).minimize(1, check_every=5).reason == "iterations"
    assert LevenbergMarquardt(fresh()).minimize(100, max_eval=2, check_every=5).reason == "evaluations"
    assert LevenbergMarquardt(fresh()).minimize(100, check_every=1, rtol=0.5).reason == "converged"
    res = LevenbergMarquardt(fresh()).minimize(100, check_every=3, check=lambda it, f: "precision" if it == 3 else None)
    assert (res.reason, res.iterations) == ("precision", 3)
    exact = fresh()  # the targets are the net's own outputs and α = 0: F = 0, nothing lower exists
    exact.weight_decay = 0.0
    exact.targets.copy_(exact.forward()[0])
    exact.targets_k = exact.targets.unsqueeze(0)
    res = LevenbergMarquardt(exact).minimize(100, check_every=5)
    assert res.reason == "no_descent" and res.iterations == 0 and res.loss == 0.0


def test_every_stop_leaves_the_best_point_in_theta_and_in_the_pass():
    previous = float("inf")
    for max_eval in range(2, 16):  # the budget ends the run anywhere, rejected trials included
        flat = _flat([3, 6, 2], members=2, n=30, weights=True)
        res = LevenbergMarquardt(flat).minimize(100, max_eval, check_every=5, rtol=0.0)
        kept = flat.residual.clone()
        assert res.loss == pytest.approx(float(flat.loss_and_grad()), rel=1e-12)  # F of the θ it left
        assert torch.equal(kept, flat.residual), max_eval  # the pass held that θ's evaluation
        assert res.loss <= previous, max_eval  # a larger budget never ends at a worse point
        previous = res.loss


def _toy(n=16, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = (torch.rand(n, 6, generator=g) > 0.5).double()
    y = torch.stack([x[:, 0], 1 - x[:, 1], x[:, 2] * x[:, 3], (x[:, 4] + x[:, 5]) / 2], dim=1)
    return x, y


def test_an_lm_phase_fits_where_the_untrained_net_does_not_and_grows_on_convergence():
    x, y = _toy()
    net = GrowingMLP(
        6,
        4,
        [1],
        max_hidden=31,
        generator=torch.Generator().manual_seed(0),
        dtype=torch.float64,
        output_activation="identity",
    )
    before = (net(x).detach() - y).abs().max().item()
    ad = make_adaptation(
        AdaptationSettings(
            optimizer="lm", precision=0.05, max_iterations=2000, stop_at_precision=False, atol=1e-3, check_every=5
        )
    )
    assert isinstance(ad.make_optimizer(net), NoOptimizerState)
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5)))
    assert before > 0.4
    assert res.grown, "a 1-unit net cannot fit this set to 0.05: it must grow"
    assert res.reached and (net(x).detach() - y).abs().max().item() <= 0.05  # written back into the network
    assert res.iterations < 200
    # T: every trial evaluation and every Jacobian is one pass over D (at the size the net had then)
    assert res.weight_updates >= (res.epochs + res.iterations) * len(x) * 4 * 10


def test_an_ensemble_phase_trains_every_member():
    x, y = _toy(20)
    nets = [
        GrowingMLP(
            6, 4, [6], generator=torch.Generator().manual_seed(s), dtype=torch.float64, output_activation="identity"
        )
        for s in range(3)
    ]
    ens = GrowingEnsemble(nets)
    ad = make_adaptation(
        AdaptationSettings(
            optimizer="lm", precision=0.05, max_iterations=2000, stop_at_precision=False, atol=1e-4, check_every=5
        )
    )
    res = ad.train(ens, ad.make_optimizer(ens), x, y)
    assert res.converged and res.max_unit_error <= 0.05
    for net in ens.members:
        assert (net(x).detach() - y).abs().max().item() <= 0.05


def test_a_jacobian_too_large_is_refused_with_its_size(monkeypatch):
    flat = _flat([3, 6, 2], members=2, n=30)  # J: 2 x 30 x 2 x 38 doubles = 36,480 bytes
    monkeypatch.setattr(lm_module, "MAX_JACOBIAN_BYTES", 36_479)
    with pytest.raises(
        ValueError, match=r"Jacobian would take .*2 member\(s\) x 30 examples x 2 outputs x 38 weights.*lbfgs"
    ):
        LevenbergMarquardt(flat)
    monkeypatch.setattr(lm_module, "MAX_JACOBIAN_BYTES", 36_480)
    LevenbergMarquardt(flat)  # exactly at the limit: allowed


@pytest.mark.slow
def test_the_levenberg_marquardt_probe_reaches_sklearn_s_objective_in_few_iterations(tmp_path):
    pytest.importorskip("sklearn")
    out = tmp_path / "lm.json"
    subprocess.run([sys.executable, str(ROOT / "probes" / "probe_lm.py"), "--quick", "--json", str(out)], check=True)
    (row,) = json.loads(out.read_text())
    assert row["lm_reached"] == 1 and row["lbfgs_reached"] == 1
    # a Gauss-Newton step with the right Jacobian needs tens of iterations where L-BFGS needs a thousand
    assert 0 < row["lm_iterations"] < row["lbfgs_iterations"] / 10
