"""Fuzzing the codes with hypothesis: any bit string, any box and any values.

Every input must give either a valid result or a clear error (a ValueError subclass with a message), never a
crash (IndexError, RuntimeError, ...); and an input inside the documented ranges must give a result: a part
that rejects everything fails here too.
"""

from __future__ import annotations

import math

import pytest
import torch
from helpers import FUZZ, attempt
from hypothesis import event, given
from hypothesis import strategies as st

from selfteach.tasks.codes import CODE_KINDS, make_code, vector_code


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
