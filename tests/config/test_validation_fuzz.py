"""Fuzzing with hypothesis: random bit strings, values and configs, inside and outside their ranges.

Through the codes, creation and validation every input must give either a valid result or a clear
error (a ValueError subclass with a message), never a crash (IndexError, RuntimeError, ...). And an input
inside the documented ranges must give a result: a part that rejects everything fails here too.
"""

from __future__ import annotations

import dataclasses
import math
import os
from functools import cache

import pytest
import torch
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

from selfteach.build import build_task
from selfteach.config.ranges import field_problems
from selfteach.config.settings import CodeSettings, CreationSettings, ExperimentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.search.creation import Creation
from selfteach.search.genetics import rows_in, unique_rows
from selfteach.search.selection import Selection
from selfteach.tasks.codes import CODE_KINDS, make_code, vector_code
from selfteach.tasks.task import Examples, resolve_path
from selfteach.tasks.teacher import KinematicTeacher

# SELFTEACH_FUZZ_EXAMPLES=2000 for a deeper search than the suite's quick one.
EXAMPLES = int(os.environ.get("SELFTEACH_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def clear_error(err: BaseException) -> None:
    """A fuzzed input may fail, but only with a ValueError that says something."""
    assert isinstance(err, ValueError), f"{type(err).__name__}: {err}"
    assert len(str(err)) > 10, repr(err)


def attempt(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs), None
    except Exception as err:  # noqa: BLE001 - the property is about which exceptions occur
        clear_error(err)
        return None, err


# ------------------------------------------------------------------------------------- codes
def is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def in_range(kind, units, levels) -> bool:
    """Arguments make_code must accept (codes.py's ranges, kept well inside them); outside, either may be right."""
    if not isinstance(kind, str) or kind.lower() not in CODE_KINDS or not is_int(units):
        return False
    kind = kind.lower()
    if kind == "thermometer":
        return units >= 1 and (levels is None or (is_int(levels) and levels == units + 1))
    if kind in ("binary", "gray"):
        return 1 <= units <= 30 and (levels is None or (is_int(levels) and 2 <= levels <= 2**units))
    return units == 1 and is_int(levels) and 2 <= levels <= 10**6


kinds = st.one_of(st.sampled_from(CODE_KINDS), st.sampled_from(["BINARY", "morse", "", "real "]))
unit_counts = st.one_of(st.integers(-3, 70), st.sampled_from([1.0, 2.5, True, None, "4"]))
level_counts = st.one_of(st.none(), st.integers(-3, 300), st.sampled_from([2**62, 2**70, 7.0, False]))


@FUZZ
@given(kind=kinds, units=unit_counts, levels=level_counts, data=st.data())
def test_scalar_codes_take_any_bit_string(kind, units, levels, data):
    code, err = attempt(make_code, kind, units, levels)
    event("code built" if code is not None else "rejected")
    if in_range(kind, units, levels):
        assert code is not None, f"make_code({kind!r}, {units!r}, {levels!r}) refused valid arguments: {err}"
    if not (isinstance(kind, str) and kind.lower() in CODE_KINDS):
        assert code is None and "unknown code kind" in str(err)
    if code is None:
        return
    n = data.draw(st.integers(0, 12))
    if code.continuous:
        genes = data.draw(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=n, max_size=n))
        strings = torch.tensor(genes, dtype=torch.float32).reshape(n, 1)
    else:
        bits = data.draw(st.lists(st.integers(0, 1), min_size=n * code.units, max_size=n * code.units))
        strings = torch.tensor(bits, dtype=torch.float32).reshape(n, code.units)
    valid = code.valid(strings)
    levels_out = code.decode(strings)
    assert valid.shape == (n,) and valid.dtype == torch.bool and levels_out.shape == (n,)
    good = levels_out[valid]
    assert torch.isfinite(good).all() and (good >= 0).all() and (good <= code.levels - 1).all()
    again = code.decode(code.encode(good))  # a valid string's level survives encoding
    assert torch.allclose(again, good, atol=1e-4 * max(1, code.levels))
    bad_width = torch.zeros(n, code.units + 1)
    with pytest.raises(ValueError, match="expected shape"):
        code.decode(bad_width)


finite = st.floats(-1e6, 1e6, allow_nan=False, width=64)
anything = st.floats(allow_nan=True, allow_infinity=True, width=32)


@FUZZ
@given(
    kind=st.sampled_from(CODE_KINDS),
    units=st.integers(1, 8),
    levels=st.one_of(st.none(), st.integers(2, 40)),
    low=st.lists(st.one_of(finite, anything), min_size=1, max_size=4),
    width=st.lists(st.one_of(st.floats(1e-3, 1e3), st.floats(-1, 0), anything), min_size=1, max_size=4),
    data=st.data(),
)
def test_vector_codes_take_any_box_and_any_values(kind, units, levels, low, width, data):
    if kind == "real":
        units = 1
    high = [lo + w for lo, w in zip(low, width)]
    code, err = attempt(vector_code, kind, units, low, high, levels)
    event("code built" if code is not None else "rejected")
    box = len(low) == len(width) and all(
        math.isfinite(lo) and math.isfinite(hi) and lo < hi for lo, hi in zip(low, high)
    )
    if box and in_range(kind, units, levels if kind != "real" or levels is not None else None):
        assert code is not None, f"vector_code refused a valid box {low}..{high} ({kind}, {units}, {levels}): {err}"
    if code is None:
        return
    n = data.draw(st.integers(0, 8))
    values = data.draw(
        st.lists(st.lists(st.one_of(finite, anything), min_size=code.dims, max_size=code.dims), min_size=n, max_size=n)
    )
    values = torch.tensor(values, dtype=torch.float64).reshape(n, code.dims)
    units_out, err = attempt(code.encode, values)
    event("encoded" if units_out is not None else "encode rejected")
    if units_out is None:
        assert torch.isnan(values).any() or "NaN" in str(err)
        return
    assert units_out.shape == (n, code.units)
    assert torch.isfinite(units_out).all() and (units_out >= 0).all() and (units_out <= 1).all()
    assert code.valid(units_out.round() if not code.continuous else units_out).shape == (n,)
    back = code.decode(units_out)
    assert back.shape == (n, code.dims)
    # Decoded values lie in the box (up to float rounding of the box's own width).
    slack = 1e-6 * (code.high - code.low).abs() + 1e-9
    assert ((back >= code.low - slack) & (back <= code.high + slack) | ~torch.isfinite(back)).all()


# ---------------------------------------------------------------------------------- creation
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


# -------------------------------------------------------------------------------- validation
def leaves(obj, prefix=""):
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            yield from leaves(value, f"{prefix}{f.name}.")
        else:
            yield f"{prefix}{f.name}", value


DEFAULTS = dict(leaves(ExperimentSettings()))
KEYS = sorted(DEFAULTS)
SECTIONS = [
    "task",
    "task.teacher",
    "task.input_code",
    "task.output_code",
    "network",
    "adaptation",
    "development",
    "selection",
    "creation",
    "stopping",
    "logging",
]
NAMES = [
    "sgd",
    "adam",
    "lbfgs",
    "criticality",
    "random",
    "igs",
    "genetic",
    "pool",
    "when_needed",
    "every_step",
    "general",
    "class_balanced",
    "incremental",
    "passive",
    "thermometer",
    "binary",
    "gray",
    "real",
    "cpu",
    "tool0",
    "base_link",
    "waist",
    "wrist_roll",
    "urdf/rvm1.urdf",
    "nope",
]
wild = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(NAMES),
    st.text(max_size=4),
    st.lists(st.one_of(st.integers(-2, 300), st.floats(-1, 1), st.sampled_from(NAMES)), max_size=6),
)


