"""Momentum SGD's own step (selfteach.nets.adaptation): bit for bit what ``torch.optim.SGD.step`` does, through
growth, with full batches and mini-batches; any other optimizer keeps torch's step."""

import pytest
import torch
from helpers import toy

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings
from selfteach.nets import adaptation as adaptation_module
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP


def _torch_step(optimizer):
    return optimizer.step, lambda: optimizer.zero_grad(set_to_none=True)


def _phase(monkeypatch, steps, batch_size, optimizer="sgd"):
    """One phase that grows twice: the net's weights, the optimizer's state and the result."""
    if steps is not None:
        monkeypatch.setattr(adaptation_module, "_optimizer_step", steps)
    x, y = toy(24)
    y = torch.rand(24, 4, generator=torch.Generator().manual_seed(9))  # not fitted by h=1: it grows
    net = GrowingMLP(6, 4, [1], max_hidden=9, generator=torch.Generator().manual_seed(1))
    sgd = make_adaptation(
        AdaptationSettings(
            optimizer=optimizer,
            learning_rate=0.5,
            momentum=0.9,
            batch_size=batch_size,
            precision=0.01,
            max_iterations=400,
        ),
        generator=torch.Generator().manual_seed(3),
    )
    grow = Development(DevelopmentSettings(nu=4, interval=50, tolerance=1.0))
    opt = sgd.make_optimizer(net)
    result = sgd.train(net, opt, x, y, development=grow)
    state = [opt.state[p].get("momentum_buffer", opt.state[p].get("exp_avg")) for p in net.parameters()]
    return [p.detach().clone() for p in net.parameters()], state, result


@pytest.mark.parametrize("batch_size", [0, 5])
def test_the_momentum_step_is_torchs_bit_for_bit(monkeypatch, batch_size):
    ours = _phase(monkeypatch, None, batch_size)
    with monkeypatch.context() as m:
        theirs = _phase(m, _torch_step, batch_size)
    assert len(ours[2].grown) == len(theirs[2].grown) >= 1  # the net grew: the buffers were padded
    for mine, ref in zip(ours[0] + ours[1], theirs[0] + theirs[1], strict=True):
        assert mine.shape == ref.shape and torch.equal(mine, ref)
    assert (ours[2].epochs, ours[2].weight_updates, ours[2].error) == (
        theirs[2].epochs,
        theirs[2].weight_updates,
        theirs[2].error,
    )


def test_other_optimizers_keep_torchs_step():
    net = GrowingMLP(6, 4, [3], generator=torch.Generator().manual_seed(1))
    adam = torch.optim.Adam(net.parameters())
    step, _ = adaptation_module._optimizer_step(adam)
    assert step == adam.step
    nesterov = torch.optim.SGD(net.parameters(), lr=0.1, momentum=0.9, nesterov=True)
    assert adaptation_module._optimizer_step(nesterov)[0] == nesterov.step
    plain = torch.optim.SGD(net.parameters(), lr=0.1, momentum=0.9)
    assert adaptation_module._optimizer_step(plain)[0] != plain.step
