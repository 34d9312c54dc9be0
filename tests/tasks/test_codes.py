"""Tests for selfteach.tasks.codes: round trips, code properties, validity of bit strings, errors."""

from __future__ import annotations

import itertools

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from selfteach.tasks.codes import (
    BinaryCode,
    GrayCode,
    RealCode,
    ThermometerCode,
    VectorCode,
    make_code,
    vector_code,
)

# One instance of each kind, with levels below 2**units where that matters.
CODES = {
    "binary": BinaryCode(4),
    "binary_short": BinaryCode(4, levels=11),
    "gray": GrayCode(4),
    "gray_short": GrayCode(4, levels=11),
    "thermometer": ThermometerCode(10),
    "real": RealCode(11),
}


def _int_of_bits(row: list[int]) -> int:
    """Read a bit list, most significant first, the slow and obvious way."""
    return int("".join(str(b) for b in row), 2)


# -- scalar codes ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(CODES))
def test_round_trip_every_integer_level(name):
    code = CODES[name]
    level = torch.arange(code.levels, dtype=torch.float32)
    units = code.encode(level)
    assert units.shape == (code.levels, code.units)
    assert ((units >= 0) & (units <= 1)).all()
    assert torch.equal(code.decode(units), level)
    assert code.valid(units).all()


@pytest.mark.parametrize("name", ["thermometer", "real"])
def test_round_trip_fractional_levels(name):
    code = CODES[name]
    g = torch.Generator().manual_seed(0)
    level = torch.rand(500, generator=g, dtype=torch.float64) * (code.levels - 1)
    back = code.decode(code.encode(level))
    torch.testing.assert_close(back, level, atol=1e-6, rtol=0)


def test_binary_known_values():
    code = BinaryCode(4)
    bits = code.encode(torch.tensor([0.0, 5.0, 10.0, 15.0, 4.6]))
    expected = torch.tensor([[0, 0, 0, 0], [0, 1, 0, 1], [1, 0, 1, 0], [1, 1, 1, 1], [0, 1, 0, 1]], dtype=torch.float32)
    assert torch.equal(bits, expected)


def test_gray_known_values_and_adjacency():
    code = GrayCode(4)
    bits = code.encode(torch.arange(16, dtype=torch.float32))
    # Reflected Gray code of n is n ^ (n >> 1): check against Python ints.
    expected = torch.tensor([[int(b) for b in f"{n ^ (n >> 1):04b}"] for n in range(16)], dtype=torch.float32)
    assert torch.equal(bits, expected)
    assert torch.equal((bits[1:] != bits[:-1]).sum(dim=1), torch.ones(15, dtype=torch.long))


def test_thermometer_adjacency_and_fractional_example():
    code = ThermometerCode(10)
    bits = code.encode(torch.arange(11, dtype=torch.float32))
    assert torch.equal((bits[1:] != bits[:-1]).sum(dim=1), torch.ones(10, dtype=torch.long))
    got = code.encode(torch.tensor([3.4]))
    expected = torch.tensor([[1, 1, 1, 0.4, 0, 0, 0, 0, 0, 0]])
    torch.testing.assert_close(got, expected)


def test_real_code_values():
    code = RealCode(11)
    torch.testing.assert_close(code.encode(torch.tensor([0.0, 5.0, 10.0])), torch.tensor([[0.0], [0.5], [1.0]]))
    assert code.continuous and not ThermometerCode(3).continuous
    assert code.valid(torch.tensor([[0.5], [1.5], [-0.1], [float("nan")]])).tolist() == [True, False, False, False]


def test_thermometer_decodes_outputs_clamped():
    code = ThermometerCode(3)
    out = torch.tensor([[1.3, -0.2, 0.5], [0.9, 0.8, 0.1]])
    torch.testing.assert_close(code.decode(out), torch.tensor([1.5, 1.8]))


def test_network_outputs_threshold_at_half():
    code = BinaryCode(3)
    out = torch.tensor([[0.9, 0.2, 0.51], [0.49, 0.7, 0.1], [0.5, 0.5, 0.0]])
    assert code.decode(out).tolist() == [5.0, 2.0, 6.0]  # exactly 0.5 reads as 1


@pytest.mark.parametrize("cls", [BinaryCode, GrayCode])
def test_random_bit_strings_integer_codes(cls):
    units, levels = 6, 37
    code = cls(units, levels)
    g = torch.Generator().manual_seed(1)
    bits = torch.randint(0, 2, (400, units), generator=g).float()
    rows = bits.long().tolist()
    if cls is BinaryCode:
        ints = [_int_of_bits(r) for r in rows]
    else:
        # Gray -> integer: prefix XOR of the bits, computed row by row independently of the code.
        ints = [_int_of_bits([sum(r[: k + 1]) % 2 for k in range(units)]) for r in rows]
    expected_valid = torch.tensor([n < levels for n in ints])
    assert expected_valid.any() and not expected_valid.all()  # the sample covers both cases
    assert torch.equal(code.valid(bits), expected_valid)
    decoded = code.decode(bits)
    assert torch.equal(decoded, torch.tensor([float(min(n, levels - 1)) for n in ints]))
    ok = expected_valid
    assert torch.equal(code.encode(decoded[ok]), bits[ok])


