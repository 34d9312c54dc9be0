"""Fuzzing validation with hypothesis: random changes to the settings, inside and outside their ranges.

Every input must give either a valid result or a clear error (a ValueError subclass with a message), never a
crash (IndexError, RuntimeError, ...); and an input inside the documented ranges must give a result: a part
that rejects everything fails here too. Valid settings build every part they configure.
"""

from __future__ import annotations

import dataclasses

import pytest
import torch
from helpers import EXAMPLES, clear_error
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.nets.adaptation import make_adaptation
from selfteach.nets.development import Development
from selfteach.nets.network import GrowingMLP
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.search.creation import Creation
from selfteach.search.selection import Selection
from selfteach.tasks.codes import vector_code
from selfteach.tasks.task import resolve_path
from selfteach.tasks.teacher import KinematicTeacher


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
    # growth in depth: its row reads the depth settings, the net's layers and widths, and the optimizer
    "development.max_layers": {
        "development.deepen_at",
        "development.new_layer",
        "development.layer",
        "network.hidden",
        "network.max_hidden",
        "adaptation.optimizer",
    },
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
