"""Selection on hand-made tensors: criticality is eq. 10 and the top λ are taken; random and iGS selection."""

import pytest
import torch

from selfteach.config.settings import SelectionSettings
from selfteach.nets.network import GrowingMLP
from selfteach.search.selection import Selection, criticality, greedy_sampling, select_most_critical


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
