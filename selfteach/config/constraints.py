"""What one setting may be: the rules that ``settings.py`` attaches to its fields.

The model is scikit-learn's ``_parameter_constraints``: each field of a settings dataclass carries its
rule in its metadata (``setting(5, Interval(Integral, 1, None, closed="left"))``), ``ranges.py`` walks
the dataclasses and asks every rule once, before any work, and the parts of a run trust what they are
given. :meth:`Rule.check` says what is wrong with a value (None: nothing) as ``must be <allowed>, got
<value>``; the walker puts the setting's dotted key in front.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping as MappingABC
from collections.abc import Sequence
from dataclasses import MISSING, dataclass, field
from numbers import Integral, Real
from pathlib import Path
from typing import Any

__all__ = [
    "Rule",
    "Interval",
    "Options",
    "Boolean",
    "Sizes",
    "Vector",
    "Names",
    "Text",
    "Mapping",
    "Device",
    "OrNone",
    "setting",
    "RULE",
    "NONE_IS_OFF",
    "is_int",
    "is_real",
]

RULE = "rule"  # the metadata key of a field's rule
NONE_IS_OFF = "none_is_off"  # the metadata key of a section that may be None: an aid that is off


def is_int(v: Any) -> bool:
    """An integer, and not a bool (YAML's `true` is no count)."""
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def is_real(v: Any) -> bool:
    """A real number, and not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


class Rule:
    """What one setting may be."""

    def check(self, value: Any) -> str | None:
        """What is wrong with ``value`` (``must be ..., got ...``); None when it is allowed."""
        raise NotImplementedError


@dataclass(frozen=True)
class Interval(Rule):
    """A number of ``kind`` (``Integral`` or ``Real``) between ``low`` and ``high`` (None: unbounded).

    ``closed`` says which ends belong to it: ``left``, ``right``, ``both`` or ``neither`` (integers:
    both, always). Reals must be finite unless ``finite`` is False (then ±inf is allowed, NaN never).
    ``excluded`` integers are refused all the same, and ``why`` says why; ``note`` follows the range.
    """

    kind: type
    low: float | None = None
    high: float | None = None
    closed: str = "both"
    finite: bool = True
    excluded: tuple[int, ...] = ()
    why: str = ""
    note: str = ""

    def __post_init__(self) -> None:
        if self.kind not in (Integral, Real):
            raise TypeError(f"Interval kind must be numbers.Integral or numbers.Real, got {self.kind}")
        if self.closed not in ("left", "right", "both", "neither"):
            raise ValueError(f"closed must be left, right, both or neither, got {self.closed!r}")
        if self.kind is Integral and self.closed != "both" and (self.low, self.high) != (None, None):
            open_end = (self.closed in ("right", "neither") and self.low is not None) or (
                self.closed in ("left", "neither") and self.high is not None
            )
            if open_end:
                raise ValueError("an integer interval has closed ends: say low + 1 or high - 1")

    @property
    def low_open(self) -> bool:
        return self.closed in ("right", "neither")

    @property
    def high_open(self) -> bool:
        return self.closed in ("left", "neither")

    def allowed(self) -> str:
        low, high = self.low, self.high
        if self.kind is Integral:
            text = "an integer" + (
                f" in [{low}, {high}]"
                if low is not None and high is not None
                else f" >= {low}"
                if low is not None
                else f" <= {high}"
                if high is not None
                else ""
            )
        else:
            number = "a finite number" if self.finite else "a number"
            lo = "" if low is None else ("(" if self.low_open else "[") + f"{low:g}"
            hi = "" if high is None else f"{high:g}" + (")" if self.high_open else "]")
            if low is not None and high is not None:
                text = f"{number} in {lo}, {hi}"
            elif low is not None:
                text = f"{number} {'>' if self.low_open else '>='} {low:g}"
            elif high is not None:
                text = f"{number} {'<' if self.high_open else '<='} {high:g}"
            else:
                text = number
        return text + (f" ({self.note})" if self.note else "")

    def check(self, value: Any) -> str | None:
        if self.kind is Integral:
            ok = is_int(value)
        else:
            ok = is_real(value) and (math.isfinite(value) if self.finite else not math.isnan(value))
        if ok and self.low is not None:
            ok = value > self.low if self.low_open else value >= self.low
        if ok and self.high is not None:
            ok = value < self.high if self.high_open else value <= self.high
        if not ok:
            return f"must be {self.allowed()}, got {value!r}"
        if value in self.excluded:
            return f"must not be {value}{self.why}, got {value!r}"
        return None


@dataclass(frozen=True)
class Options(Rule):
    """One of the names in ``options`` (the order is the message's)."""

    options: tuple[str, ...]

    def check(self, value: Any) -> str | None:
        if not isinstance(value, str) or value not in self.options:
            return f"must be one of {', '.join(self.options)}; got {value!r}"
        return None


@dataclass(frozen=True)
class Boolean(Rule):
    """A switch: true or false (no 0, 1 or "yes")."""

    def check(self, value: Any) -> str | None:
        return None if isinstance(value, bool) else f"must be true or false, got {value!r}"


def _is_list(value: Any) -> bool:
    return isinstance(value, Sequence) and not isinstance(value, (str, bytes))


@dataclass(frozen=True)
class Sizes(Rule):
    """A non-empty list of integers >= ``low`` (hidden layer sizes)."""

    low: int = 1

    def check(self, value: Any) -> str | None:
        ok = _is_list(value) and len(value) > 0 and all(is_int(v) and v >= self.low for v in value)
        return None if ok else f"must be a non-empty list of sizes >= {self.low}, got {value!r}"


@dataclass(frozen=True)
class Vector(Rule):
    """A list of finite numbers, of ``length`` items when given."""

    length: int | None = None

    def check(self, value: Any) -> str | None:
        if not _is_list(value):
            return f"must be a list of {f'{self.length} ' if self.length else ''}numbers, got {value!r}"
        if not all(is_real(v) and math.isfinite(v) for v in value):
            return f"must hold finite numbers only, got {list(value)!r}"
        if self.length is not None and len(value) != self.length:
            return f"must have {self.length} values, got {len(value)}: {list(value)!r}"
        return None


@dataclass(frozen=True)
class Names(Rule):
    """A non-empty list of distinct names of ``what`` (a joint: the joints of a chain)."""

    what: str

    def check(self, value: Any) -> str | None:
        if not (_is_list(value) and len(value) > 0 and all(isinstance(v, str) for v in value)):
            return f"must be a non-empty list of {self.what} names, got {value!r}"
        if len(set(value)) != len(value):
            return f"names a {self.what} twice: {list(value)!r}"
        return None


@dataclass(frozen=True)
class Text(Rule):
    """A string described by ``what``; ``empty``: '' is allowed too; ``path``: a ``pathlib.Path`` is too."""

    what: str
    empty: bool = False
    path: bool = False

    def check(self, value: Any) -> str | None:
        ok = isinstance(value, (str, Path) if self.path else str) and (self.empty or str(value) != "")
        return None if ok else f"must be {self.what}, got {value!r}"


@dataclass(frozen=True)
class Mapping(Rule):
    """A mapping (of names to values) described by ``what``."""

    what: str

    def check(self, value: Any) -> str | None:
        return None if isinstance(value, MappingABC) else f"must be {self.what}, got {value!r}"


@dataclass(frozen=True)
class Device(Rule):
    """A torch device this version runs on: the CPU."""

    def check(self, value: Any) -> str | None:
        if isinstance(value, str) and value.startswith("cpu"):
            return None
        return f"must be 'cpu' (this version runs on the CPU only), got {value!r}"


@dataclass(frozen=True)
class OrNone(Rule):
    """None (the setting is off, or left to the code), or a value ``rule`` allows."""

    rule: Rule

    def check(self, value: Any) -> str | None:
        return None if value is None else self.rule.check(value)


def setting(default: Any = MISSING, rule: Rule | None = None, *, factory: Any = MISSING) -> Any:
    """A dataclass field with its default (or ``factory``) and the ``rule`` its values must keep."""
    metadata = {} if rule is None else {RULE: rule}
    if factory is not MISSING:
        return field(default_factory=factory, metadata=metadata)
    return field(default=default, metadata=metadata)
