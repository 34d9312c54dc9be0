"""Adaptation, development and selection on hand-made tensors."""

import pytest
import torch

from selfteach.config.settings import AdaptationSettings, DevelopmentSettings, SelectionSettings
from selfteach.nets.adaptation import NonFiniteLossError, make_adaptation
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP
from selfteach.search.selection import Selection, criticality, greedy_sampling, select_most_critical


def test_development_follows_eq9_by_hand():
    dev = Development(DevelopmentSettings(nu=5, interval=10, tolerance=0.01))
    n, o = 2, 5  # N·O = 10
    assert dev.observe(10.0, n, o) is False  # first test only records E
    assert dev.observe(6.0, n, o) is False  # ΔE = 4, ΔE_sum = 4, ΔE_avg = 0.4
    assert dev.delta_sum == pytest.approx(4.0) and dev.delta_avg == pytest.approx(0.4)
    assert dev.observe(5.0, n, o) is False  # ΔE = 1, ΔE_sum = 1 + 2 = 3, avg 0.3
    assert dev.delta_sum == pytest.approx(3.0)
    # ΔE = 0 from here: ΔE_sum halves, 1.5, 0.75, 0.375, 0.1875 (ΔE_avg 0.15 ... 0.01875, all >= 0.01) ...
    assert [dev.observe(5.0, n, o) for _ in range(4)] == [False, False, False, False]
    assert dev.delta_avg == pytest.approx(0.01875)
    assert dev.observe(5.0, n, o) is True  # ... 0.09375 -> ΔE_avg 0.009375 < 0.01: stalled, grow
    assert dev.delta_avg == pytest.approx(0.009375)
    assert dev.due(20) and not dev.due(15) and not dev.due(0)
    # the relative criterion compares ΔE_avg with tolerance x E_avg = 0.01 x 5 / 10 = 0.005 instead: not yet
    rel = Development(DevelopmentSettings(nu=5, interval=10, tolerance=0.01, criterion="relative"))
    assert [rel.observe(e, n, o) for e in (10.0, 6.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0)] == [False] * 7 + [False]
    assert rel.observe(5.0, n, o) is True  # ΔE_avg 0.0046875 < 0.005


def _toy(n=8, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = (torch.rand(n, 6, generator=g) > 0.5).float()
    y = torch.stack([x[:, 0], 1 - x[:, 1], x[:, 2] * x[:, 3], (x[:, 4] + x[:, 5]) / 2], dim=1)
    return x, y


@pytest.mark.parametrize("optimizer,lr,batch", [("sgd", 1.0, 0), ("sgd", 0.5, 1), ("sgd", 1.0, 3), ("adam", 0.05, 0)])
def test_adaptation_reaches_precision_and_counts_T(optimizer, lr, batch):
    x, y = _toy()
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
    x, y = _toy(16)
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
    x, y = _toy()
    net = GrowingMLP(6, 4, [4])
    with torch.no_grad():
        net.layers[0].weight[0, 0] = float("nan")
    ad = make_adaptation(AdaptationSettings())
    with pytest.raises(NonFiniteLossError, match="nan"):
        ad.train(net, ad.make_optimizer(net), x, y)


def test_criticality_is_eq10_and_selection_takes_top_lambda():
    net = GrowingMLP(2, 3, [2])
    x = torch.rand(5, 2)
    with torch.no_grad():
        out = net(x)
    y = out.clone()
    y[1, 0] += 0.9  # most critical: 0.81 / 3
    y[3, 2] -= 0.6  # second: 0.36 / 3
    y[4, 1] += 0.3  # third
    e = criticality(net, x, y)
    assert e[1] == pytest.approx(0.81 / 3, abs=1e-6) and e[0] == pytest.approx(0.0, abs=1e-9)
    assert select_most_critical(e, 2).tolist() == [1, 3]
    assert select_most_critical(e, 10).tolist()[:3] == [1, 3, 4]
    assert select_most_critical(torch.zeros(4), 2).tolist() == [0, 1]  # ties: earlier first


def test_random_and_igs_selection():
    g = torch.Generator().manual_seed(0)
    sel = Selection(SelectionSettings(3, "random"))
    picked = sel.choose(
        GrowingMLP(2, 1, [1]), torch.rand(10, 2), torch.rand(10, 1), torch.rand(2, 2), torch.rand(2, 1), g
    )
    assert len(set(picked.tolist())) == 3
    # iGS picks the candidate farthest from D in input x output first, then spreads out
    cand_x = torch.tensor([[0.0], [1.0], [0.3], [0.8]])
    cand_f = cand_x.clone()
    train_x, train_y = torch.tensor([[0.0]]), torch.tensor([[0.0]])
    assert greedy_sampling(cand_x, cand_f, train_x, train_y, 2).tolist() == [1, 2]
    assert Selection(SelectionSettings(2)).needs_labels and not Selection(SelectionSettings(2, "igs")).needs_labels
