"""Tests of the genetic operators on small hand-made tensors, with answers worked out by hand."""

import math

import pytest
import torch

from selfteach.search.genetics import (
    breeder_mutation,
    class_balanced_reproductivity,
    flip_bits,
    reproductivity,
    rows_in,
    sample_parents,
    two_point_crossover,
    unique_rows,
)


def gen(seed=0):
    return torch.Generator().manual_seed(seed)


def within_sigmas(observed, n, p, k=4.0):
    return abs(observed - n * p) <= k * math.sqrt(n * p * (1 - p))


# --- reproductivity (eq. 15) ------------------------------------------------------------------


def test_reproductivity_is_proportional_and_sums_to_one():
    r = reproductivity(torch.tensor([1.0, 3.0, 0.0, 4.0]))
    assert torch.allclose(r, torch.tensor([0.125, 0.375, 0.0, 0.5]))
    assert torch.isclose(r.sum(), torch.tensor(1.0))


def test_reproductivity_all_fitted_is_uniform():
    assert torch.equal(reproductivity(torch.zeros(4)), torch.full((4,), 0.25))


@pytest.mark.parametrize("bad", [torch.tensor([1.0, -0.5]), torch.tensor([1.0, float("nan")])])
def test_reproductivity_rejects_negative_or_nan(bad):
    with pytest.raises(ValueError, match="criticality"):
        reproductivity(bad)


# --- class-balanced reproductivity (eq. 11/23, 19) --------------------------------------------


def test_class_balanced_hand_computed():
    # N = 4, N_0 = 3, N_1 = 1, M = 2: R_0 = 1/2 * 1/4 = 1/8, R_1 = 1/2 * 3/4 = 3/8.
    # Within category 0: e / 4 = [1/4, 1/4, 1/2]; category 1: [1].
    # Raw [1/32, 1/32, 2/32, 12/32] sums to 1/2; normalized [1, 1, 2, 12] / 16.
    e = torch.tensor([1.0, 1.0, 2.0, 5.0])
    y = torch.tensor([0, 0, 0, 1])
    r = class_balanced_reproductivity(e, y)
    assert torch.allclose(r, torch.tensor([1.0, 1.0, 2.0, 12.0]) / 16)


def test_class_balanced_with_priors_hand_computed():
    # R_0 = 0.9 * 1/4 = 0.225, R_1 = 0.1 * 3/4 = 0.075: masses 3/4 and 1/4.
    e = torch.tensor([1.0, 1.0, 2.0, 5.0])
    y = torch.tensor([0, 0, 0, 1])
    r = class_balanced_reproductivity(e, y, priors=torch.tensor([0.9, 0.1]))
    assert torch.allclose(r, torch.tensor([0.1875, 0.1875, 0.375, 0.25]))


def test_class_balanced_masses_and_within_category_proportions():
    e = torch.tensor([0.2, 0.4, 0.1, 0.3, 0.5, 0.9, 0.6])
    y = torch.tensor([2, 0, 2, 0, 0, 1, 0])
    r = class_balanced_reproductivity(e, y)
    assert torch.isclose(r.sum(), torch.tensor(1.0))
    n = 7
    counts = {0: 4, 1: 1, 2: 2}
    total = sum(1 - c / n for c in counts.values())
    for cat, count in counts.items():
        members = y == cat
        assert torch.isclose(r[members].sum(), torch.tensor((1 - count / n) / total))
        assert torch.allclose(r[members] / r[members].sum(), e[members] / e[members].sum())
    # rarer category, more mass per category
    assert r[y == 1].sum() > r[y == 2].sum() > r[y == 0].sum()


def test_class_balanced_absent_categories_do_not_change_result_without_priors():
    e = torch.tensor([1.0, 1.0, 2.0, 5.0])
    y = torch.tensor([0, 0, 0, 3])
    assert torch.allclose(
        class_balanced_reproductivity(e, y, num_categories=5), torch.tensor([1.0, 1.0, 2.0, 12.0]) / 16
    )


def test_class_balanced_zero_sum_category_is_spread_uniformly():
    r = class_balanced_reproductivity(torch.tensor([0.0, 0.0, 0.0, 5.0]), torch.tensor([0, 0, 0, 1]))
    assert torch.allclose(r, torch.tensor([1 / 12, 1 / 12, 1 / 12, 3 / 4]))


def test_class_balanced_single_category_falls_back_to_eq15():
    e = torch.tensor([1.0, 3.0, 4.0])
    r = class_balanced_reproductivity(e, torch.tensor([2, 2, 2]))
    assert torch.allclose(r, reproductivity(e))


def test_class_balanced_validation():
    e = torch.tensor([1.0, 2.0])
    with pytest.raises(ValueError, match="num_categories"):
        class_balanced_reproductivity(e, torch.tensor([0, 2]), num_categories=2)
    with pytest.raises(ValueError, match="categories"):
        class_balanced_reproductivity(e, torch.tensor([0, 1, 1]))
    with pytest.raises(ValueError, match="criticality"):
        class_balanced_reproductivity(torch.tensor([1.0, -1.0]), torch.tensor([0, 1]))


