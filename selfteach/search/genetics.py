"""Genetic operators of the creation step: parent selection, crossover, mutation, deduplication.

All functions are pure and batched over individuals (rows); every random draw comes from the
``torch.Generator`` passed in, so one seed gives one run.
"""

from __future__ import annotations

import functools

import torch
from torch import Tensor


def _rand(shape: tuple[int, ...], generator: torch.Generator | None, like: Tensor) -> Tensor:
    # Drawn on the generator's device, so results do not depend on where the genomes live.
    device = generator.device if generator is not None else like.device
    return torch.rand(shape, generator=generator, device=device).to(like.device)


def _randint(high: int, shape: tuple[int, ...], generator: torch.Generator | None, like: Tensor) -> Tensor:
    device = generator.device if generator is not None else like.device
    return torch.randint(high, shape, generator=generator, device=device).to(like.device)


def _check_rate(rate: float) -> None:
    if not 0.0 <= rate <= 1.0:
        raise ValueError(f"rate must be in [0, 1], got {rate}")


def _check_criticality(criticality: Tensor) -> None:
    if criticality.ndim != 1 or criticality.numel() == 0:
        raise ValueError(f"criticality must be a non-empty 1-D tensor, got shape {tuple(criticality.shape)}")
    if torch.isnan(criticality).any():
        raise ValueError("criticality contains NaN")
    if (criticality < 0).any():
        raise ValueError("criticality must be >= 0 (it is a squared error)")


def reproductivity(criticality: Tensor) -> Tensor:
    """Probability of each example in D to be chosen as a parent, r_p = e_p / sum_q e_q (eq. 15).

    If the sum is zero (every example fitted perfectly) or not a finite positive number, no example
    is more critical than another, so the uniform distribution is returned instead of dividing by
    zero: breeding still needs parents.
    """
    _check_criticality(criticality)
    e = criticality.to(torch.float64)
    total = e.sum()
    if not (torch.isfinite(total) and total > 0):
        return torch.full_like(criticality, 1.0 / criticality.numel(), dtype=_float(criticality))
    return (e / total).to(_float(criticality))


def _float(t: Tensor) -> torch.dtype:
    return t.dtype if t.dtype.is_floating_point else torch.get_default_dtype()


def class_balanced_reproductivity(
    criticality: Tensor,
    categories: Tensor,
    num_categories: int | None = None,
    priors: Tensor | None = None,
) -> Tensor:
    """Parent probabilities that favour critical examples of rare categories (eq. 11/23, 19).

    As the appendix (21) reads, r_p = e_p / sum_{q in S(y_p)} e_q * R_{y_p}, with S(y_p) the examples
    of p's category in D, N_y their count, N = |D| and R_y = (1/M)(1 - N_y/N), or R_y = P*_y (1 - N_y/N)
    when the category priors P* are known (eq. 19). M is ``num_categories`` if given, else
    ``len(priors)`` if given, else the number of categories present in ``categories``; without priors
    it is a common factor and cancels below.

    The raw weights do not sum to one (they sum to sum_y R_y), while eq. 11 means a distribution,
    so they are normalized to be sampled. A category whose criticalities sum to zero spreads its mass
    uniformly over its members. If every R_y of a present category is zero (e.g. only one category is
    in D) the balancing carries no information and eq. 15 (``reproductivity``) is returned.

    Args:
        criticality: ``(N,)`` e_p >= 0 of the examples in D.
        categories: ``(N,)`` integer category of each example, >= 0 (and < M if M is given).
        num_categories: M, the number of categories of the task.
        priors: ``(M,)`` known category priors P*_y >= 0.
    """
    _check_criticality(criticality)
    if categories.shape != criticality.shape:
        raise ValueError(f"categories must have shape {tuple(criticality.shape)}, got {tuple(categories.shape)}")
    if categories.dtype.is_floating_point or categories.dtype == torch.bool or categories.is_complex():
        raise ValueError(f"categories must be an integer tensor, got {categories.dtype}")
    categories = categories.long()
    if (categories < 0).any():
        raise ValueError("categories must be >= 0")
    if priors is not None:
        if priors.ndim != 1:
            raise ValueError(f"priors must be 1-D, got shape {tuple(priors.shape)}")
        if num_categories is not None and priors.numel() != num_categories:
            raise ValueError(f"priors has {priors.numel()} entries but num_categories={num_categories}")
        if torch.isnan(priors).any() or (priors < 0).any():
            raise ValueError("priors must be >= 0")
        num_categories = priors.numel()
    if num_categories is not None:
        if num_categories < 1:
            raise ValueError(f"num_categories must be >= 1, got {num_categories}")
        if (categories >= num_categories).any():
            raise ValueError(f"categories must be < num_categories={num_categories}")

    e = criticality.to(torch.float64)
    n_total = e.numel()
    slots = num_categories if num_categories is not None else int(categories.max()) + 1
    counts = torch.bincount(categories, minlength=slots).to(torch.float64)
    sums = torch.zeros(slots, dtype=torch.float64, device=e.device).index_add_(0, categories, e)

    present = counts > 0
    m = num_categories if num_categories is not None else int(present.sum())
    weight = priors.to(torch.float64) if priors is not None else torch.full_like(counts, 1.0 / m)
    r_category = weight * (1.0 - counts / n_total) * present
    if not r_category.sum() > 0:
        return reproductivity(criticality)

    category_sum, category_count = sums[categories], counts[categories]
    within = torch.where(category_sum > 0, e / category_sum.clamp_min(torch.finfo(e.dtype).tiny), 1.0 / category_count)
    raw = within * r_category[categories]
    return (raw / raw.sum()).to(_float(criticality))


