"""The dotted keys a setting can be given by (``stopping.max_queries``), read from the settings' dataclasses, and
the nearest of them to a misspelt one: what a command line or a composition that names no setting is told.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import typing

from .settings import ExperimentSettings

__all__ = ["setting_keys", "open_keys", "key_problem"]


def _walk(schema: type, prefix: str, leaves: list[str], nodes: list[str], open_: list[str]) -> None:
    hints = typing.get_type_hints(schema)
    for f in dataclasses.fields(schema):
        key = f"{prefix}{f.name}"
        kind = hints[f.name]
        args = [a for a in typing.get_args(kind) if a is not type(None)]
        inner = args[0] if typing.get_origin(kind) is typing.Union and len(args) == 1 else kind
        if isinstance(inner, type) and dataclasses.is_dataclass(inner):
            nodes.append(key)
            _walk(inner, f"{key}.", leaves, nodes, open_)
        else:
            leaves.append(key)
            if typing.get_origin(inner) in (dict, list, tuple):  # task.params.<any>, task.workspace_low.0
                open_.append(key)


@functools.cache
def _schema(schema: type) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
    leaves: list[str] = []
    nodes: list[str] = []
    open_: list[str] = []
    _walk(schema, "", leaves, nodes, open_)
    return tuple(leaves), tuple(nodes), tuple(open_)


def setting_keys(schema: type = ExperimentSettings) -> tuple[str, ...]:
    """Every setting's dotted key, ``name`` .. ``logging.coverage_mm``, in the order the dataclasses list them."""
    return _schema(schema)[0]


def open_keys(schema: type = ExperimentSettings) -> tuple[str, ...]:
    """The settings that hold a mapping or a list, below which any key may follow (``task.params.radius``)."""
    return _schema(schema)[2]


def key_problem(key: str, schema: type = ExperimentSettings, extra: tuple[str, ...] = ()) -> str | None:
    """None if ``key`` names a setting or a section of ``schema`` (or lies below a mapping such as ``task.params``)
    or one of ``extra`` (the config groups: ``experiment``); else one line naming it and the nearest known key:
    ``stoping.max_queries: no such setting; did you mean stopping.max_queries?``."""
    leaves, nodes, open_ = _schema(schema)
    if key in leaves or key in nodes or key in extra or any(key.startswith(f"{k}.") for k in open_):
        return None
    known = leaves + nodes + tuple(k for k in extra if k not in nodes)
    near = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    if not near:  # a section misspelt alone ("stoping.x"): the nearest key whose section is nearest
        head, _, rest = key.partition(".")
        sections = difflib.get_close_matches(head, [k for k in nodes if "." not in k], n=1, cutoff=0.6)
        if sections and rest:
            below = [k for k in known if k.startswith(f"{sections[0]}.")]
            near = difflib.get_close_matches(f"{sections[0]}.{rest}", below, n=1, cutoff=0.0)
        elif sections:
            near = sections
    if near:
        return f"{key}: no such setting; did you mean {near[0]}?"
    listed = ", ".join(k for k in nodes if "." not in k)
    return (
        f"{key}: no such setting (the settings' sections: {listed}; top-level: "
        + ", ".join(k for k in leaves if "." not in k)
        + ")"
    )