OPTIONS = {
    "method": ["incremental", "passive"],
    "adaptation.optimizer": ["sgd", "adam", "lbfgs"],
    "selection.strategy": ["criticality", "random", "igs"],
    "creation.source": ["genetic", "pool"],
    "creation.schedule": ["when_needed", "every_step"],
    "creation.reproductivity": ["general"],
    "task.input_code.kind": ["thermometer", "binary", "gray", "real"],
    "task.output_code.kind": ["thermometer", "binary", "gray", "real"],
}


def plausible(key, default):
    """Values near a field's default, of its type: many valid, some just outside the range."""
    if key in OPTIONS:
        return st.sampled_from(OPTIONS[key])
    if isinstance(default, bool):
        return st.booleans()
    if isinstance(default, int):
        return st.integers(min(0, default) - 1, 2 * abs(default) + 3)
    if isinstance(default, float):
        return st.floats(-0.1, 2 * abs(default) + 1)
    if isinstance(default, str):
        return st.sampled_from(NAMES + [default])
    if isinstance(default, list):
        return st.lists(st.sampled_from(default), min_size=0, max_size=len(default) + 1).map(
            lambda xs: xs if xs or not default else list(default)
        ) | st.just(list(default))
    return st.one_of(st.none(), st.integers(0, 12))  # optional fields (levels, resume, ...)


change = st.sampled_from(KEYS).flatmap(
    lambda k: st.tuples(st.just(k), st.one_of(plausible(k, DEFAULTS[k]), plausible(k, DEFAULTS[k]), wild))
)
no_break = st.just([])
breaks = st.lists(st.tuples(st.sampled_from(SECTIONS), st.sampled_from([None, 3, "x"])), min_size=1, max_size=1)