# --- parent sampling ---------------------------------------------------------------------------


def test_sample_parents_follow_probabilities():
    p = torch.tensor([0.1, 0.2, 0.7, 0.0])
    a, b = sample_parents(p, 30000, gen())
    assert a.shape == b.shape == (30000,) and a.dtype == torch.long
    for drawn in (a, b):
        counts = torch.bincount(drawn, minlength=4)
        assert counts[3] == 0
        for i in range(3):
            assert within_sigmas(int(counts[i]), 30000, float(p[i])), (i, counts)


def test_sample_parents_zero_pairs():
    a, b = sample_parents(torch.tensor([0.5, 0.5]), 0, gen())
    assert a.shape == b.shape == (0,)


# --- two-point crossover (eq. 12) --------------------------------------------------------------


def test_crossover_swaps_one_contiguous_segment_uniformly():
    pairs, n = 21000, 6
    zeros, ones = torch.zeros(pairs, n), torch.ones(pairs, n)
    child_a, child_b = two_point_crossover(zeros, ones, gen())
    assert torch.equal(child_a + child_b, ones)  # complementary
    site = torch.arange(1, n + 1).float()
    has = child_a.sum(1)
    assert (has >= 1).all()  # a <= b: the segment is never empty
    a = torch.where(child_a.bool(), site, float(n + 1)).min(1).values
    b = torch.where(child_a.bool(), site, 0.0).max(1).values
    assert torch.equal(b - a + 1, has)  # ones exactly on a..b, no gaps
    # all n(n+1)/2 = 21 segments equally likely
    index = ((a - 1) * n + (b - 1)).long()
    counts = torch.bincount(index, minlength=n * n).view(n, n)
    valid = torch.ones(n, n).triu().bool()
    assert (counts[~valid] == 0).all()
    for c in counts[valid]:
        assert within_sigmas(int(c), pairs, 1 / 21), counts


def test_crossover_on_real_genes_takes_segment_from_other_parent():
    g = gen(3)
    pa, pb = torch.rand(50, 8, generator=g), torch.rand(50, 8, generator=g) + 2.0
    child_a, child_b = two_point_crossover(pa, pb, gen(4))
    from_b = child_a == pb
    assert torch.equal(from_b | (child_a == pa), torch.ones_like(from_b))
    assert torch.equal(child_b, torch.where(from_b, pa, pb))
    for row in from_b:
        where = row.nonzero().flatten()
        assert len(where) >= 1 and where.max() - where.min() + 1 == len(where)


# --- bit mutation (eq. 13) ---------------------------------------------------------------------


def test_flip_bits_rate_is_statistically_right():
    genomes = (torch.rand(1000, 100, generator=gen(1)) < 0.5).float()
    mutated = flip_bits(genomes, 0.1, gen(2))
    assert mutated.dtype == genomes.dtype
    changed = int((mutated != genomes).sum())
    assert within_sigmas(changed, 100_000, 0.1)
    assert ((mutated == 0) | (mutated == 1)).all()


@pytest.mark.parametrize("dtype", [torch.bool, torch.float32, torch.float64, torch.uint8])
def test_flip_bits_extreme_rates(dtype):
    genomes = (torch.rand(20, 30, generator=gen(1)) < 0.5).to(dtype)
    kept = flip_bits(genomes, 0.0, gen())
    flipped = flip_bits(genomes, 1.0, gen())
    assert kept.dtype == flipped.dtype == dtype
    assert torch.equal(kept, genomes)
    assert (flipped != genomes).all()


def test_flip_bits_validation():
    with pytest.raises(ValueError, match="rate"):
        flip_bits(torch.zeros(2, 3), 1.5, gen())
    with pytest.raises(ValueError, match="0 and 1"):
        flip_bits(torch.full((2, 3), 0.5), 0.1, gen())


# --- breeder mutation (eq. 13, real genes) -----------------------------------------------------


def test_breeder_mutation_stays_within_bounds():
    low, high = torch.tensor([0.0, -1.0, 10.0]), torch.tensor([1.0, 1.0, 10.5])
    g = gen(5)
    genomes = low + (high - low) * torch.rand(5000, 3, generator=g)
    genomes[:10] = low
    genomes[10:20] = high
    out = breeder_mutation(genomes, 1.0, low, high, gen(6))
    assert (out >= low).all() and (out <= high).all()
    assert (out != genomes).any()