def sample_parents(probabilities: Tensor, num_pairs: int, generator: torch.Generator | None) -> tuple[Tensor, Tensor]:
    """Draw ``num_pairs`` parent pairs, indices into D drawn with replacement from ``probabilities``.

    The two parents of a pair may be the same example; its offspring then equal it and are
    removed by the duplicate filter.
    """
    if probabilities.ndim != 1 or probabilities.numel() == 0:
        raise ValueError(f"probabilities must be a non-empty 1-D tensor, got shape {tuple(probabilities.shape)}")
    if num_pairs < 0:
        raise ValueError(f"num_pairs must be >= 0, got {num_pairs}")
    if num_pairs == 0:
        empty = torch.empty(0, dtype=torch.long, device=probabilities.device)
        return empty, empty.clone()
    device = generator.device if generator is not None else probabilities.device
    drawn = torch.multinomial(probabilities.to(device), 2 * num_pairs, replacement=True, generator=generator)
    drawn = drawn.to(probabilities.device)
    return drawn[:num_pairs], drawn[num_pairs:]


def two_point_crossover(
    parents_a: Tensor, parents_b: Tensor, generator: torch.Generator | None
) -> tuple[Tensor, Tensor]:
    """Two-point crossover (eq. 12): each pair's children swap the segment of sites a..b.

    Sites are 1-based and inclusive, 1 <= a <= b <= n, and every such (a, b) is equally likely: the
    segment is drawn as two distinct cut points among the n + 1 gaps between genes, which are in
    one-to-one correspondence with the n(n+1)/2 segments. Returns ``(child_a, child_b)``; child_a is
    parent a with parent b's segment, child_b the complement.
    """
    if parents_a.shape != parents_b.shape or parents_a.ndim != 2:
        raise ValueError(
            f"parents must be two (P, n) tensors of one shape, got "
            f"{tuple(parents_a.shape)} and {tuple(parents_b.shape)}"
        )
    pairs, n = parents_a.shape
    if n < 1:
        raise ValueError("genomes must have at least one gene")
    first = _randint(n + 1, (pairs,), generator, parents_a)
    second = _randint(n, (pairs,), generator, parents_a)
    second = second + (second >= first).long()  # distinct from `first`, uniform over the others
    if n <= _SEGMENT_TABLE_GENES:  # one gather from a table of every segment instead of four passes
        inside = _segments(n, str(parents_a.device)).view(-1, n).index_select(0, first * (n + 1) + second)
    else:
        a = torch.minimum(first, second) + 1  # cut before gene a (1-based)
        b = torch.maximum(first, second)  # cut after gene b
        site = torch.arange(1, n + 1, device=parents_a.device)
        inside = (site >= a[:, None]) & (site <= b[:, None])
    if parents_a.dtype == torch.bool and parents_b.dtype == torch.bool:  # bit strings: xor is a tenth of where's cost
        swap = parents_a ^ parents_b
        swap &= inside
        return parents_a ^ swap, parents_b ^ swap
    return torch.where(inside, parents_b, parents_a), torch.where(inside, parents_a, parents_b)


_SEGMENT_TABLE_GENES = 64  # a table of (n + 1)^2 x n bools: 270 kB at 64 genes


@functools.lru_cache(maxsize=16)
def _segments(n: int, device: str) -> Tensor:
    """(n + 1, n + 1, n) bool: the genes inside the segment between cut points ``first`` and ``second``
    (distinct gaps 0..n; the diagonal, never drawn, is empty)."""
    cut = torch.arange(n + 1, device=device)
    lo, hi = torch.minimum(cut[:, None], cut[None, :]) + 1, torch.maximum(cut[:, None], cut[None, :])
    site = torch.arange(1, n + 1, device=device)
    return (site >= lo[..., None]) & (site <= hi[..., None])