# A problem may name a key that depends on the one changed (the chain decides which joints exist).
TEACHER = {"task.teacher.urdf", "task.teacher.end_link", "task.teacher.root_link"}
DEPENDS = {
    "development.layer": {"network.hidden"},
    "network.max_hidden": {"network.hidden"},
    "task.teacher.joints": TEACHER,
    "task.teacher.home": TEACHER,
    "task.teacher.end_link": TEACHER,
    "task.teacher.urdf": TEACHER,
    "task.teacher.root_link": TEACHER,
    "task.workspace_low/high": {"task.workspace_low", "task.workspace_high"},
}


def explained(problem_key: str, changed: set[str]) -> bool:
    for c in changed:
        if c == problem_key or c.startswith(problem_key + ".") or problem_key.startswith(c + "."):
            return True
        for code in ("task.input_code", "task.output_code"):
            if c.startswith(code) and problem_key.startswith(code):
                return True
    return bool(DEPENDS.get(problem_key, set()) & changed) or (problem_key == "settings" and bool(changed))


def put(s, key, value):
    *parents, last = key.split(".")
    obj = s
    for p in parents:
        obj = getattr(obj, p)
    setattr(obj, last, value)


def tiny() -> ExperimentSettings:
    s = ExperimentSettings()
    s.task.input_code = CodeSettings("thermometer", 4)
    return s


@settings(max_examples=2 * EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(changes=st.lists(change, max_size=3), broken=st.one_of(no_break, no_break, no_break, breaks))
# Always tried: a net at its cap, one with less room than ν, and one with more.
@example(changes=[("network.max_hidden", 1)], broken=[])
@example(changes=[("network.max_hidden", 3)], broken=[])
@example(changes=[("network.max_hidden", 12)], broken=[])
@example(changes=[("adaptation.optimizer", "lbfgs"), ("adaptation.batch_size", 3)], broken=[])
@example(changes=[("adaptation.weight_decay", 0.1)], broken=[])
def test_validation_names_every_bad_key_or_lets_the_parts_build(changes, broken):
    s = tiny()
    for key, value in changes + broken:
        put(s, key, value)
    changed = {k for k, _ in changes + broken}
    try:
        validate_settings(s)
    except ConfigError as err:
        event("rejected")
        clear_error(err)
        assert err.problems
        for problem in err.problems:  # the tiny base is valid: each problem comes from a change
            assert explained(problem.split(":")[0], changed), (problem, changes, broken)
        return
    except Exception as err:  # noqa: BLE001
        raise AssertionError(f"validate_settings crashed: {type(err).__name__}: {err}") from err
    # Valid settings: every part they configure accepts them (cheap parts; the grid is not labelled).
    event(f"valid with {len(changes)} changes")
    assert not broken
    a, d, n, t = s.adaptation, s.development, s.network, s.task
    make_adaptation(a)  # every adaptation setting
    # What no constructor checks, the validator must: L-BFGS is full batch; weight decay is L-BFGS's alone.
    assert a.optimizer != "lbfgs" or a.batch_size == 0, (a.optimizer, a.batch_size)
    assert a.optimizer == "lbfgs" or not a.weight_decay, (a.optimizer, a.weight_decay)
    Development(d)
    Selection(s.selection)
    Creation(None, s.creation)
    net = GrowingMLP(3, 2, n.hidden, n.max_hidden, n.init_scale, n.new_unit_scale, n.function_preserving)
    below_cap = n.max_hidden is None or n.hidden[d.layer] < n.max_hidden
    assert net.can_grow(d.layer) is below_cap
    added = net.grow(d.nu, d.layer)
    room = d.nu if n.max_hidden is None else max(0, min(d.nu, n.max_hidden - n.hidden[d.layer]))
    assert added == room and net.hidden_sizes[d.layer] == n.hidden[d.layer] + room
    tt = t.teacher
    teacher = KinematicTeacher.from_urdf(
        resolve_path(tt.urdf),
        tt.end_link,
        tt.root_link,
        joints=list(tt.joints),
        home=list(tt.home),
        tolerance=tt.tolerance,
        rotation_tolerance=tt.rotation_tolerance,
        hand_down=tt.hand_down,
        max_iterations=tt.max_iterations,
        step_size=tt.step_size,
        patience=tt.patience,
    )
    code = vector_code(t.input_code.kind, t.input_code.units, t.workspace_low, t.workspace_high, t.input_code.levels)
    assert code.num_grid_points() <= 1_000_000
    vector_code(
        t.output_code.kind,
        t.output_code.units,
        teacher.angle_low.tolist(),
        teacher.angle_high.tolist(),
        t.output_code.levels,
    )
    torch.Generator().manual_seed(s.seed)
    torch.Generator().manual_seed(t.offgrid_seed)


def test_validation_rejects_what_is_not_settings():
    for thing in (None, {}, "config", 3):
        with pytest.raises(ConfigError, match="expected ExperimentSettings"):
            validate_settings(thing)
