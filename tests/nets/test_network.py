"""Tests of GrowingMLP: growing in place keeps the function, the weights and the optimizer's state."""

import io

import pytest
import torch

from selfteach.nets.network import GrowingMLP


def make(hidden=(3,), seed=0, **kwargs):
    return GrowingMLP(4, 2, hidden=hidden, generator=torch.Generator().manual_seed(seed), **kwargs)


def inputs(n=16, seed=1):
    return torch.rand(n, 4, generator=torch.Generator().manual_seed(seed))


def test_forward_shape_and_range():
    y = make()(inputs())
    assert y.shape == (16, 2)
    assert ((y > 0) & (y < 1)).all()


def test_initial_weights_within_init_scale():
    net = make(init_scale=0.25)
    for p in net.parameters():
        assert p.abs().max() <= 0.25
    assert max(p.abs().max() for p in net.parameters()) > 0.1


@pytest.mark.parametrize("hidden, layer", [((3,), 0), ((3, 2), 0), ((3, 2), 1)])
def test_grow_preserves_outputs_and_old_weights(hidden, layer):
    net = make(hidden)
    x = inputs()
    before = net(x).detach()
    old = {k: v.clone() for k, v in net.state_dict().items()}
    linears = list(net.layers)

    assert net.grow(2, layer=layer) == 2

    assert torch.equal(net(x).detach(), before)
    assert all(a is b for a, b in zip(net.layers, linears))
    expected = list(hidden)
    expected[layer] += 2
    assert net.hidden_sizes == expected
    for k, v in net.state_dict().items():
        if v.ndim == 2:
            assert torch.equal(v[: old[k].shape[0], : old[k].shape[1]], old[k]), k
        else:
            assert torch.equal(v[: old[k].shape[0]], old[k]), k
    into, out_of = net.layers[layer], net.layers[layer + 1]
    assert into.out_features == expected[layer] and out_of.in_features == expected[layer]
    assert torch.count_nonzero(into.weight[-2:]) > 0
    assert torch.equal(out_of.weight[:, -2:], torch.zeros_like(out_of.weight[:, -2:]))
    assert into.weight[-2:].abs().max() <= net.new_unit_scale


def test_num_weights_counts_weights_and_biases():
    net = make((3, 2))
    assert net.num_weights == (4 * 3 + 3) + (3 * 2 + 2) + (2 * 2 + 2)
    net.grow(5, layer=0)
    assert net.num_weights == (4 * 8 + 8) + (8 * 2 + 2) + (2 * 2 + 2)


def test_cap_is_respected():
    net = make((3,), max_hidden=6)
    assert net.can_grow()
    assert net.grow(2) == 2
    assert net.grow(5) == 1
    assert net.hidden_sizes == [6]
    assert not net.can_grow()
    assert net.grow(1) == 0
    assert net.hidden_sizes == [6]


def test_not_function_preserving_changes_outputs():
    net = make(function_preserving=False)
    x = inputs()
    before = net(x).detach()
    net.grow(2)
    assert not torch.allclose(net(x).detach(), before)
    assert torch.count_nonzero(net.layers[1].weight[:, -2:]) > 0


def test_same_seed_same_network_and_growth():
    a, b, c = make(seed=3), make(seed=3), make(seed=4)
    a.grow(3)
    b.grow(3)
    for (ka, va), (kb, vb) in zip(a.state_dict().items(), b.state_dict().items()):
        assert ka == kb and torch.equal(va, vb)
    assert not torch.equal(a.layers[0].weight[:3], c.layers[0].weight)


def toy_task():
    x = inputs(32, seed=5)
    y = torch.stack([(x[:, 0] > x[:, 1]).float(), (x[:, 2] + x[:, 3] > 1).float()], dim=1)
    return x, y


def sgd_steps(net, opt, x, y, steps):
    losses = []
    for _ in range(steps):
        opt.zero_grad()
        loss = ((net(x) - y) ** 2).mean()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    return losses