def test_random_bit_strings_thermometer():
    code = ThermometerCode(10)
    g = torch.Generator().manual_seed(2)
    bits = torch.randint(0, 2, (400, 10), generator=g).float()
    assert code.valid(bits).all()
    assert torch.equal(code.decode(bits), bits.sum(dim=1))


# -- VectorCode -----------------------------------------------------------------------------------
def rv_m1_input() -> VectorCode:
    return vector_code(
        "thermometer", 10, low=[-400.0, -400.0, -50.0], high=[400.0, 400.0, 470.0], names=["px", "py", "pz"]
    )


def test_vector_code_layout():
    vc = vector_code(["binary", "thermometer", "real"], [3, 4, 1], low=[0, 0, 0], high=[1, 2, 3], levels=[6, None, 7])
    assert vc.dims == 3 and vc.units == 8
    assert vc.slices == [slice(0, 3), slice(3, 7), slice(7, 8)]
    assert vc.levels.tolist() == [6, 5, 7] and vc.levels.dtype == torch.long
    assert vc.continuous and not rv_m1_input().continuous
    assert vc.low.dtype == torch.float32


def test_vector_round_trip_random_values():
    vc = rv_m1_input()
    assert vc.units == 30 and vc.num_grid_points() == 1331
    g = torch.Generator().manual_seed(3)
    u = torch.rand(1000, 3, generator=g)
    values = vc.low + u * (vc.high - vc.low)
    back = vc.decode(vc.encode(values))
    err = ((back - values).abs() / (vc.high - vc.low)).max()
    assert err < 1e-5


def test_vector_round_trip_mixed_codes_on_grid():
    vc = vector_code(
        ["binary", "gray", "thermometer", "real"],
        [4, 3, 6, 1],
        low=[-1, 0, 10, -5],
        high=[1, 1, 20, 5],
        levels=[11, 8, None, 9],
    )
    values = vc.grid_values()
    torch.testing.assert_close(vc.decode(vc.encode(values)), values)
    assert vc.valid(vc.encode(values)).all()


def test_encode_snaps_rounding_errors_but_keeps_fractions():
    vc = vector_code("thermometer", 5, low=[1.0], high=[2.0])
    # 1.2 is level 1 up to float32 rounding (1.0000002): it must give exactly one unit on.
    assert torch.equal(vc.encode(torch.tensor([[1.2]])), torch.tensor([[1.0, 0, 0, 0, 0]]))
    torch.testing.assert_close(vc.encode(torch.tensor([[1.25]])), torch.tensor([[1.0, 0.25, 0, 0, 0]]))
    exact = vector_code("thermometer", 5, low=[1.0], high=[2.0], snap=0.0)
    assert exact.encode(torch.tensor([[1.2]]))[0, 1] > 0
    with pytest.raises(ValueError, match="snap"):
        vector_code("thermometer", 5, low=[1.0], high=[2.0], snap=0.5)


def test_encode_clamps_outside_box():
    vc = vector_code("thermometer", 4, low=[0.0], high=[1.0])
    units = vc.encode(torch.tensor([[-3.0], [7.0]]))
    assert torch.equal(units, torch.tensor([[0.0, 0, 0, 0], [1, 1, 1, 1]]))


def test_grid_levels_shape_and_order():
    vc = vector_code("thermometer", [1, 2, 3], low=[0, 0, 0], high=[1, 1, 1])
    grid = vc.grid_levels()
    assert grid.shape == (2 * 3 * 4, 3) and grid.dtype == torch.long
    assert vc.num_grid_points() == 24
    assert grid.tolist() == [list(p) for p in itertools.product(range(2), range(3), range(4))]


def test_grid_values_endpoints():
    vc = rv_m1_input()
    values = vc.grid_values()
    assert values.shape == (1331, 3)
    torch.testing.assert_close(values[0], vc.low)
    torch.testing.assert_close(values[-1], vc.high)
    torch.testing.assert_close(values.min(dim=0).values, vc.low)
    torch.testing.assert_close(values.max(dim=0).values, vc.high)


def test_one_dimensional_grid():
    vc = vector_code("gray", 2, low=[0.0], high=[3.0])
    assert vc.grid_levels().tolist() == [[0], [1], [2], [3]]


# -- errors ---------------------------------------------------------------------------------------
def test_error_low_not_below_high():
    with pytest.raises(ValueError, match=r"'py'.*low=5.0.*high=5.0"):
        vector_code("thermometer", 4, low=[0, 5], high=[1, 5], names=["px", "py"])
    with pytest.raises(ValueError, match=r"index 0.*low=2.0.*high=1.0"):
        vector_code("thermometer", 4, low=[2], high=[1])