def flip_bits(genomes: Tensor, rate: float, generator: torch.Generator | None) -> Tensor:
    """Bit mutation (eq. 13): each component flips independently with probability ``rate``.

    ``genomes`` is a bool tensor or a numeric tensor of zeros and ones; the result has its dtype.
    """
    _check_rate(rate)
    flip = _rand(tuple(genomes.shape), generator, genomes) < rate
    if genomes.dtype == torch.bool:
        return genomes ^ flip
    if not ((genomes == 0) | (genomes == 1)).all():
        raise ValueError("genomes must hold only 0 and 1 for bit flips")
    return torch.where(flip, 1 - genomes, genomes)


def breeder_mutation(
    genomes: Tensor,
    rate: float,
    low: float | Tensor,
    high: float | Tensor,
    generator: torch.Generator | None,
    precision: int = 16,
) -> Tensor:
    """Real-valued mutation (eq. 13), the breeder GA operator of Mühlenbein & Schlierkamp-Voosen 1993.

    Each component mutates with probability ``rate`` to x' = x ± range * sum_{i<precision} alpha_i 2^-i,
    range = 0.1 (high - low), alpha_i = 1 with probability 1/precision, the sign ± with probability 1/2.
    Small steps are thus far more likely than large ones, and a mutated component may not move (all
    alpha_i zero), as in the original. Mutated components are clipped to [low, high]; ``low`` and
    ``high`` may be scalars or tensors broadcast against a row (per-gene bounds).
    """
    _check_rate(rate)
    if precision < 1:
        raise ValueError(f"precision must be >= 1, got {precision}")
    if not genomes.dtype.is_floating_point:
        raise ValueError(f"genomes must be floating point, got {genomes.dtype}")
    low_t = torch.as_tensor(low, dtype=genomes.dtype, device=genomes.device)
    high_t = torch.as_tensor(high, dtype=genomes.dtype, device=genomes.device)
    if (high_t < low_t).any():
        raise ValueError("high must be >= low")
    shape = tuple(genomes.shape)
    mutate = _rand(shape, generator, genomes) < rate
    negative = _rand(shape, generator, genomes) < 0.5
    alpha = _rand(shape + (precision,), generator, genomes) < 1.0 / precision
    powers = 2.0 ** -torch.arange(precision, dtype=genomes.dtype, device=genomes.device)
    step = 0.1 * (high_t - low_t) * (alpha.to(genomes.dtype) * powers).sum(-1)
    moved = genomes + torch.where(negative, -step, step)
    moved = torch.maximum(torch.minimum(moved, high_t), low_t)
    return torch.where(mutate, moved, genomes)


def _row_ids(x: Tensor) -> Tensor:
    """An integer id per row, equal ids for equal rows."""
    if x.shape[0] == 0:
        return torch.empty(0, dtype=torch.long, device=x.device)
    return torch.unique(x.reshape(x.shape[0], -1), dim=0, return_inverse=True)[1]


def unique_rows(x: Tensor) -> Tensor:
    """Mask ``(N,)`` keeping the first occurrence of each distinct row of ``x``, to drop duplicate offspring."""
    if x.ndim != 2:
        raise ValueError(f"x must be 2-D, got shape {tuple(x.shape)}")
    ids = _row_ids(x)
    order = torch.arange(x.shape[0], device=x.device)
    first = torch.full((x.shape[0],), x.shape[0], dtype=torch.long, device=x.device)
    first = first.scatter_reduce(0, ids, order, reduce="amin")
    return first[ids] == order


def rows_in(x: Tensor, reference: Tensor) -> Tensor:
    """Mask ``(N,)``: whether each row of ``x`` equals some row of ``reference``, to drop offspring already in D or C."""
    if x.ndim != 2 or reference.ndim != 2:
        raise ValueError(f"x and reference must be 2-D, got {tuple(x.shape)} and {tuple(reference.shape)}")
    if x.shape[1] != reference.shape[1]:
        raise ValueError(f"x has {x.shape[1]} columns but reference has {reference.shape[1]}")
    if x.shape[0] == 0 or reference.shape[0] == 0:
        return torch.zeros(x.shape[0], dtype=torch.bool, device=x.device)
    common = torch.promote_types(x.dtype, reference.dtype)
    ids = _row_ids(torch.cat([reference.to(device=x.device, dtype=common), x.to(common)]))
    return torch.isin(ids[reference.shape[0] :], ids[: reference.shape[0]])
