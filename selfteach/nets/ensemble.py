"""The ensemble as the network: K growing MLPs of one shape, trained as one batched model (METHOD.md §11).

``network.members: K`` makes the learner's network a :class:`GrowingEnsemble`: K
:class:`~selfteach.nets.network.GrowingMLP` members with the same layer sizes, differing by their
initial weights (drawn one member after the other from the run's generator) and, with
``network.bootstrap``, by Poisson(1) bootstrap weights on the examples of D. Everything the loop
asks of a network it answers for the ensemble:

- ``forward`` is the members' mean: prediction, criticality (eq. 10), selection and every metric
  see the mean; :meth:`member_outputs` gives each member's (K, N, O).
- ``grow`` widens every member's ``Linear`` layers in place together, each member's new units drawn
  from the generator in turn (function preserving as for one net: zero outgoing weights); ``insert``
  deepens every member by a new top hidden layer the same way (each member's skip readout keeps its
  old output weights: :meth:`GrowingMLP.insert`).
- Adaptation evaluates the K members in one batched pass (:class:`~selfteach.nets.backprop.FlatMLP`
  with a leading member axis on one flat θ). The objective is the sum of the members' own (each member
  fits D); by default one L-BFGS minimises the sum, with ``adaptation.member_histories: true`` each
  member runs its own over that pass (:mod:`selfteach.nets.members`). An ensemble of K = 1
  would be the single net.
- ``state``/``from_state`` carry every member; :func:`network_from_state` reads either kind.

Members disagree where D says little (Krogh & Vedelsby 1994: the ensemble's error is the members'
mean error less their spread), which is also what the label-free criticality of ``creation.committee``
measures: with K > 1 it is read from the members, with no second set of nets.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import torch
from torch import Tensor, nn

from .network import GrowingMLP

if TYPE_CHECKING:
    from .network import ModuleListOf

__all__ = ["GrowingEnsemble", "members_of", "network_from_state", "bootstrap_weights"]


class GrowingEnsemble(nn.Module):
    """K >= 2 :class:`GrowingMLP` of one shape whose prediction is their mean; grows all of them together.

    ``GrowingEnsemble.build(k, in_features, out_features, generator=g, member_generator=m, **kwargs)``
    makes K members with the arguments of :class:`GrowingMLP`: member 0 draws from ``g`` exactly as the single net of a
    run would (so the run's own random stream, and with it every random pick, is the same for any K),
    members 1..K-1 from ``m``, one after the other, at construction and on every growth. ``m`` is part
    of the ensemble's state."""

    def __init__(self, members: Sequence[GrowingMLP], member_generator: torch.Generator | None = None) -> None:
        super().__init__()
        members = list(members)
        if len(members) < 2:
            raise ValueError(f"an ensemble needs at least 2 members, got {len(members)}")
        first = members[0]
        for i, m in enumerate(members[1:], 1):
            if (m.in_features, m.hidden_sizes, m.out_features, m.dtype, m.output_activation, m.skip_layers) != (
                first.in_features,
                first.hidden_sizes,
                first.out_features,
                first.dtype,
                first.output_activation,
                first.skip_layers,
            ):
                raise ValueError(f"ensemble member {i} differs in shape, dtype or output activation from member 0")
        self.members = cast("ModuleListOf[GrowingMLP]", nn.ModuleList(members))
        self.member_generator = member_generator
        for m in members[1:]:
            m.generator = member_generator

    @classmethod
    def build(
        cls,
        k: int,
        in_features: int,
        out_features: int,
        generator: torch.Generator | None = None,
        member_generator: torch.Generator | None = None,
        **kwargs: Any,
    ) -> GrowingEnsemble:
        first = GrowingMLP(in_features, out_features, generator=generator, **kwargs)
        rest = [GrowingMLP(in_features, out_features, generator=member_generator, **kwargs) for _ in range(int(k) - 1)]
        return cls([first, *rest], member_generator)

    # -------------------------------------------------------------- what GrowingMLP answers
    def _first(self) -> GrowingMLP:
        return self.members[0]

    @property
    def size(self) -> int:
        """K, the number of members."""
        return len(self.members)

    in_features = property(lambda self: self._first().in_features)
    out_features = property(lambda self: self._first().out_features)
    dtype = property(lambda self: self._first().dtype)
    output_activation = property(lambda self: self._first().output_activation)
    max_hidden = property(lambda self: self._first().max_hidden)
    init_scale = property(lambda self: self._first().init_scale)
    new_unit_scale = property(lambda self: self._first().new_unit_scale)
    function_preserving = property(lambda self: self._first().function_preserving)

    @property
    def generator(self) -> torch.Generator | None:
        return self._first().generator

    @generator.setter
    def generator(self, generator: torch.Generator | None) -> None:
        """The run's generator: member 0's (the others draw from ``member_generator``)."""
        self._first().generator = generator

    @property
    def hidden_sizes(self) -> list[int]:
        return self._first().hidden_sizes

    @property
    def skip_layers(self) -> list[int]:
        return self._first().skip_layers

    @property
    def depth(self) -> int:
        return self._first().depth

    @property
    def num_weights(self) -> int:
        """Every member's weights and biases: the per-presentation factor of T (K nets are K times the work)."""
        return sum(m.num_weights for m in self.members)

    def can_grow(self, layer: int = 0) -> bool:
        return self._first().can_grow(layer)

    def grow(self, n: int, layer: int = 0, optimizer: torch.optim.Optimizer | None = None) -> int:
        """Add up to ``n`` units to hidden layer ``layer`` of every member (in member order); how many each got."""
        added = [m.grow(n, layer, optimizer) for m in self.members]
        if len(set(added)) != 1:  # cannot happen: the members have one shape and one cap
            raise RuntimeError(f"ensemble members grew unequally: {added}")
        return added[0]

    def insert(self, units: int) -> int:
        """Insert a new top hidden layer of ``units`` units into every member (in member order, each drawing
        its new layer's weights from its own generator); returns ``units``."""
        return [m.insert(units) for m in self.members][0]

    def member_outputs(self, x: Tensor) -> Tensor:
        """Every member's outputs (K, N, out_features)."""
        return torch.stack([m(x) for m in self.members])

    def forward(self, x: Tensor) -> Tensor:
        """The members' mean output (N, out_features): the ensemble's prediction."""
        return self.member_outputs(x).mean(dim=0)

    def state(self) -> dict[str, Any]:
        """Checkpoint: every member's :meth:`GrowingMLP.state` and the members' generator (later growth)."""
        g = self.member_generator
        return {"members": [m.state() for m in self.members], "member_generator": None if g is None else g.get_state()}

    @classmethod
    def from_state(cls, state: dict[str, Any], generator: torch.Generator | None = None) -> GrowingEnsemble:
        """Rebuild a saved ensemble; ``generator`` grows member 0, the saved members' generator the rest."""
        member_generator = None
        if state.get("member_generator") is not None:
            member_generator = torch.Generator()
            member_generator.set_state(state["member_generator"])
        members = [GrowingMLP.from_state(s) for s in state["members"]]
        members[0].generator = generator
        return cls(members, member_generator)


def members_of(network: GrowingMLP | GrowingEnsemble) -> list[GrowingMLP]:
    """The single nets a network is made of: an ensemble's members, or the network itself."""
    return list(network.members) if isinstance(network, GrowingEnsemble) else [network]


def network_from_state(state: dict[str, Any], generator: torch.Generator | None = None) -> GrowingMLP | GrowingEnsemble:
    """The network a ``state()`` describes: one :class:`GrowingMLP` or a :class:`GrowingEnsemble`."""
    if "members" in state:
        return GrowingEnsemble.from_state(state, generator)
    return GrowingMLP.from_state(state, generator)


def bootstrap_weights(seed: int, members: int, examples: int, block: int = 256) -> Tensor:
    """Poisson(1) bootstrap counts (members, examples), float64, the same for an example whatever D's size.

    Example p's counts depend on ``seed`` and p alone (drawn in blocks of ``block`` examples, each from
    its own generator), so a member keeps its weights on the old examples when D grows, and a resumed
    run draws nothing."""
    out = torch.empty(members, examples, dtype=torch.float64)
    ones = torch.ones(members, block, dtype=torch.float64)
    for start in range(0, examples, block):
        g = torch.Generator().manual_seed(int(seed) * 1_000_003 + start // block)
        stop = min(start + block, examples)
        out[:, start:stop] = torch.poisson(ones, generator=g)[:, : stop - start]
    return out
