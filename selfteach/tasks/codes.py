"""Codes that turn values into unit activations and back (METHOD.md §4, §5.3).

The paper says only that a position uses 30 input units (3 x 10) and the joint angles use 24 output
units (4 x 6); the codes themselves are not given, so they are a configuration choice here. Every map
is a batched tensor operation over rows; the only Python loops run over dimensions (a handful).

A value v of one dimension in [low, high] is first turned into a real *level*
L = (v - low) / (high - low) * (levels - 1) in [0, levels - 1]; a `ScalarCode` maps levels to units.
Integer levels are the grid points the genetic search can produce; real levels are what a trained
network is asked about between grid points.

Default for the RV-M1 run: thermometer codes (every bit string is valid, and flipping one bit moves
one grid step, which is what a mutation should do; METHOD.md §5.3).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence

import torch
from torch import Tensor

from ..config.settings import CODE_KINDS

__all__ = [
    "ScalarCode",
    "BinaryCode",
    "GrayCode",
    "ThermometerCode",
    "RealCode",
    "CODE_KINDS",
    "make_code",
    "VectorCode",
    "vector_code",
]

# int64 holds the integer of at most 62 bits with room for 2**units itself.
_MAX_INTEGER_UNITS = 62
# A real code's levels are integers that float64 holds exactly (and int64 tensors hold at all).
_MAX_REAL_LEVELS = 2**53


def _float_dtype(t: Tensor) -> torch.dtype:
    """Pick the dtype for a result computed from `t`: its own if floating, else the default."""
    return t.dtype if t.is_floating_point() else torch.get_default_dtype()


def _check_int(name: str, value: object, minimum: int, maximum: int | None = None) -> int:
    """Return `value` as an int, or raise ValueError naming `name` and the allowed range."""
    allowed = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
    if isinstance(value, bool) or not isinstance(value, int):
        # numpy / torch integer scalars are fine; floats like 10.0 are not silently truncated.
        try:
            as_int = int(value.__index__())  # type: ignore[attr-defined]
        except (AttributeError, TypeError):
            raise ValueError(f"{name} must be an integer {allowed}, got {value!r}") from None
        value = as_int
    if value < minimum or (maximum is not None and value > maximum):
        raise ValueError(f"{name} must be {allowed}, got {value}")
    return value


class ScalarCode(abc.ABC):
    """Maps the level of ONE dimension to a group of unit activations and back.

    Attributes:
        units: number of units this code uses for one dimension.
        levels: number of distinct grid levels 0 .. levels-1.
        continuous: True if genes are real-valued (RealCode) rather than bits.
    """

    units: int
    levels: int
    continuous: bool = False

    @abc.abstractmethod
    def encode(self, level: Tensor) -> Tensor:
        """Turn (N,) float levels in [0, levels-1] into (N, units) activations in [0, 1]."""

    @abc.abstractmethod
    def decode(self, units: Tensor) -> Tensor:
        """Turn (N, units) activations (bits, or network outputs in (0, 1)) into (N,) float levels."""

    @abc.abstractmethod
    def valid(self, units: Tensor) -> Tensor:
        """Tell, for (N, units) bit strings, which rows decode to a valid level: (N,) bool."""

    # Shared argument checks: a wrong shape would otherwise broadcast silently into nonsense.
    def _check_level(self, level: Tensor) -> Tensor:
        if not isinstance(level, Tensor):
            level = torch.as_tensor(level, dtype=torch.get_default_dtype())
        if level.ndim != 1:
            raise ValueError(
                f"{type(self).__name__}.encode expected a 1-D level tensor (N,), got shape {tuple(level.shape)}"
            )
        if torch.isnan(level).any():
            raise ValueError(f"{type(self).__name__}.encode: level contains NaN")
        return level.to(_float_dtype(level))

    def _check_units(self, units: Tensor, method: str) -> Tensor:
        if not isinstance(units, Tensor):
            units = torch.as_tensor(units)
        if units.ndim != 2 or units.shape[1] != self.units:
            raise ValueError(
                f"{type(self).__name__}.{method} expected shape (N, {self.units}), got {tuple(units.shape)}"
            )
        return units

    def __repr__(self) -> str:
        return f"{type(self).__name__}(units={self.units}, levels={self.levels})"


class _IntegerCode(ScalarCode):
    """Base for codes that write an integer level as `units` bits, most significant unit first."""

    def __init__(self, units: int, levels: int | None = None) -> None:
        self.units = _check_int("units", units, 1, _MAX_INTEGER_UNITS)
        capacity = 2**self.units
        self.levels = capacity if levels is None else _check_int("levels", levels, 2, capacity)
        self.continuous = False

    # Subclasses choose how an integer level becomes the integer the bits spell, and back.
    @abc.abstractmethod
    def _to_word(self, n: Tensor) -> Tensor: ...

    @abc.abstractmethod
    def _from_bits(self, bits: Tensor) -> Tensor: ...

    def _shifts(self, device: torch.device) -> Tensor:
        return torch.arange(self.units - 1, -1, -1, device=device, dtype=torch.long)

    def _bits_to_int(self, bits: Tensor) -> Tensor:
        """Read (N, units) 0/1 long bits, most significant first, as (N,) integers."""
        return (bits << self._shifts(bits.device)).sum(dim=1)

    def encode(self, level: Tensor) -> Tensor:
        """Turn (N,) levels into (N, units) bits; levels are rounded (half to even) and clamped."""
        level = self._check_level(level)
        n = torch.round(level).clamp(0, self.levels - 1).long()
        word = self._to_word(n)
        bits = (word.unsqueeze(1) >> self._shifts(level.device)) & 1
        return bits.to(level.dtype)

    def _levels_of(self, units: Tensor) -> Tensor:
        # Thresholding at 0.5 lets network outputs in (0, 1) be read like bit strings.
        bits = (units >= 0.5).long()
        return self._from_bits(bits)

    def decode(self, units: Tensor) -> Tensor:
        """Turn (N, units) activations into (N,) levels, thresholding each unit at 0.5.

        A string whose integer is >= levels has no level; it is clamped to levels-1 so that decoding
        never fails, which means callers that must reject such strings have to check `valid()`.
        """
        units = self._check_units(units, "decode")
        n = self._levels_of(units).clamp(max=self.levels - 1)
        return n.to(_float_dtype(units))

    def valid(self, units: Tensor) -> Tensor:
        """Tell which (N, units) bit strings spell a level below `levels`: (N,) bool."""
        units = self._check_units(units, "valid")
        return self._levels_of(units) < self.levels


class BinaryCode(_IntegerCode):
    """Standard base-2 code of an integer level, most significant unit first."""

    def _to_word(self, n: Tensor) -> Tensor:
        return n

    def _from_bits(self, bits: Tensor) -> Tensor:
        return self._bits_to_int(bits)


class GrayCode(_IntegerCode):
    """Reflected binary Gray code of an integer level: adjacent levels differ in exactly one unit."""

    def _to_word(self, n: Tensor) -> Tensor:
        return n ^ (n >> 1)

    def _from_bits(self, bits: Tensor) -> Tensor:
        # Binary bit k is the XOR (parity) of Gray bits 0..k, most significant first.
        binary = torch.cumsum(bits, dim=1) % 2
        return self._bits_to_int(binary)


class ThermometerCode(ScalarCode):
    """Unary code: level L sets the first L units; decoded by the sum, so every bit string is valid.

    A real level gets one fractional unit (3.4 with 10 units -> 1, 1, 1, 0.4, 0, ..., 0), so a network
    trained on grid points is asked for targets that interpolate between them. One bit flip changes
    the decoded level by exactly one grid step (METHOD.md §5.3).
    """

    def __init__(self, units: int) -> None:
        self.units = _check_int("units", units, 1)
        self.levels = self.units + 1
        self.continuous = False

    def encode(self, level: Tensor) -> Tensor:
        """Turn (N,) levels in [0, units] into (N, units) activations: unit k = clamp(L - k, 0, 1)."""
        level = self._check_level(level)
        k = torch.arange(self.units, device=level.device, dtype=level.dtype)
        return (level.unsqueeze(1) - k).clamp(0.0, 1.0)

    def decode(self, units: Tensor) -> Tensor:
        """Turn (N, units) activations into (N,) levels: the sum of the activations clamped to [0, 1].

        For bit strings this is the count of ones; units out of order (0 before 1) still decode, which
        is what makes every string the genetic operators can produce valid.
        """
        units = self._check_units(units, "decode")
        return units.to(_float_dtype(units)).clamp(0.0, 1.0).sum(dim=1)

    def valid(self, units: Tensor) -> Tensor:
        """Tell which (N, units) bit strings are valid: all of them, for a thermometer code."""
        units = self._check_units(units, "valid")
        return torch.ones(units.shape[0], dtype=torch.bool, device=units.device)


class RealCode(ScalarCode):
    """One real-valued unit holding the level scaled into [0, 1] (genes mutated as reals, eq. 13)."""

    def __init__(self, levels: int) -> None:
        self.units = 1
        self.levels = _check_int("levels", levels, 2, _MAX_REAL_LEVELS)
        self.continuous = True

    def encode(self, level: Tensor) -> Tensor:
        """Turn (N,) levels into (N, 1) activations L / (levels-1), clamped to [0, 1]."""
        level = self._check_level(level)
        return (level / (self.levels - 1)).clamp(0.0, 1.0).unsqueeze(1)

    def decode(self, units: Tensor) -> Tensor:
        """Turn (N, 1) activations into (N,) levels clamp(unit, 0, 1) * (levels-1)."""
        units = self._check_units(units, "decode")
        return units[:, 0].to(_float_dtype(units)).clamp(0.0, 1.0) * (self.levels - 1)

    def valid(self, units: Tensor) -> Tensor:
        """Tell which (N, 1) genes are finite and within [0, 1]: (N,) bool."""
        units = self._check_units(units, "valid")
        u = units[:, 0]
        return torch.isfinite(u) & (u >= 0) & (u <= 1)


def make_code(kind: str, units: int, levels: int | None = None) -> ScalarCode:
    """Build one ScalarCode from its kind name ("binary", "gray", "thermometer", "real")."""
    if not isinstance(kind, str) or kind.lower() not in CODE_KINDS:
        raise ValueError(f"unknown code kind {kind!r}; allowed kinds: {', '.join(CODE_KINDS)}")
    kind = kind.lower()
    if kind == "binary":
        return BinaryCode(units, levels)
    if kind == "gray":
        return GrayCode(units, levels)
    if kind == "thermometer":
        units = _check_int("units", units, 1)
        if levels is not None and levels != units + 1:
            raise ValueError(f"a thermometer code with units={units} has levels={units + 1}, got levels={levels}")
        return ThermometerCode(units)
    # real
    if units != 1:
        raise ValueError(f"units must be 1 for a real code, got {units!r}")
    if levels is None:
        raise ValueError("levels is required for a real code (it fixes the grid)")
    return RealCode(levels)


def _as_vector(name: str, x: Sequence[float] | Tensor) -> Tensor:
    """Turn `low` or `high` into a 1-D float64 tensor for checking, naming it on failure."""
    t = torch.as_tensor(x, dtype=torch.float64).detach().cpu()
    if t.ndim != 1:
        raise ValueError(f"{name} must be 1-D (one number per dimension), got shape {tuple(t.shape)}")
    return t


class VectorCode:
    """Codes a D-dimensional value vector within a box [low, high] into concatenated units.

    Dimension d uses `codes[d]` on the units `slices[d]`. Values are mapped to real levels
    L = (v - low) / (high - low) * (levels - 1) (linear, per dimension) before the scalar code sees
    them. Results are computed in the dtype of floating inputs, else in `dtype`; the box tensors follow
    the input's device.

    `encode` moves a level within `snap` (level units) of an integer onto that integer: a decoded grid
    value carries float rounding (level 1.0000002), and without snapping it would re-encode with a
    stray fractional thermometer unit instead of the bits it came from. The default (None) sizes the
    tolerance per dimension from the float resolution of `dtype` (about 2e-5 levels for the RV-M1 box
    in float32), far below anything interpolation cares about; 0 turns snapping off.
    """

    def __init__(
        self,
        codes: Sequence[ScalarCode],
        low: Sequence[float] | Tensor,
        high: Sequence[float] | Tensor,
        names: Sequence[str] | None = None,
        dtype: torch.dtype = torch.float32,
        snap: float | None = None,
    ) -> None:
        codes = tuple(codes)
        for i, c in enumerate(codes):
            if not isinstance(c, ScalarCode):
                raise ValueError(f"codes[{i}] must be a ScalarCode, got {type(c).__name__}")
        low64, high64 = _as_vector("low", low), _as_vector("high", high)
        if not (len(codes) == len(low64) == len(high64)):
            raise ValueError(
                f"len(codes), len(low) and len(high) must match, got {len(codes)}, {len(low64)} and {len(high64)}"
            )
        if len(codes) == 0:
            raise ValueError("codes must hold at least one dimension, got none")
        if names is None:
            names = [f"dim{i}" for i in range(len(codes))]
        names = [str(n) for n in names]
        if len(names) != len(codes):
            raise ValueError(f"len(names) must equal len(codes), got {len(names)} and {len(codes)}")
        for i, (n, lo, hi) in enumerate(zip(names, low64.tolist(), high64.tolist())):
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ValueError(f"dimension {n!r} (index {i}): low and high must be finite, got low={lo}, high={hi}")
            if not lo < hi:
                raise ValueError(f"dimension {n!r} (index {i}): low must be < high, got low={lo}, high={hi}")

        self.codes = codes
        self.names = names
        self.dtype = dtype
        self.dims = len(codes)
        self.low = low64.to(dtype)
        self.high = high64.to(dtype)
        self.levels = torch.tensor([c.levels for c in codes], dtype=torch.long)
        if snap is None:
            # A value's rounding error is a few ulps of max(|low|, |high|); in level units that is
            # eps * magnitude / step. 16 ulps cover lerp, subtract, divide and scale with room to spare.
            magnitude = torch.maximum(torch.maximum(low64.abs(), high64.abs()), high64 - low64)
            step = (high64 - low64) / (self.levels.to(torch.float64) - 1)
            self.snap = (16 * torch.finfo(dtype).eps * magnitude / step).to(dtype)
        else:
            if not (math.isfinite(snap) and 0.0 <= snap < 0.5):
                raise ValueError(f"snap must be in [0, 0.5) level units, got {snap}")
            self.snap = torch.full((self.dims,), float(snap), dtype=dtype)
        self.continuous = any(c.continuous for c in codes)
        self.slices: list[slice] = []
        start = 0
        for c in codes:
            self.slices.append(slice(start, start + c.units))
            start += c.units
        self.units = start

    # -- checks -------------------------------------------------------------------------------
    def _check(self, x: Tensor, columns: int, what: str, method: str) -> Tensor:
        if not isinstance(x, Tensor):
            x = torch.as_tensor(x)
        if x.ndim != 2 or x.shape[1] != columns:
            raise ValueError(f"VectorCode.{method} expected {what} of shape (N, {columns}), got {tuple(x.shape)}")
        return x

    def _box(self, like: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        dtype = like.dtype if like.is_floating_point() else self.dtype
        dev = like.device
        return (self.low.to(dev, dtype), self.high.to(dev, dtype), (self.levels - 1).to(dev, dtype))

    # -- maps -----------------------------------------------------------------------------------
    def value_to_level(self, values: Tensor) -> Tensor:
        """Turn (N, D) values into (N, D) real levels (v - low) / (high - low) * (levels - 1); no clamping."""
        values = self._check(values, self.dims, "values", "value_to_level")
        low, high, top = self._box(values)
        return (values.to(low.dtype) - low) / (high - low) * top

    def level_to_value(self, levels: Tensor) -> Tensor:
        """Turn (N, D) real or integer levels into (N, D) values low + L / (levels - 1) * (high - low)."""
        levels = self._check(levels, self.dims, "levels", "level_to_value")
        low, high, top = self._box(levels)
        # lerp is exact at both ends, so level 0 and levels-1 give low and high to the last bit.
        return torch.lerp(low, high, levels.to(low.dtype) / top)

    def encode(self, values: Tensor) -> Tensor:
        """Turn (N, D) values into (N, units) activations.

        Values outside [low, high] are clamped to the box (their level to [0, levels-1]), because a
        code has no units for them; NaN raises ValueError instead of being coded as some level.
        """
        values = self._check(values, self.dims, "values", "encode")
        if values.is_floating_point() and torch.isnan(values).any():
            raise ValueError("VectorCode.encode: values contain NaN")
        levels = self.value_to_level(values)
        top = (self.levels - 1).to(levels.device, levels.dtype)
        levels = torch.minimum(levels.clamp(min=0.0), top)
        nearest = torch.round(levels)
        snap = self.snap.to(levels.device, levels.dtype)
        levels = torch.where((levels - nearest).abs() <= snap, nearest, levels)
        return torch.cat([c.encode(levels[:, d]) for d, c in enumerate(self.codes)], dim=1)

    def decode(self, units: Tensor) -> Tensor:
        """Turn (N, units) activations into (N, D) values; invalid strings decode clamped (see `valid`)."""
        units = self._check(units, self.units, "units", "decode")
        levels = torch.stack([c.decode(units[:, s]) for c, s in zip(self.codes, self.slices)], dim=1)
        return self.level_to_value(levels)

    def valid(self, units: Tensor) -> Tensor:
        """Tell which (N, units) strings are valid in every dimension: (N,) bool."""
        units = self._check(units, self.units, "units", "valid")
        ok = torch.stack([c.valid(units[:, s]) for c, s in zip(self.codes, self.slices)], dim=1)
        return ok.all(dim=1)

    # -- grid -----------------------------------------------------------------------------------
    def grid_levels(self) -> Tensor:
        """List every combination of integer levels: (prod(levels), D) long, first dimension slowest."""
        axes = [torch.arange(int(n)) for n in self.levels]
        mesh = torch.meshgrid(*axes, indexing="ij")
        return torch.stack([m.reshape(-1) for m in mesh], dim=1)

    def grid_values(self) -> Tensor:
        """List the values of every grid point, in the order of `grid_levels()`: (prod(levels), D)."""
        return self.level_to_value(self.grid_levels())

    def num_grid_points(self) -> int:
        """Count the grid points: the product of the levels of all dimensions."""
        return int(math.prod(int(n) for n in self.levels))

    def __repr__(self) -> str:
        dims = ", ".join(
            f"{n}: {c!r} [{lo:g}, {hi:g}]"
            for n, c, lo, hi in zip(self.names, self.codes, self.low.tolist(), self.high.tolist())
        )
        return f"VectorCode({dims})"


def _broadcast(name: str, x: object, dims: int) -> list:
    """Repeat a scalar argument over `dims` dimensions, or check a per-dimension one has `dims` items."""
    if isinstance(x, str) or x is None or not isinstance(x, Sequence):
        return [x] * dims
    x = list(x)
    if len(x) != dims:
        raise ValueError(f"{name} must be one value or one per dimension ({dims}), got {len(x)}")
    return x


def vector_code(
    kind: str | Sequence[str],
    units: int | Sequence[int],
    low: Sequence[float] | Tensor,
    high: Sequence[float] | Tensor,
    levels: int | Sequence[int | None] | None = None,
    names: Sequence[str] | None = None,
    dtype: torch.dtype = torch.float32,
    snap: float | None = None,
) -> VectorCode:
    """Build a VectorCode with one ScalarCode per dimension; scalar arguments apply to every dimension."""
    dims = len(_as_vector("low", low))
    kinds = _broadcast("kind", kind, dims)
    units_ = _broadcast("units", units, dims)
    levels_ = _broadcast("levels", levels, dims)
    codes = [make_code(k, u, lv) for k, u, lv in zip(kinds, units_, levels_)]
    return VectorCode(codes, low, high, names=names, dtype=dtype, snap=snap)
