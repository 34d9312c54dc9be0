"""The start region (creation.start, creation.widen): the brood starts in the box shrunk about the labelled
inputs' centroid and widens with the known inputs to the whole box."""

from __future__ import annotations

import pytest
import torch

from selfteach.build import build_learner
from selfteach.cli import compose_settings
from selfteach.search.counts import CreationCounts

REAL = ["+experiment=rvm1_realgenes", "task.offgrid_targets=0", "creation.immigrants=400", "creation.brood=200"]


@pytest.fixture(scope="module")
def learner():
    return build_learner(compose_settings([*REAL, "creation.start=0.4", "creation.widen=100"]))


def _brood_genes(learner, known_rows):
    creation, task = learner.creation, learner.task
    train = learner.training_set
    extra = creation.random_genomes(known_rows, torch.Generator().manual_seed(7))
    known = torch.cat([train.inputs, task.encode_positions(creation.genes_to_positions(extra)[0])])
    positions, _ = creation.fresh_children(train, torch.ones(len(train)), known, learner.generator, CreationCounts())
    centre = creation.positions_to_genes(train.positions).mean(dim=0)
    # positions come back in the task's dtype (float32): the region's edges within its rounding
    return creation.positions_to_genes(positions), centre, known.shape[0]


def test_the_brood_starts_in_the_box_shrunk_about_the_labelled_centroid(learner):
    genes, centre, known = _brood_genes(learner, 0)
    share = 0.4 + 0.6 * known / 100
    low, high = centre * (1 - share), centre + share * (1 - centre)
    assert genes.shape[0] > 300
    assert ((genes >= low - 1e-6) & (genes <= high + 1e-6)).all()
    # the immigrants fill the region: each gene's spread nearly its width
    assert ((genes.max(dim=0).values - genes.min(dim=0).values) > 0.9 * (high - low)).all()


def test_the_region_widens_with_the_known_inputs_to_the_whole_box(learner):
    half, centre, known = _brood_genes(learner, 49)
    share = 0.4 + 0.6 * known / 100
    assert 0.65 < share < 0.75
    low, high = centre * (1 - share), centre + share * (1 - centre)
    assert ((half >= low - 1e-6) & (half <= high + 1e-6)).all()
    assert ((half.max(dim=0).values - half.min(dim=0).values) > 0.9 * (high - low)).all()
    whole, _, _ = _brood_genes(learner, 100)  # widen reached: the whole box
    assert ((whole.max(dim=0).values - whole.min(dim=0).values) > 0.95).all()


def test_a_start_region_off_leaves_the_whole_box(learner):
    plain = build_learner(compose_settings(REAL))
    genes, _, _ = _brood_genes(plain, 0)
    assert ((genes.max(dim=0).values - genes.min(dim=0).values) > 0.95).all()