def test_breeder_mutation_step_sizes_and_rate():
    precision, rate, rows = 8, 0.3, 20000
    genomes = torch.full((rows, 1), 5.0, dtype=torch.float64)  # far from the bounds: no clipping
    out = breeder_mutation(genomes, rate, 0.0, 10.0, gen(7), precision=precision)
    delta = (out - genomes).flatten() / (0.1 * 10.0)
    smallest = 2.0 ** -(precision - 1)
    assert delta.abs().max() <= 2.0 - smallest + 1e-12
    assert torch.allclose(delta / smallest, (delta / smallest).round())  # sums of powers of two
    p_move = rate * (1 - (1 - 1 / precision) ** precision)
    assert within_sigmas(int((delta != 0).sum()), rows, p_move)
    assert (delta > 0).any() and (delta < 0).any()
    # small steps dominate: alpha_0 = 1 (steps >= 1) only with probability 1/precision
    moved = delta[delta != 0].abs()
    assert (moved >= 1).float().mean() < 0.35


def test_breeder_mutation_rate_zero_and_validation():
    genomes = torch.rand(10, 4, generator=gen(1))
    assert torch.equal(breeder_mutation(genomes, 0.0, 0.0, 1.0, gen()), genomes)
    with pytest.raises(ValueError, match="rate"):
        breeder_mutation(genomes, -0.1, 0.0, 1.0, gen())
    with pytest.raises(ValueError, match="high"):
        breeder_mutation(genomes, 0.1, 1.0, 0.0, gen())
    with pytest.raises(ValueError, match="precision"):
        breeder_mutation(genomes, 0.1, 0.0, 1.0, gen(), precision=0)


# --- duplicate filters -------------------------------------------------------------------------


def test_unique_rows_keeps_first_occurrences():
    x = torch.tensor([[1, 0, 1], [0, 0, 0], [1, 0, 1], [1, 1, 1], [0, 0, 0], [1, 0, 1]]).float()
    assert unique_rows(x).tolist() == [True, True, False, True, False, False]
    assert unique_rows(x.bool()).tolist() == [True, True, False, True, False, False]
    real = torch.tensor([[0.5, 0.25], [0.5, 0.2500001], [0.5, 0.25]])
    assert unique_rows(real).tolist() == [True, True, False]
    assert unique_rows(torch.zeros(0, 3)).shape == (0,)


def test_rows_in_reference():
    x = torch.tensor([[1.0, 0.0], [0.0, 0.0], [0.3, 0.7], [1.0, 1.0]])
    reference = torch.tensor([[1.0, 1.0], [0.3, 0.7], [0.0, 1.0]])
    assert rows_in(x, reference).tolist() == [False, False, True, True]
    # as bools the third row becomes [True, True]
    assert rows_in(x.bool(), torch.tensor([[True, True]])).tolist() == [False, False, True, True]
    assert rows_in(x, torch.zeros(0, 2)).tolist() == [False] * 4
    assert rows_in(torch.zeros(0, 2), reference).shape == (0,)
    with pytest.raises(ValueError, match="columns"):
        rows_in(x, torch.zeros(1, 3))


# --- determinism -------------------------------------------------------------------------------


def test_same_seed_same_results():
    bits = (torch.rand(40, 12, generator=gen(1)) < 0.5).float()
    real = torch.rand(40, 12, generator=gen(2))
    p = reproductivity(torch.rand(40, generator=gen(3)))

    def run(seed):
        g = gen(seed)
        return [
            *sample_parents(p, 30, g),
            *two_point_crossover(bits[:20], bits[20:], g),
            flip_bits(bits, 0.2, g),
            breeder_mutation(real, 0.5, 0.0, 1.0, g),
        ]

    first, again, other = run(9), run(9), run(10)
    assert all(torch.equal(a, b) for a, b in zip(first, again))
    assert not all(torch.equal(a, b) for a, b in zip(first, other))


@pytest.mark.parametrize("n", [1, 2, 30, 64, 65, 100])  # 65 and 100: beyond the segment table
def test_crossover_of_bit_strings_equals_the_float_path_draw_for_draw(n):
    # Bits cross over as bool tensors with xor (and a segment table up to 64 genes); the children
    # must be those of the float path with the same draws, and the segments those of the definition.
    g = torch.Generator().manual_seed(n)
    a, b = torch.rand(500, n, generator=g) < 0.5, torch.rand(500, n, generator=g) < 0.5
    bits = two_point_crossover(a, b, torch.Generator().manual_seed(1))
    floats = two_point_crossover(a.float(), b.float(), torch.Generator().manual_seed(1))
    assert torch.equal(bits[0].float(), floats[0]) and torch.equal(bits[1].float(), floats[1])
    g = torch.Generator().manual_seed(1)
    first, second = torch.randint(n + 1, (500,), generator=g), torch.randint(n, (500,), generator=g)
    second = second + (second >= first).long()
    site = torch.arange(1, n + 1)
    inside = (site >= torch.minimum(first, second)[:, None] + 1) & (site <= torch.maximum(first, second)[:, None])
    assert torch.equal(floats[0], torch.where(inside, b.float(), a.float()))
