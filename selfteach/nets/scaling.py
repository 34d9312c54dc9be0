"""What the net reads and emits: its inputs apart from the genome's code, and its targets standardised (METHOD.md §9).

The loop keeps every example's *input code* (the genome creation breeds, eq. 12-13) and its *coded
targets* (the output code's units, which eq. 10 and the metrics compare). The network need not
see either as it is:

- ``network.inputs``: ``code`` (the input units, as the paper does) or ``coordinates`` (the input
  code decoded to its position, one real input per coded axis, scaled to the workspace box), so a
  run may breed bit strings and still feed the net real coordinates.
- ``network.input_scaling``: ``none`` (units, or box-scaled coordinates, in [0, 1]) or ``centred``
  (mapped to [-1, 1]).
- ``network.target_scaling``: ``none``, ``standard`` (each output unit z-scored on D) or ``pooled``
  (centred per unit on D, divided by one common spread: the root mean square of the units' standard
  deviations, so every unit keeps the same scale relative to the others). The scale is refitted
  on D before every adaptation phase and the output layer re-expressed in the new scale (a linear
  output layer: exact), so the warm start keeps the net's function.

:class:`Scaling` holds these rules and the current target scale; :class:`ScaledNetwork` is the
network as the loop sees it: input code in, coded targets out (what criticality, selection, the
metrics and ``model.pt`` call), around the :class:`~selfteach.nets.network.GrowingMLP` that
adaptation trains on the scaled problem.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import torch
from torch import Tensor, nn

from .ensemble import GrowingEnsemble, members_of
from .network import GrowingMLP

__all__ = ["Scaling", "ScaledNetwork"]


class Scaling:
    """The maps between the loop's units and the net's: features of an input code, the target scale.

    ``decode`` turns input units (N, units) into coordinates (N, coded axes) and ``low``/``high`` are
    the coded axes' box; both are needed only with ``inputs='coordinates'``.
    """

    def __init__(
        self,
        inputs: str = "code",
        input_scaling: str = "none",
        target_scaling: str = "none",
        decode: Callable[[Tensor], Tensor] | None = None,
        low: Tensor | None = None,
        high: Tensor | None = None,
    ) -> None:
        if inputs == "coordinates" and (decode is None or low is None or high is None):
            raise ValueError("network.inputs=coordinates needs the input code's decoder and its box")
        self.inputs = inputs
        self.input_scaling = input_scaling
        self.target_scaling = target_scaling
        self.decode = decode
        self.low = None if low is None else torch.as_tensor(low, dtype=torch.float64)
        self.high = None if high is None else torch.as_tensor(high, dtype=torch.float64)
        self.mean: Tensor | None = None  # (outputs,) the target scale fitted on D; None: not yet fitted
        self.std: Tensor | None = None

    @classmethod
    def of_code(cls, code, inputs: str = "code", input_scaling: str = "none", target_scaling: str = "none") -> Scaling:
        """The scaling of a net on the input code ``code`` (a ``selfteach.tasks.codes.VectorCode``)."""
        return cls(inputs, input_scaling, target_scaling, decode=code.decode, low=code.low, high=code.high)

    @classmethod
    def from_state(cls, state: dict[str, Any] | None, code) -> Scaling:
        """A scaling saved by :meth:`state` (None: the paper's identity) on the input code ``code``."""
        if state is None:
            return cls.of_code(code)
        out = cls.of_code(code, state["inputs"], state["input_scaling"], state["target_scaling"])
        out.load_state(state)
        return out

    @property
    def identity(self) -> bool:
        """True when the net reads the input code and emits the coded targets as they are (the paper)."""
        return self.inputs == "code" and self.input_scaling == "none" and self.target_scaling == "none"

    @property
    def scales_targets(self) -> bool:
        return self.target_scaling != "none"

    # ------------------------------------------------------------------------------ inputs
    def _coordinates(self) -> tuple[Callable[[Tensor], Tensor], Tensor, Tensor]:
        """The decoder and the coded axes' box (low, high) that ``inputs='coordinates'`` needs (the constructor
        checks they are there)."""
        if self.decode is None or self.low is None or self.high is None:
            raise ValueError("network.inputs=coordinates needs the input code's decoder and its box")
        return self.decode, self.low, self.high

    def num_features(self, units: int) -> int:
        """How many inputs the net has for an input code of ``units`` units."""
        return units if self.inputs == "code" else int(self._coordinates()[1].numel())

    def features(self, units: Tensor) -> Tensor:
        """What the net reads for input units (N, units): the units, or the decoded coordinates, scaled."""
        if self.inputs == "code":
            x = units
        else:
            decode, low, high = self._coordinates()
            coords = decode(units).to(torch.float64)
            x = ((coords - low) / (high - low)).to(units.dtype)
        if self.input_scaling == "centred":
            x = 2.0 * x - 1.0
        return x

    # ----------------------------------------------------------------------------- targets
    @property
    def scale(self) -> tuple[Tensor, Tensor] | None:
        """The target scale (mean, std) fitted on D; None before the first fit."""
        return None if self.mean is None or self.std is None else (self.mean, self.std)

    def fit_targets(self, targets: Tensor) -> tuple[Tensor, Tensor] | None:
        """Refit the target scale on D's coded targets; returns the previous (mean, std), or None (no target
        scaling, or the first fit)."""
        if not self.scales_targets:
            return None
        t = targets.to(torch.float64)
        mean = t.mean(dim=0)
        std = t.std(dim=0, unbiased=False) if t.shape[0] > 1 else torch.zeros_like(mean)
        if self.target_scaling == "pooled":
            std = std.pow(2).mean().sqrt().expand_as(mean).clone()
        std = torch.where(std > 1e-12, std, torch.ones_like(std))  # a constant unit (or one example): no scale
        previous = self.scale
        self.mean, self.std = mean, std
        return previous

    def scale_targets(self, targets: Tensor) -> Tensor:
        scale = self.scale
        if not self.scales_targets or scale is None:
            return targets
        mean, std = scale
        return ((targets.to(torch.float64) - mean) / std).to(targets.dtype)

    def unscale(self, outputs: Tensor) -> Tensor:
        """Coded targets of the net's outputs (N, outputs) (as they are before the first fit)."""
        scale = self.scale
        if not self.scales_targets or scale is None:
            return outputs
        mean, std = scale
        return (outputs.to(torch.float64) * std + mean).to(outputs.dtype)

    def precision(self, precision: float) -> float:
        """``adaptation.precision`` (a coded unit's tolerance) in the net's target units.

        One number serves every unit, so it is the tolerance of the unit with the widest spread on D
        (``precision / max std``): no unit counts as fitted that would not count unscaled. With
        ``pooled`` every unit has the same spread and the map is exact."""
        if not self.scales_targets or self.std is None:
            return precision
        return float(precision / float(self.std.max()))

    # ------------------------------------------------------------------------------- state
    def state(self) -> dict[str, Any]:
        return {
            "inputs": self.inputs,
            "input_scaling": self.input_scaling,
            "target_scaling": self.target_scaling,
            "mean": None if self.mean is None else self.mean.clone(),
            "std": None if self.std is None else self.std.clone(),
        }

    def load_state(self, state: dict[str, Any]) -> None:
        for key in ("inputs", "input_scaling", "target_scaling"):
            if state[key] != getattr(self, key):
                raise ValueError(
                    f"network.{key}: the saved state has {state[key]!r}, the settings {getattr(self, key)!r}"
                )
        self.mean = None if state["mean"] is None else state["mean"].clone()
        self.std = None if state["std"] is None else state["std"].clone()


class ScaledNetwork(nn.Module):
    """The net as the loop sees it: input code in, coded targets out, around the trained ``core``."""

    def __init__(self, core: GrowingMLP | GrowingEnsemble, scaling: Scaling) -> None:
        super().__init__()
        self.core = core
        self.scaling = scaling

    @property
    def dtype(self) -> torch.dtype:
        return self.core.dtype

    @property
    def hidden_sizes(self) -> list[int]:
        return self.core.hidden_sizes

    @property
    def num_weights(self) -> int:
        return self.core.num_weights

    @property
    def output_activation(self) -> str:
        return self.core.output_activation

    @property
    def members(self) -> int:
        """K: 1 for a single net, an ensemble's size."""
        return len(members_of(self.core))

    def forward(self, units: Tensor) -> Tensor:
        s = self.scaling
        if s.identity:
            return self.core(units)
        return s.unscale(self.core(s.features(units)))

    def member_outputs(self, units: Tensor) -> Tensor:
        """Every member's coded outputs (K, N, O) (K = 1 for a single net); their mean is ``forward``."""
        s = self.scaling
        x = units if s.identity else s.features(units)
        return torch.stack([s.unscale(m(x)) for m in members_of(self.core)])

    @torch.no_grad()
    def refit_targets(self, targets: Tensor) -> None:
        """Refit the target scale on D and re-express the output layer in it (the same function).

        With linear output units out = W h + b in the old scale (m0, s0) gives the coded target
        s0·out + m0; in the new one (m1, s1) the layer W' = W s0/s1, b' = (s0 b + m0 − m1)/s1 gives the
        same (a net grown in depth scales its skip readouts R_l as W: out = W h + Σ R_l a_l + b). Before the first fit (m0, s0) = (0, 1): the net's raw outputs were the targets' scale."""
        previous = self.scaling.fit_targets(targets)
        current = self.scaling.scale
        if previous is None or current is None:  # no target scaling, or the first fit
            return
        (m0, s0), (m1, s1) = previous, current
        for net in members_of(self.core):  # every member's output layer (the mean is re-expressed with them)
            last = net.layers[-1]
            ratio = (s0 / s1).to(last.weight.dtype)
            last.weight.mul_(ratio.unsqueeze(1))
            for skip in net.skips:  # a net grown in depth reads lower layers too (nets/network.py): their rows
                skip.mul_(ratio.unsqueeze(1))
            last.bias.copy_(((last.bias.to(torch.float64) * s0 + m0 - m1) / s1).to(last.bias.dtype))
