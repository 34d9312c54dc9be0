"""The allowed range of every simple setting, in one place.

Both the constructors (``Adaptation``, ``Development``, ``Selection``, ``Creation``, ``Reachability``,
``Committee``, ``SelfTeacher``, ``GrowingMLP``'s scales, ``build_learner``'s device) and
``validation.settings_problems`` check a setting through this table, so the two can never disagree
and a message reads the same wherever it is raised: ``<key>: must be <allowed>, got <value>``.
Checks that involve several settings (lbfgs needs full batch, a hidden layer index must exist, the
URDF must fit the joints) stay in ``validation.py``.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "Rule",
    "integer",
    "real",
    "choice",
    "boolean",
    "sizes",
    "device",
    "RULES",
    "problem",
    "require",
    "value_of",
    "is_int",
    "is_real",
]


def is_int(v: Any) -> bool:
    """An integer, and not a bool (YAML's `true` is no count)."""
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def is_real(v: Any) -> bool:
    """A real number, and not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


@dataclass(frozen=True)
class Rule:
    """What one setting may be; :meth:`check` says what is wrong with a value (None: nothing)."""

    kind: str  # integer | real | choice | boolean | device
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    options: tuple[str, ...] = ()
    optional: bool = False  # None is allowed too
    excluded: tuple[int, ...] = ()  # integers in the range that are refused all the same ...
    why: str = ""  # ... and why, as the message says it

    def check(self, value: Any) -> str | None:
        if self.optional and value is None:
            return None
        if self.kind == "integer":
            text = integer(value, self.low, self.high)
            if text is None and value in self.excluded:
                text = f"must not be {value}{self.why}, got {value!r}"
            return text
        if self.kind == "real":
            return real(value, self.low, self.high, self.low_open, self.high_open)
        if self.kind == "choice":
            return choice(value, self.options)
        if self.kind == "device":
            return device(value)
        return boolean(value)


def integer(value: Any, low: int | None = None, high: int | None = None) -> str | None:
    allowed = (
        "an integer"
        + (f" >= {low}" if low is not None and high is None else "")
        + (f" in [{low}, {high}]" if low is not None and high is not None else "")
        + (f" <= {high}" if low is None and high is not None else "")
    )
    if not is_int(value) or (low is not None and value < low) or (high is not None and value > high):
        return f"must be {allowed}, got {value!r}"
    return None


def real(
    value: Any, low: float | None = None, high: float | None = None, low_open: bool = False, high_open: bool = False
) -> str | None:
    """A finite real in the interval; ``low_open``/``high_open`` exclude the end points."""
    lo = "" if low is None else ("(" if low_open else "[") + f"{low:g}"
    hi = "" if high is None else f"{high:g}" + (")" if high_open else "]")
    if low is not None and high is not None:
        allowed = f"a finite number in {lo}, {hi}"
    elif low is not None:
        allowed = f"a finite number {'>' if low_open else '>='} {low:g}"
    elif high is not None:
        allowed = f"a finite number {'<' if high_open else '<='} {high:g}"
    else:
        allowed = "a finite number"
    ok = is_real(value) and math.isfinite(value)
    if ok and low is not None:
        ok = value > low if low_open else value >= low
    if ok and high is not None:
        ok = value < high if high_open else value <= high
    return None if ok else f"must be {allowed}, got {value!r}"


def choice(value: Any, options: Sequence[str]) -> str | None:
    if not isinstance(value, str) or value not in options:
        return f"must be one of {', '.join(options)}; got {value!r}"
    return None


def sizes(value: Any, low: int = 1) -> str | None:
    """A non-empty list of integers >= ``low`` (hidden layer sizes)."""
    ok = (
        isinstance(value, Sequence)
        and not isinstance(value, str)
        and len(value) > 0
        and all(is_int(v) and v >= low for v in value)
    )
    return None if ok else f"must be a non-empty list of sizes >= {low}, got {value!r}"


def device(value: Any) -> str | None:
    """A torch device this version runs on: the CPU."""
    if isinstance(value, str) and value.startswith("cpu"):
        return None
    return f"must be 'cpu' (this version runs on the CPU only), got {value!r}"


def boolean(value: Any) -> str | None:
    return None if isinstance(value, bool) else f"must be true or false, got {value!r}"


def _int(low=None, high=None, optional=False) -> Rule:
    return Rule("integer", low, high, optional=optional)


def _real(low=None, high=None, low_open=False, high_open=False) -> Rule:
    return Rule("real", low, high, low_open, high_open)


def _choice(*options: str) -> Rule:
    return Rule("choice", options=tuple(options))


# The options of the choices live beside the code that implements them; they are repeated here
# only as names, and tests/test_ranges.py checks that the two lists agree.
RULES: dict[str, Rule] = {
    # adaptation (eq. 8, L-BFGS)
    "adaptation.optimizer": _choice("sgd", "adam", "lbfgs", "lm"),
    "adaptation.learning_rate": _real(0, low_open=True),
    "adaptation.momentum": _real(0, 1, high_open=True),
    "adaptation.batch_size": _int(0),
    "adaptation.precision": _real(0, 1, low_open=True, high_open=True),
    "adaptation.max_epochs": _int(1),
    "adaptation.weight_decay": _real(0),
    "adaptation.rtol": _real(0, low_open=True),
    "adaptation.check_every": _int(1),
    "adaptation.atol": _real(0),
    "adaptation.history_size": _int(1),
    "adaptation.stop_at_precision": Rule("boolean"),
    # development (eq. 9)
    "development.enabled": Rule("boolean"),
    "development.nu": _int(1),
    "development.interval": _int(1),
    "development.tolerance": _real(0, low_open=True),
    "development.criterion": _choice("absolute", "relative"),
    "development.min_gain": _real(0, 1, high_open=True),
    "development.max_stages_per_step": _int(1, optional=True),
    # selection (eq. 10)
    "selection.lam": _int(1),
    "selection.strategy": _choice("criticality", "random", "igs"),
    # creation (eq. 11-13, 15) and the creation aids of issue 11
    "creation.source": _choice("genetic", "pool"),
    "creation.pool": _choice("reachable", "box"),
    "creation.mu": _real(0, 1),
    "creation.offspring": _int(2),  # crossover breeds pairs
    "creation.schedule": _choice("when_needed", "every_step"),
    "creation.reproductivity": _choice("general", "class_balanced"),
    "creation.max_rounds": _int(1),
    "creation.brood": _int(0),
    "creation.immigrants": _int(0),
    "creation.genes": _choice("code", "real"),
    "creation.committee.size": Rule(
        "integer", 0, excluded=(1,), why=" (0: off, else >= 2: one network cannot disagree)"
    ),
    "creation.committee.hidden": _int(0),
    "creation.committee.max_iter": _int(1),
    "creation.committee.weight_decay": _real(0),
    "creation.committee.init_scale": _real(0, low_open=True),
    "creation.committee.score": _choice("deviation", "variance"),
    "creation.committee.power": _real(0),
    "creation.reachability.method": _choice("knn", "logistic", "shadow"),
    "creation.reachability.l2": _real(0),
    "creation.reachability.k": _int(1),
    "creation.reachability.radius": _real(0, low_open=True),
    "creation.reachability.threshold": _real(0, 1, high_open=True),
    "creation.reachability.shadow_angle": _real(0, 90, low_open=True, high_open=True),
    "creation.reachability.batch": _int(0),
    "creation.reachability.trust": _real(0),
    "creation.reachability.margin": _real(0),
    "creation.reachability.weight": _real(0),
    # the run
    "method": _choice("incremental", "passive"),
    "stopping.final_fit": Rule("boolean"),
    "seed_examples": _int(1),
    "device": Rule("device"),
    "logging.eval_every": _int(1),  # evaluate the grid and off-grid metrics every k selection steps
    # network (network.hidden's rule is ranges.sizes, which validation applies; GrowingMLP checks its own)
    "network.init_scale": _real(0),
    "network.new_unit_scale": _real(0),
    "network.output_activation": _choice("sigmoid", "identity"),
    "network.inputs": _choice("code", "coordinates"),
    "network.input_scaling": _choice("none", "centred"),
    "network.target_scaling": _choice("none", "standard", "pooled"),
    "network.members": _int(1),  # K nets trained as one batched model; 1: the single net
    "network.bootstrap": Rule("boolean"),
}


def value_of(settings: Any, key: str) -> Any:
    """The value of the dotted ``key`` in a settings object (None where a part is missing)."""
    for part in key.split("."):
        settings = getattr(settings, part, None)
    return settings


def problem(key: str, value: Any) -> str | None:
    """``key: what is wrong`` with ``value`` for the setting ``key`` of :data:`RULES`; None if fine."""
    text = RULES[key].check(value)
    return None if text is None else f"{key}: {text}"


def require(key: str, value: Any) -> Any:
    """``value`` if it is allowed for ``key``; else ValueError with the same message the validator gives."""
    text = problem(key, value)
    if text is not None:
        raise ValueError(text)
    return value
