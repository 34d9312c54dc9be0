"""The hand-written gradient of the flat pass (selfteach.nets.backprop) against autograd's, before and after growth."""

import pytest
import torch
from helpers import toy

from selfteach.nets.backprop import FlatMLP
from selfteach.nets.network import GrowingMLP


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
    x, y = toy(12)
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
    x, y = toy(10)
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
    x, y = toy()
    net = GrowingMLP(6, 4, [3], dtype=torch.float64)
    weight = net.layers[0].weight
    flat = FlatMLP(net, x, y)
    flat.theta.add_(1.0)
    flat.write_back()
    assert net.layers[0].weight is weight
    assert torch.equal(flat.forward()[0], net(x))
