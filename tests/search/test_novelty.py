"""Novelty pre-selection in creation (creation.brood, rvm1_plus): a brood is bred, its most novel go to the teacher."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.config.settings import CreationSettings
from selfteach.search.creation import Creation, most_novel
from selfteach.search.genetics import rows_in

LOW, HIGH = torch.zeros(3), torch.ones(3)


def test_most_novel_picks_the_farthest_then_spreads():
    cand = torch.tensor([[0.1, 0, 0], [0.5, 0, 0], [1.0, 0, 0], [0.8, 0, 0], [0.55, 0, 0]])
    known = torch.zeros(1, 3)
    # Farthest from the origin first (1.0), then the one farthest from both (0.5), then 0.8 (0.2 from
    # its nearest, against 0.1 for 0.1 and 0.05 for 0.55).
    assert most_novel(cand, known, 3, LOW, HIGH).tolist() == [2, 1, 3]


def test_most_novel_scales_each_coordinate_by_the_box():
    # In metres the y step is larger, but relative to the box the x step is: x wins.
    cand = torch.tensor([[0.5, 0.0, 0.0], [0.0, 1.0, 0.0]])
    assert most_novel(cand, torch.zeros(1, 3), 1, torch.zeros(3), torch.tensor([1.0, 10.0, 1.0])).tolist() == [0]


def test_most_novel_without_known_points_and_with_few_candidates():
    cand = torch.rand(4, 3, generator=torch.Generator().manual_seed(0))
    picked = most_novel(cand, cand[:0], 10, LOW, HIGH)
    assert sorted(picked.tolist()) == [0, 1, 2, 3]


@pytest.fixture(scope="module")
def task():
    return build_task(compose_settings(["+experiment=smoke", "task.offgrid_targets=0"]))


def _one_round(task, brood, seed=0):
    train = task.space.examples.take(torch.tensor([len(task.space.examples) // 2]))
    creation = Creation(task, CreationSettings(mu=0.3, offspring=4, brood=brood))
    scores = torch.ones(1)
    return creation.round(train, scores, train.inputs, torch.Generator().manual_seed(seed)), train


def test_a_brood_is_bred_but_only_offspring_go_to_the_teacher(task):
    made, train = _one_round(task, brood=100)
    assert made.counts.bred == 100
    assert made.counts.queries <= 4 and made.counts.queries == len(made.examples) + len(made.rejected)
    assert not rows_in(made.examples.inputs, train.inputs).any()


def test_the_brood_sends_farther_children_than_plain_creation(task):
    def mean_distance(brood):
        out = []
        for seed in range(5):
            made, train = _one_round(task, brood, seed)
            positions, _ = task.genomes_to_positions(torch.cat([made.examples.inputs, made.rejected]))
            scale = task.input_code.high - task.input_code.low
            out.append(float(((positions - train.positions) / scale).norm(dim=1).mean()))
        return np.mean(out)

    assert mean_distance(100) > 1.2 * mean_distance(0)


def test_brood_zero_is_the_papers_creation(task):
    made, _ = _one_round(task, brood=0)
    assert made.counts.bred == 4