def test_grow_with_sgd_keeps_momentum_and_tracks_new_parameters():
    net = make((2,))
    x, y = toy_task()
    opt = torch.optim.SGD(net.parameters(), lr=0.5, momentum=0.9)
    sgd_steps(net, opt, x, y, 3)
    old_params = list(net.parameters())
    buffers = [opt.state[p]["momentum_buffer"].clone() for p in old_params]

    net.grow(3, optimizer=opt)

    new_params = list(net.parameters())
    tracked = opt.param_groups[0]["params"]
    assert len(tracked) == len(new_params) and all(a is b for a, b in zip(tracked, new_params))
    new_ids = {id(p) for p in new_params}
    replaced = [p for p in old_params if id(p) not in new_ids]
    assert len(replaced) == 3 and all(p not in opt.state for p in replaced)
    w_in, b_in, w_out = net.layers[0].weight, net.layers[0].bias, net.layers[1].weight
    # parameters() order: w_in, b_in, w_out, b_out
    buf = [opt.state[p]["momentum_buffer"] for p in new_params]
    assert torch.equal(buf[0][:2], buffers[0]) and torch.equal(buf[0][2:], torch.zeros(3, 4))
    assert torch.equal(buf[1][:2], buffers[1]) and torch.equal(buf[1][2:], torch.zeros(3))
    assert torch.equal(buf[2][:, :2], buffers[2]) and torch.equal(buf[2][:, 2:], torch.zeros(2, 3))
    assert torch.equal(buf[3], buffers[3])
    assert buffers[0].abs().sum() > 0  # the check above would be vacuous on a zero buffer

    new_out_block = w_out[:, 2:].detach().clone()
    losses = sgd_steps(net, opt, x, y, 1)
    assert not torch.equal(w_out[:, 2:], new_out_block)
    assert w_in.grad is not None and w_in.grad.shape == (5, 4) and b_in.grad.shape == (5,)
    losses += sgd_steps(net, opt, x, y, 30)
    assert losses[-1] < losses[0] - 0.01


def test_grow_with_optimizer_before_any_step():
    net = make((2,))
    opt = torch.optim.SGD(net.parameters(), lr=0.1, momentum=0.9)
    net.grow(1, optimizer=opt)
    assert all(a is b for a, b in zip(opt.param_groups[0]["params"], net.parameters()))
    x, y = toy_task()
    sgd_steps(net, opt, x, y, 2)
    assert opt.state[net.layers[0].weight]["momentum_buffer"].shape == (3, 4)


def test_grow_with_adam_pads_tensor_state_and_keeps_step():
    net = make((2,))
    x, y = toy_task()
    opt = torch.optim.Adam(net.parameters(), lr=0.01)
    sgd_steps(net, opt, x, y, 2)
    w_out = net.layers[1].weight
    old = {k: v.clone() for k, v in opt.state[w_out].items()}

    net.grow(2, optimizer=opt)

    state = opt.state[net.layers[1].weight]
    for key in ("exp_avg", "exp_avg_sq"):
        assert state[key].shape == (2, 4)
        assert torch.equal(state[key][:, :2], old[key])
        assert torch.equal(state[key][:, 2:], torch.zeros(2, 2))
    assert torch.equal(state["step"], old["step"])
    sgd_steps(net, opt, x, y, 1)  # must not raise on shapes


def test_state_round_trip_of_grown_network():
    net = make((3, 2), max_hidden=9)
    net.grow(4, layer=0)
    net.grow(1, layer=1)
    buffer = io.BytesIO()
    torch.save(net.state(), buffer)
    buffer.seek(0)
    rebuilt = GrowingMLP.from_state(torch.load(buffer, weights_only=True))
    x = inputs()
    assert rebuilt.hidden_sizes == [7, 3]
    assert rebuilt.max_hidden == 9
    assert torch.equal(rebuilt(x), net(x))


def test_from_state_does_not_advance_callers_generator():
    g = torch.Generator().manual_seed(7)
    expected = torch.Generator().manual_seed(7)
    rebuilt = GrowingMLP.from_state(make().state(), generator=g)
    assert rebuilt.generator is g
    assert torch.equal(torch.rand(3, generator=g), torch.rand(3, generator=expected))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(in_features=0), "in_features"),
        (dict(out_features=0), "out_features"),
        (dict(hidden=(3, 0)), "hidden"),
        (dict(hidden=()), "hidden"),
        (dict(hidden=(4,), max_hidden=3), "max_hidden"),
    ],
)
def test_bad_constructor_args_raise(kwargs, name):
    args = dict(in_features=4, out_features=2) | kwargs
    with pytest.raises(ValueError, match=name):
        GrowingMLP(**args)


def test_bad_grow_args_raise():
    net = make((3,))
    with pytest.raises(ValueError, match="n=0"):
        net.grow(0)
    with pytest.raises(ValueError, match="layer"):
        net.grow(1, layer=1)
    with pytest.raises(ValueError, match="layer"):
        net.can_grow(-1)
    assert net.hidden_sizes == [3]
