"""ALC (Cohn et al. 1996) picks: the closed form against a brute-force GP, and the greedy batch's behaviour."""

from __future__ import annotations

import numpy as np

from selfteach.analysis.alc import alc_batch, alc_scores, posterior_covariance


def _rbf(a: np.ndarray, b: np.ndarray, scale: float = 0.3) -> np.ndarray:
    return np.exp(-0.5 * ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1) / scale**2)


def _posterior_variance(pool: np.ndarray, labelled: np.ndarray, noise: float) -> np.ndarray:
    """The GP's posterior variance at every pool point, straight from its definition."""
    if len(labelled) == 0:
        return np.ones(len(pool))
    k = _rbf(labelled, labelled) + noise * np.eye(len(labelled))
    cross = _rbf(pool, labelled)
    return 1.0 - np.einsum("pd,dq,pq->p", cross, np.linalg.inv(k), cross)


def test_the_score_is_the_integrated_variance_a_label_removes():
    rng = np.random.default_rng(0)
    pool, labelled, noise = rng.uniform(-1, 1, (40, 2)), rng.uniform(-1, 1, (5, 2)), 1e-2
    cov = posterior_covariance(_rbf(pool, pool), _rbf(pool, labelled), _rbf(labelled, labelled), noise)
    assert np.allclose(np.diag(cov), _posterior_variance(pool, labelled, noise))
    before = _posterior_variance(pool, labelled, noise).sum()
    brute = np.array(
        [before - _posterior_variance(pool, np.vstack([labelled, pool[i : i + 1]]), noise).sum() for i in range(40)]
    )
    assert np.allclose(alc_scores(cov, noise), brute, rtol=1e-6, atol=1e-9)


def test_a_greedy_batch_is_the_sequence_of_best_single_picks():
    rng = np.random.default_rng(1)
    pool, noise = rng.uniform(-1, 1, (30, 2)), 1e-3
    cov = posterior_covariance(_rbf(pool, pool), pool[:, :0], pool[:0, :0], noise)
    open_ = np.ones(30, dtype=bool)
    open_[[3, 7]] = False  # labelled or asked already: never picked
    picks = alc_batch(cov, noise, open_, 4)
    assert len(set(picks.tolist())) == 4 and not {3, 7} & set(picks.tolist())
    chosen: list[int] = []
    for _ in range(4):  # the same picks, one full posterior at a time
        var_sum = _posterior_variance(pool, pool[chosen], noise).sum()
        gain = [
            -np.inf
            if (i in chosen or not open_[i])
            else var_sum - _posterior_variance(pool, pool[chosen + [i]], noise).sum()
            for i in range(30)
        ]
        chosen.append(int(np.argmax(gain)))
    assert picks.tolist() == chosen


def test_a_batch_spreads_out():
    """Two clusters: the second pick goes to the other cluster, not beside the first (pure max-variance
    picks on a fresh GP would not know the difference)."""
    rng = np.random.default_rng(2)
    pool = np.vstack([rng.normal(-0.7, 0.05, (20, 1)), rng.normal(0.7, 0.05, (20, 1))])
    cov = posterior_covariance(_rbf(pool, pool), pool[:, :0], pool[:0, :0], 1e-3)
    first, second = alc_batch(cov, 1e-3, np.ones(40, dtype=bool), 2)
    assert (first < 20) != (second < 20)
