"""Active learning by integrated variance (Cohn, Ghahramani & Jordan 1996): the ``gp_alc`` reference's picks.

Cohn et al. choose the queries that most reduce the learner's expected variance integrated over the
input distribution. For a Gaussian process the reduction is known in closed form and does not depend
on the labels: adding a point ``x`` with noise variance ``s2`` to the labelled set lowers the posterior
variance at ``u`` by ``cov(u, x)^2 / (var(x) + s2)``. Summed over a reference set (the pool itself, the
input distribution of a pool-based learner), that is ALC's score (MacKay 1992's "active learning
Cohn"). A batch is chosen greedily: each pick updates the posterior covariance by the rank-one
formula before the next, so a batch does not crowd one region. Pure numpy: the fitted kernel comes
from whoever fitted the GP (:mod:`selfteach.analysis.gp`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["posterior_covariance", "alc_scores", "alc_batch"]


def posterior_covariance(k_pool: np.ndarray, k_cross: np.ndarray, k_labelled: np.ndarray, noise: float) -> np.ndarray:
    """The GP's posterior covariance over the pool, (P, P): ``K_pp - K_pD (K_DD + noise I)^-1 K_Dp``.

    ``k_pool`` (P, P) the prior covariance of the pool, ``k_cross`` (P, D) between the pool and the
    labelled inputs, ``k_labelled`` (D, D) of the labelled inputs (latent: without the noise)."""
    if k_cross.shape[1] == 0:
        return k_pool.copy()
    chol = np.linalg.cholesky(k_labelled + noise * np.eye(k_labelled.shape[0]))
    half = np.linalg.solve(chol, k_cross.T)  # (D, P): L^-1 K_Dp
    return k_pool - half.T @ half


def alc_scores(cov: np.ndarray, noise: float, reference: np.ndarray | None = None) -> np.ndarray:
    """(P,) the integrated variance over ``reference`` rows (default every row) that labelling each pool
    point would remove: ``sum_u cov(u, x)^2 / (var(x) + noise)``."""
    rows = cov if reference is None else cov[reference]
    return (rows**2).sum(axis=0) / (np.diag(cov) + noise)


def alc_batch(cov: np.ndarray, noise: float, candidates: np.ndarray, batch: int) -> np.ndarray:
    """Indices (into the pool) of ``batch`` greedy ALC picks among the ``candidates`` mask (P,) bool.

    Each pick maximises :func:`alc_scores` (ties: the lower index), then conditions the covariance on it
    (a rank-one update), so the next pick sees the variance the first one already removed."""
    cov = np.array(cov, dtype=np.float64, copy=True)
    open_ = np.asarray(candidates, dtype=bool).copy()
    picks: list[int] = []
    for _ in range(min(int(batch), int(open_.sum()))):
        score = np.where(open_, alc_scores(cov, noise), -np.inf)
        i = int(np.argmax(score))
        picks.append(i)
        open_[i] = False
        column = cov[:, i].copy()
        cov -= np.outer(column, column) / (column[i] + noise)
    return np.asarray(picks, dtype=int)
