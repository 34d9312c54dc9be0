"""Fuzzing creation with hypothesis: rounds on any scores, parents and settings.

Every input must give either a valid result or a clear error (a ValueError subclass with a message), never a
crash (IndexError, RuntimeError, ...); and an input inside the documented ranges must give a result: a part
that rejects everything fails here too.
"""

from __future__ import annotations

import math
from functools import cache

import torch
from helpers import FUZZ, attempt
from hypothesis import event, given
from hypothesis import strategies as st

from selfteach.build import build_task
from selfteach.config.ranges import field_problems
from selfteach.config.settings import CodeSettings, CreationSettings, ExperimentSettings
from selfteach.search.creation import Creation
from selfteach.search.genetics import rows_in, unique_rows
from selfteach.tasks.task import Examples


@cache
def task_of(kind: str, units: int, levels: int | None):
    s = ExperimentSettings()
    s.task.input_code = CodeSettings(kind, units, levels)
    s.task.offgrid_targets = 0
    return build_task(s)


TASKS = [("thermometer", 4, None), ("binary", 3, 5), ("gray", 3, 6), ("real", 1, 5)]


@FUZZ
@given(
    which=st.sampled_from(TASKS),
    mu=st.one_of(st.floats(0, 1), st.floats(-1, 2), st.just(math.nan)),
    offspring=st.integers(-1, 30),
    size=st.integers(1, 12),
    scores=st.lists(st.one_of(st.floats(0, 10), st.just(0.0)), min_size=12, max_size=12),
    odd_score=st.one_of(st.none(), st.sampled_from([math.inf, math.nan, -1.0, 1e308])),
    scrambled=st.booleans(),
    seed=st.integers(0, 2**32),
)
def test_creation_rounds_give_valid_candidates_or_clear_errors(
    which, mu, offspring, size, scores, odd_score, scrambled, seed
):
    task = task_of(*which)
    settings = CreationSettings(mu=mu, offspring=offspring)
    problems = field_problems(settings, "creation.").problems  # the validator's rules on these fields
    event("rejected" if problems else "creation built")
    valid = 0.0 <= mu <= 1.0 and offspring >= 2  # creation.mu, creation.offspring (config/settings.py)
    assert (not problems) is valid, (mu, offspring, problems)
    if problems:
        assert all(p.startswith(("creation.mu: must be", "creation.offspring: must be")) for p in problems), problems
        return
    creation = Creation(task, settings)
    g = torch.Generator().manual_seed(seed)
    space = task.space.examples
    pick = torch.randperm(len(space), generator=g)[:size]
    train = space.take(pick)
    if scrambled and not task.input_code.continuous:  # D's genomes need not be canonical codes
        bits = (torch.rand(train.inputs.shape, generator=g) < 0.5).to(train.inputs.dtype)
        train = Examples(train.positions, train.values, bits, train.targets)
    known = train.inputs
    if odd_score is not None:
        scores[seed % len(train)] = odd_score
    result, err = attempt(creation.round, train, torch.tensor(scores[: len(train)]), known, g)
    event("round done" if result is not None else "round rejected")
    if odd_score is None:  # finite scores >= 0 (all zero: parents drawn uniformly): the round must run
        assert result is not None, f"a round with valid scores was refused: {err}"
    if result is None:
        return
    event("new candidates" if len(result.examples) else "no new candidates")
    new, rejected, counts = result.examples, result.rejected, result.counts
    assert counts.bred == offspring
    assert counts.invalid + counts.duplicates + counts.queries == counts.bred
    assert counts.labelled + counts.unreachable == counts.queries
    assert len(new) == counts.labelled and len(rejected) == counts.unreachable
    if len(new):
        assert torch.isfinite(new.values).all()
        assert torch.equal(new.inputs, task.encode_positions(new.positions))  # canonical codes
        assert unique_rows(new.inputs).all() and not rows_in(new.inputs, known).any()
        inside = (new.positions >= task.input_code.low - 1e-6) & (new.positions <= task.input_code.high + 1e-6)
        assert inside.all()
