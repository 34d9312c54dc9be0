"""The allowed range of every simple setting, read from the rules on the settings' fields.

Each field of a settings dataclass carries its rule (``selfteach.config.constraints``, attached in
``settings.py``); :func:`field_problems` walks the dataclass tree once and asks every rule, so a
message reads the same wherever a setting is judged: ``<dotted.key>: must be <allowed>, got <value>``.
The rules between settings are in ``selfteach.config.rules``; ``selfteach.run.validation`` asks both
before a run starts.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Collection, Mapping
from functools import cache
from typing import Any

from .constraints import NONE_IS_OFF, RULE, Rule
from .settings import ExperimentSettings

__all__ = [
    "FieldCheck",
    "field_problems",
    "params_problems",
    "argument_problems",
    "field_rules",
    "rule_of",
    "problem",
    "value_of",
]


@dataclasses.dataclass
class FieldCheck:
    """What the walk found: every problem as ``key: text``, and the keys it could not vouch for."""

    problems: list[str] = dataclasses.field(default_factory=list)
    # Keys whose value broke its rule, sections that are not their dataclass and aids that are off (None):
    # a rule between settings that reads one of them is not asked.
    unchecked: set[str] = dataclasses.field(default_factory=set)


@cache
def _sections(cls: type) -> dict[str, type]:
    """The fields of ``cls`` that are settings dataclasses themselves, with their classes."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls) if dataclasses.is_dataclass(hints[f.name])}


def field_problems(settings: Any, prefix: str = "", skip: Collection[str] = ()) -> FieldCheck:
    """Ask the rule of every field of ``settings`` (a settings dataclass; its keys begin with ``prefix``).

    Sections named in ``skip`` (dotted keys: settings the run does not use) are not looked at."""
    check = FieldCheck()
    _walk(settings, prefix, frozenset(skip), check)
    return check


def _walk(obj: Any, prefix: str, skip: frozenset[str], check: FieldCheck) -> None:
    kind: type = type(obj)  # as ``type``: mypy takes ``type[Any]`` for unhashable, which the cache refuses
    sections = _sections(kind)
    for f in dataclasses.fields(obj):
        key, value = prefix + f.name, getattr(obj, f.name)
        if f.name in sections:
            cls = sections[f.name]
            if key in skip or (value is None and f.metadata.get(NONE_IS_OFF)):
                check.unchecked.add(key)
            elif not isinstance(value, cls):
                check.problems.append(f"{key}: must be a section of {cls.__name__}, got {value!r}")
                check.unchecked.add(key)
            else:
                _walk(value, key + ".", skip, check)
            continue
        rule = f.metadata.get(RULE)
        text = None if rule is None else rule.check(value)
        if text is not None:
            check.problems.append(f"{key}: {text}")
            check.unchecked.add(key)


def params_problems(schema: type, params: Mapping[str, Any], prefix: str, owner: str) -> FieldCheck:
    """Ask the rules of a mapping's settings, declared as the fields of the dataclass ``schema`` (a task's
    ``Params``: its ``task.params``; their keys begin with ``prefix``, and ``owner`` says whose they are).

    Each key the schema does not declare is named; the others are asked their field's rule by
    :func:`field_problems`, as every other setting is, the schema's defaults standing in for those not given."""
    known = [f.name for f in dataclasses.fields(schema)]
    unknown = sorted(str(key) for key in params if key not in known)
    check = field_problems(schema(**{key: value for key, value in params.items() if key in known}), prefix)
    check.problems[:0] = [
        f"{prefix}{key}: is not a setting of the {owner} (known: {', '.join(known)})" for key in unknown
    ]
    check.unchecked |= {prefix + key for key in unknown}
    return check


def argument_problems(cls: type, values: Mapping[str, Any]) -> list[str]:
    """``name: what is wrong`` for each of ``values`` that the rule of the field of that name of ``cls`` (a
    settings dataclass) refuses: the settings' own rules asked of a part's arguments, for a caller who builds
    the part without settings (``KinematicTeacher``, ``GridTask``)."""
    rules: dict[str, Rule] = {f.name: f.metadata[RULE] for f in dataclasses.fields(cls) if RULE in f.metadata}
    texts = {name: rules[name].check(value) for name, value in values.items() if name in rules}
    return [f"{name}: {text}" for name, text in texts.items() if text is not None]


@cache
def field_rules() -> dict[str, Rule]:
    """Every field's rule by its dotted key, in the order the walk asks them."""
    rules: dict[str, Rule] = {}

    def collect(cls: type, prefix: str) -> None:
        sections = _sections(cls)
        for f in dataclasses.fields(cls):
            if f.name in sections:
                collect(sections[f.name], f"{prefix}{f.name}.")
            elif RULE in f.metadata:
                rules[prefix + f.name] = f.metadata[RULE]

    collect(ExperimentSettings, "")
    return rules


def rule_of(key: str) -> Rule:
    """The rule of the setting ``key`` (dotted, from the root of :class:`ExperimentSettings`)."""
    try:
        return field_rules()[key]
    except KeyError:
        raise KeyError(f"{key!r} is no setting with a rule") from None


def problem(key: str, value: Any) -> str | None:
    """``key: what is wrong`` with ``value`` for the setting ``key``; None if it is allowed."""
    text = rule_of(key).check(value)
    return None if text is None else f"{key}: {text}"


def value_of(settings: Any, key: str) -> Any:
    """The value of the dotted ``key`` in a settings object (None where a part is missing)."""
    for part in key.split("."):
        settings = getattr(settings, part, None)
    return settings
