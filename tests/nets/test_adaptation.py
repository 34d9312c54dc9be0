"""The converged learner: hand-written gradients, L-BFGS phases, growth on convergence, G for every code."""

import math

import pytest
import torch

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets.adaptation import NoOptimizerState, make_adaptation
from selfteach.nets.backprop import FlatMLP
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP
from selfteach.tasks.codes import vector_code
from selfteach.tasks.metrics import evaluate
from selfteach.tasks.task import Examples, IKTask


def _toy(n=8, inputs=6, seed=0, dtype=torch.float64):
    g = torch.Generator().manual_seed(seed)
    x = (torch.rand(n, inputs, generator=g) > 0.5).to(dtype)
    y = torch.stack([x[:, 0], 1 - x[:, 1], x[:, 2] * x[:, 3], (x[:, 4] + x[:, 5]) / 2], dim=1)
    return x, y


def _autograd(net, x, y, alpha):
    net.zero_grad(set_to_none=True)
    loss = ((y - net(x)) ** 2).sum() + alpha * sum((lin.weight**2).sum() for lin in net.layers)
    loss.backward()
    # FlatMLP's layout: every weight matrix (row-major), then every bias
    grads = [lin.weight.grad.reshape(-1) for lin in net.layers] + [lin.bias.grad for lin in net.layers]
    return loss.item(), torch.cat(grads)


@pytest.mark.parametrize(
    "hidden,act,alpha",
    [
        ([1], "sigmoid", 0.0),
        ([7], "identity", 0.0),
        ([13], "sigmoid", 1e-2),
        ([5, 4], "identity", 1e-3),
        ([3, 6, 2], "sigmoid", 0.0),
    ],
)
def test_hand_written_gradient_equals_autograd(hidden, act, alpha):
    x, y = _toy(12)
    net = GrowingMLP(
        6,
        4,
        hidden,
        generator=torch.Generator().manual_seed(3),
        dtype=torch.float64,
        output_activation=act,
        init_scale=1.0,
    )
    flat = FlatMLP(net, x, y, weight_decay=alpha)
    loss = flat.loss_and_grad()
    ref_loss, ref_grad = _autograd(net, x, y, alpha)
    assert float(loss) == pytest.approx(ref_loss, rel=1e-12)
    assert torch.allclose(flat.grad, ref_grad, rtol=1e-6, atol=1e-12)
    assert (flat.grad - ref_grad).norm() <= 1e-6 * ref_grad.norm()


def test_hand_written_gradient_equals_autograd_after_growth():
    x, y = _toy(10)
    net = GrowingMLP(
        6, 4, [3], generator=torch.Generator().manual_seed(5), dtype=torch.float64, function_preserving=False
    )
    net.grow(4)
    flat = FlatMLP(net, x, y, weight_decay=1e-3)
    flat.loss_and_grad()
    _, ref = _autograd(net, x, y, 1e-3)
    assert (flat.grad - ref).norm() <= 1e-6 * ref.norm()
    assert flat.num_weights == net.num_weights


def test_write_back_moves_theta_into_the_same_parameters():
    x, y = _toy()
    net = GrowingMLP(6, 4, [3], dtype=torch.float64)
    weight = net.layers[0].weight
    flat = FlatMLP(net, x, y)
    flat.theta.add_(1.0)
    flat.write_back()
    assert net.layers[0].weight is weight
    assert torch.equal(flat.forward()[0], net(x))


def test_lbfgs_reaches_the_precision_with_far_fewer_evaluations_than_sgd():
    x, y = _toy(16)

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
    x, y = _toy(16)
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
    x, y = _toy(16)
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
    x, y = _toy(16)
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


