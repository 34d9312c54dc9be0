"""A setting that shrinks as D grows: the frontier step and the movement's noise (METHOD.md §12)."""

from __future__ import annotations

__all__ = ["shrinking"]


def shrinking(start: float, end: float | None, shrink: int, examples: int) -> float:
    """``start`` with D empty, linearly to ``end`` at ``shrink`` examples and ``end`` beyond; ``start`` always
    where there is no end (``end`` None or ``shrink`` 0)."""
    if end is None or not shrink:
        return start
    return start + (end - start) * min(1.0, examples / shrink)
