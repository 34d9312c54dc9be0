"""Per-member L-BFGS (adaptation.member_histories): K drivers over one batched pass are K single-net fits."""

import pytest
import torch
from helpers import LBFGS, records, tiny

from selfteach.config.settings import AdaptationSettings, ExperimentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.ensemble import GrowingEnsemble
from selfteach.nets.lbfgs import LBFGS as Driver
from selfteach.nets.members import MemberLBFGS, combined_reason
from selfteach.run.experiment import run_experiment


def _data(n=40, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(n, 3, generator=g, dtype=torch.float64) * 2 - 1
    y = torch.stack([torch.sin(2 * x[:, 0]) * x[:, 1], torch.cos(x[:, 2] + x[:, 0])], dim=1)
    return x, y


def _members(k=3, sizes=(3, 8, 2), alpha=1e-3, weights=False):
    x, y = _data()
    c = (
        torch.poisson(torch.ones(k, x.shape[0]), generator=torch.Generator().manual_seed(5)).double()
        if weights
        else None
    )
    flat = FlatMLP.batched(list(sizes), k, x, y, alpha, example_weights=c)
    flat.initialise(0.7, torch.Generator().manual_seed(1))
    return flat, x, y, c


def _single(flat, k, x, y, c):
    """Member k of ``flat`` as a single net of its own, with its own weights on the examples."""
    one = FlatMLP.batched(flat.sizes, 1, x, y, flat.weight_decay, example_weights=None if c is None else c[k : k + 1])
    one.theta.copy_(flat.theta[flat.member_index()[k]])
    return one


@pytest.mark.parametrize("weights", [False, True])
def test_each_member_follows_the_iterates_of_its_own_single_net_fit(weights):
    """K drivers over one batched pass reach, per member, the point K separate fits reach (same iterations,
    same stop, θ equal up to the rounding of batched against 2-D products)."""
    flat, x, y, c = _members(weights=weights)
    singles = [_single(flat, k, x, y, c) for k in range(flat.members)]
    together = MemberLBFGS(flat).minimize(20, rtol=1e-9)  # rounding drifts apart later (1e-8 by 60)
    index = flat.member_index()
    for k, one in enumerate(singles):
        alone = Driver(one.theta, one.grad, one.loss_and_grad).minimize(20, rtol=1e-9)
        mine = together.members[k]
        assert (mine.iterations, mine.reason) == (alone.iterations, alone.reason)
        assert mine.evaluations == alone.evaluations
        assert mine.loss == pytest.approx(alone.loss, rel=1e-11)
        assert torch.allclose(flat.theta[index[k]], one.theta, rtol=0, atol=1e-10)
    assert together.evaluations == max(m.evaluations for m in together.members)
    assert together.iterations == max(m.iterations for m in together.members)
    assert together.loss == pytest.approx(sum(m.loss for m in together.members))


def test_the_pass_ends_holding_every_members_accepted_point():
    flat, *_ = _members()
    fit = MemberLBFGS(flat).minimize(40)
    held = flat.outputs.clone()
    loss = float(flat.loss_and_grad())
    assert torch.equal(flat.outputs, held)
    assert loss == pytest.approx(fit.loss, rel=1e-12)


def test_each_member_stops_for_its_own_reason():
    """Member 1's own test stops it at iteration 25; the others run to the iteration budget; the phase
    reports the budget (not converged, so it cannot grow)."""
    flat, *_ = _members()

    def check(member, iteration, loss):
        return "precision" if member == 1 and iteration >= 25 else None

    fit = MemberLBFGS(flat).minimize(50, rtol=0.0, check=check)
    reasons = [m.reason for m in fit.members]
    assert reasons == ["iterations", "precision", "iterations"]
    assert [m.iterations for m in fit.members] == [50, 25, 50]
    assert fit.reason == "iterations" and not fit.converged


@pytest.mark.parametrize(
    "reasons,expected",
    [
        (["converged", "iterations", "fitted"], "iterations"),
        (["converged", "evaluations"], "evaluations"),
        (["precision", "precision"], "precision"),
        (["precision", "no_descent", "converged"], "no_descent"),
        (["fitted", "converged"], "fitted"),
    ],
)
def test_the_phase_reason_is_a_spent_budget_first_then_all_precision_then_a_convergence(reasons, expected):
    assert combined_reason(reasons) == expected


def test_one_member_is_refused():
    flat = FlatMLP.batched([3, 4, 2], 1, *_data())
    with pytest.raises(ValueError, match="K >= 2"):
        MemberLBFGS(flat)


def _ensemble():
    return GrowingEnsemble.build(
        3,
        3,
        2,
        hidden=[8],
        generator=torch.Generator().manual_seed(2),
        member_generator=torch.Generator().manual_seed(3),
        dtype=torch.float64,
        output_activation="identity",
    )


def _phase(member_histories):
    ens = _ensemble()
    x, y = _data()
    settings = AdaptationSettings(
        optimizer="lbfgs", batch_size=0, max_iterations=400, stop_at_precision=False, member_histories=member_histories
    )
    adaptation = make_adaptation(settings)
    return adaptation.train(ens, adaptation.make_optimizer(ens), x, y)


def test_an_ensemble_phase_with_member_histories_fits_d_as_one_shared_driver_does():
    """Both drivers fit D to a small fraction of where they start (an ensemble's resume with member histories,
    the default, is tests/nets/test_ensemble.py's)."""
    x, y = _data()
    with torch.no_grad():
        start = float(((_ensemble()(x) - y) ** 2).sum())
    own, shared = _phase(True), _phase(False)
    assert own.error < 0.02 * start and shared.error < 0.02 * start
    assert own.iterations > 0 and own.stop_reason in ("iterations", "converged", "fitted", "no_descent")


def test_an_ensemble_run_with_member_histories_resumed_is_bit_identical(tmp_path):
    settings = {**LBFGS, "network__members": 3, "adaptation__member_histories": True, "adaptation__max_iterations": 200}
    through = tmp_path / "through"
    run_experiment(tiny(4, **settings), through)
    run = tmp_path / "halves"
    run_experiment(tiny(2, **settings), run)
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 4
    run_experiment(again, run)
    assert records(run) == records(through)