def test_growth_stops_when_more_units_no_longer_help():
    x, y = _toy(16)
    y = torch.rand(16, 4, generator=torch.Generator().manual_seed(9), dtype=torch.float64) * 0.01 + 0.5
    y[:, 0] = torch.rand(16, generator=torch.Generator().manual_seed(2), dtype=torch.float64)  # noise: the inputs
    x[:, :] = 1.0  # say nothing about y, so no number of units fits it
    net = GrowingMLP(6, 4, [1], max_hidden=200, generator=torch.Generator().manual_seed(0), dtype=torch.float64)
    ad = make_adaptation(
        AdaptationSettings(optimizer="lbfgs", precision=0.01, max_iterations=20000, stop_at_precision=False)
    )
    res = ad.train(net, ad.make_optimizer(net), x, y, Development(DevelopmentSettings(nu=5, min_gain=0.05)))
    assert len(res.grown) == 1 and net.hidden_sizes == [6]  # the first stage did not help: no second


def test_relative_eq9_fires_on_a_slowly_falling_error_where_the_absolute_test_does_not():
    absolute = Development(DevelopmentSettings(interval=10, tolerance=1e-4))
    relative = Development(DevelopmentSettings(interval=10, tolerance=1e-2, criterion="relative"))
    fired_abs = fired_rel = False
    error = 100.0
    for _ in range(20):
        error *= 0.999  # falls by 0.1 % per Δt: ΔE_avg = 0.1 per unit, far above 1e-4
        fired_abs |= absolute.observe(error, 1, 1)
        fired_rel |= relative.observe(error, 1, 1)
    assert not fired_abs and fired_rel


class _FixedOutputs(torch.nn.Module):
    def __init__(self, outputs):
        super().__init__()
        self.outputs = outputs

    def forward(self, x):
        return self.outputs


class _Teacher:
    @staticmethod
    def forward(angles):
        return torch.cat([angles[:, :2], angles[:, 2:].sum(dim=1, keepdim=True)], dim=1)


class _Task:
    metric_names = IKTask.metric_names
    metrics = IKTask.metrics  # the arm's metrics, on a hand-made code and teacher

    def __init__(self, code):
        self.output_code = code
        self.teacher = _Teacher()

    def decode_angles(self, outputs):
        return self.output_code.decode(outputs)


@pytest.mark.parametrize("kind,units", [("binary", 3), ("gray", 3), ("thermometer", 6), ("real", 1)])
def test_g_counts_every_decoded_angle_within_half_a_level(kind, units):
    levels = 7 if kind in ("thermometer", "real") else 8
    code = vector_code(
        kind, units, [0.0] * 4, [float(levels - 1)] * 4, levels=None if kind == "thermometer" else levels
    )
    # angles in level units: one level = 1.0, so half a level is 0.5
    true = torch.tensor(
        [[2.0, 3.0, 1.0, 4.0], [2.0, 3.0, 1.0, 4.0], [2.2, 3.0, 1.0, 4.0], [5.0, 0.0, 6.0, 1.0]], dtype=torch.float64
    )
    predicted = true.clone()
    predicted[1, 2] += 1.0  # one angle a whole level off: wrong
    predicted[2, 0] = 2.0  # 0.2 of a level off: right
    outputs = code.encode(predicted)
    if kind in ("thermometer", "real"):
        predicted[3, 1] += 0.45  # real-valued outputs: 0.45 of a level off is still right ...
        outputs = code.encode(predicted)
        outputs[0, 0:units] = code.encode(torch.tensor([[2.6, 3.0, 1.0, 4.0]], dtype=torch.float64))[0, :units]
        # ... and 0.6 of a level off (row 0, first angle) is wrong
        expected = [0.0, 0.0, 1.0, 1.0]
    else:
        expected = [1.0, 0.0, 1.0, 1.0]
    examples = Examples(
        positions=_Teacher.forward(true), values=true, inputs=torch.zeros(4, 1), targets=code.encode(true)
    )
    got = evaluate(_FixedOutputs(outputs), examples, _Task(code))
    assert got["G"] == pytest.approx(sum(expected) / 4)
    # each example alone: which of them count as right
    for i, want in enumerate(expected):
        one = Examples(examples.positions[i : i + 1], true[i : i + 1], torch.zeros(1, 1), examples.targets[i : i + 1])
        assert evaluate(_FixedOutputs(outputs[i : i + 1]), one, _Task(code))["G"] == want, (kind, i)


def test_lbfgs_stops_once_d_is_fitted_exactly():
    x, y = _toy(16)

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