def test_error_not_finite():
    with pytest.raises(ValueError, match="finite"):
        vector_code("thermometer", 4, low=[0], high=[float("inf")])


def test_error_mismatched_lengths():
    codes = [ThermometerCode(3), ThermometerCode(3)]
    with pytest.raises(ValueError, match=r"len\(codes\), len\(low\) and len\(high\)"):
        VectorCode(codes, low=[0, 0], high=[1, 1, 1])
    with pytest.raises(ValueError, match="names"):
        VectorCode(codes, low=[0, 0], high=[1, 1], names=["a"])
    with pytest.raises(ValueError, match="units"):
        vector_code("thermometer", [3, 3, 3], low=[0, 0], high=[1, 1])


def test_error_unknown_kind():
    with pytest.raises(ValueError, match=r"'onehot'.*binary, gray, thermometer, real"):
        make_code("onehot", 4)


@pytest.mark.parametrize(
    "kind, units, levels",
    [("binary", 0, None), ("gray", -1, None), ("thermometer", 0, None), ("real", 2, 11), ("binary", 2.5, None)],
)
def test_error_bad_units(kind, units, levels):
    with pytest.raises(ValueError, match="units"):
        make_code(kind, units, levels)


@pytest.mark.parametrize("kind, levels", [("binary", 17), ("gray", 1), ("thermometer", 7)])
def test_error_bad_levels(kind, levels):
    with pytest.raises(ValueError, match="levels"):
        make_code(kind, 4, levels)


def test_binary_levels_message_names_range():
    with pytest.raises(ValueError, match=r"levels must be in \[2, 16\]"):
        BinaryCode(4, levels=20)


def test_error_wrong_columns_and_ndim():
    vc = rv_m1_input()
    with pytest.raises(ValueError, match=r"expected .*\(N, 3\), got \(5, 2\)"):
        vc.encode(torch.zeros(5, 2))
    with pytest.raises(ValueError, match=r"expected .*\(N, 30\), got \(5, 29\)"):
        vc.decode(torch.zeros(5, 29))
    with pytest.raises(ValueError, match=r"expected .*\(N, 30\), got \(30,\)"):
        vc.valid(torch.zeros(30))
    with pytest.raises(ValueError, match=r"expected shape \(N, 10\), got \(4, 9\)"):
        ThermometerCode(10).decode(torch.zeros(4, 9))
    with pytest.raises(ValueError, match=r"1-D"):
        ThermometerCode(10).encode(torch.zeros(4, 1))


def test_error_nan():
    vc = rv_m1_input()
    values = torch.zeros(3, 3)
    values[1, 2] = float("nan")
    with pytest.raises(ValueError, match="values contain NaN"):
        vc.encode(values)
    with pytest.raises(ValueError, match="level contains NaN"):
        ThermometerCode(3).encode(torch.tensor([1.0, float("nan")]))


# -- property: any bit string the GA can make is handled --------------------------------------------
PROPERTY_KINDS = ["binary", "gray", "thermometer"]
PROPERTY_UNITS = [4, 3, 5]
PROPERTY_LEVELS = [11, 6, None]
PROPERTY_TOTAL = sum(PROPERTY_UNITS)


@settings(max_examples=200, deadline=None)
@given(
    rows=st.lists(
        st.lists(st.integers(0, 1), min_size=PROPERTY_TOTAL, max_size=PROPERTY_TOTAL), min_size=1, max_size=20
    ),
    low=st.lists(st.floats(-1e3, 1e3), min_size=3, max_size=3),
    spread=st.lists(st.floats(0.1, 10.0), min_size=3, max_size=3),
)
def test_property_any_bit_string(rows, low, spread):
    # Widths scale with |low| so that the box spans many float32 steps (a box 1e-3 wide at 1e4 would
    # be a handful of representable numbers, which no code can resolve).
    high = [lo + max(1.0, abs(lo)) * f for lo, f in zip(low, spread)]
    vc = vector_code(PROPERTY_KINDS, PROPERTY_UNITS, low=low, high=high, levels=PROPERTY_LEVELS)
    bits = torch.tensor(rows, dtype=torch.float32)
    ok = vc.valid(bits)
    values = vc.decode(bits)
    assert ok.shape == (len(rows),) and values.shape == (len(rows), 3)
    assert torch.isfinite(values).all()
    v = values[ok]
    assert ((v >= vc.low) & (v <= vc.high)).all()
    # Valid binary/Gray parts re-encode to the same bits; a thermometer part to the same count of ones.
    again = vc.encode(v)
    assert torch.equal(again[:, :7], bits[ok][:, :7])
    assert torch.equal(again[:, 7:].sum(dim=1), bits[ok][:, 7:].sum(dim=1))
