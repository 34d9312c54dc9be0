"""Our iGS against the published one: scikit-activeml's GreedySamplingTarget(method="GSi").

Optional: ``pip install -e '.[peers]'``; skipped where scikit-activeml is absent.
"""

import numpy as np
import pytest
import torch

from selfteach.selection import greedy_sampling

skactiveml = pytest.importorskip("skactiveml")
from sklearn.linear_model import LinearRegression  # noqa: E402  (scikit-activeml brings scikit-learn)
from skactiveml.pool import GreedySamplingTarget  # noqa: E402
from skactiveml.regressor import SklearnRegressor  # noqa: E402


@pytest.mark.parametrize("seed,labelled,pool,batch", [(0, 3, 40, 5), (1, 7, 60, 10), (2, 20, 100, 8)])
def test_our_igs_picks_what_scikit_activemls_gsi_picks(seed, labelled, pool, batch):
    rng = np.random.default_rng(seed)
    X = rng.random((labelled + pool, 3))
    y_true = np.sin(3 * X[:, 0]) + X[:, 1] * X[:, 2] + 0.1 * rng.standard_normal(len(X))
    y = np.full(len(X), np.nan)
    y[:labelled] = y_true[:labelled]
    reg = SklearnRegressor(LinearRegression()).fit(X, y)  # the fixed state: one fitted regressor
    theirs = GreedySamplingTarget(method="GSi").query(X, y, reg, fit_reg=False, batch_size=batch)
    cand = torch.from_numpy(X[labelled:])
    ours = greedy_sampling(cand, torch.from_numpy(reg.predict(X[labelled:])).unsqueeze(1),
                           torch.from_numpy(X[:labelled]), torch.from_numpy(y[:labelled]).unsqueeze(1), batch)
    assert (ours.numpy() + labelled).tolist() == theirs.tolist()
