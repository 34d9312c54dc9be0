"""The learner's network: a multilayer perceptron with sigmoid hidden units that can grow its hidden layers
in width (``grow``) and in depth (``insert``), both function preserving."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any, Generic, TypeVar, cast, overload

import torch
from torch import Tensor, nn

M = TypeVar("M", bound=nn.Module)

if TYPE_CHECKING:

    class ModuleListOf(nn.ModuleList, Generic[M]):
        """For the type checker only: an ``nn.ModuleList`` whose items are all ``M`` (torch types them as
        ``Module``). At run time the list is a plain ``nn.ModuleList``; ``cast`` one to this type."""

        def __iter__(self) -> Iterator[M]: ...

        @overload
        def __getitem__(self, idx: slice) -> ModuleListOf[M]: ...

        @overload
        def __getitem__(self, idx: int) -> M: ...

        def __getitem__(self, idx: int | slice) -> M | ModuleListOf[M]: ...


def _uniform(shape: tuple[int, ...], scale: float, generator: torch.Generator | None, like: Tensor) -> Tensor:
    # Drawn on the generator's own device so that one seed gives one network on any device.
    device = generator.device if generator is not None else torch.device("cpu")
    draw = torch.rand(shape, generator=generator, device=device, dtype=torch.float64)
    return ((2.0 * draw - 1.0) * scale).to(device=like.device, dtype=like.dtype)


class GrowingMLP(nn.Module):
    """MLP (eq. 3-5) with sigmoid hidden units whose hidden layers are widened in place during development.

    Every hidden layer is followed by the logistic sigmoid of eq. 4. The output layer is too with
    ``output_activation="sigmoid"`` (the paper: outputs in (0, 1) like its binary-coded targets) and
    is linear with ``"identity"`` (as regression MLPs have it; ``rvm1`` and every baseline).
    ``grow`` is the development step: it adds hidden units to a layer without replacing the ``nn.Linear`` modules, and with
    ``function_preserving`` the new units start with zero outgoing weights, so the network computes
    exactly the same function right after growing and training carries on where it was.

    ``insert`` grows in depth: a new top hidden layer between the last hidden layer and the output.
    With sigmoid units no layer can be inserted as an exact identity (Net2Net's deeper operator is
    exact only for piecewise-linear units; a near-identity sigmoid layer tanh(a·x)/a-style needs output
    weights of order 1/a to be accurate, which the weight decay and the line search would not survive).
    So the insertion is exact by a *skip readout*: the output layer keeps reading the old top layer
    through its old weights (which become a skip block ``skips[j]``, a linear map from that hidden
    layer to the output pre-activations), and reads the new layer through zero weights:

        out = W_o a_top + Σ_{l ∈ skip_layers} R_l a_l + b_o,    a_top = σ(W a_{top−1} + b) (the new layer)

    so right after ``insert`` the outputs are the old ones exactly (the new layer's incoming weights
    are random, its outgoing zero, as a widened layer's new units are). A net with no skip layers
    (every net that never inserted one) is the plain MLP, computed exactly as before.

    Args:
        in_features: number of input units (>= 1).
        out_features: number of output units (>= 1).
        hidden: sizes of the hidden layers, at least one layer, every size >= 1.
        max_hidden: cap on the size of every hidden layer; ``None`` means no cap.
        init_scale: initial weights and biases are uniform in ``[-init_scale, init_scale]``.
        new_unit_scale: incoming weights and biases of grown units (and their outgoing weights when
            not function preserving) are uniform in ``[-new_unit_scale, new_unit_scale]``.
        function_preserving: grown units get zero outgoing weights, leaving the outputs unchanged.
        generator: source of every random weight, at construction and when growing; ``None`` uses
            torch's global generator.
        dtype: floating dtype of the parameters.
        output_activation: ``"sigmoid"`` (eq. 4 on the output layer too: outputs in (0, 1)) or
            ``"identity"`` (linear output units, as regression MLPs have them; hidden units stay sigmoid).
        skip_layers: hidden layers below the top whose activations the output layer reads too (the skip
            readouts an ``insert`` leaves); their weights start at zero. Empty: the plain MLP.
    """

    def __init__(
        self,
        in_features: int,
        out_features: int,
        hidden: Sequence[int] = (1,),
        max_hidden: int | None = None,
        init_scale: float = 0.5,
        new_unit_scale: float = 0.1,
        function_preserving: bool = True,
        generator: torch.Generator | None = None,
        dtype: torch.dtype = torch.float32,
        output_activation: str = "sigmoid",
        skip_layers: Sequence[int] = (),
    ) -> None:
        super().__init__()
        hidden = [int(h) for h in hidden]
        skip_layers = [int(layer) for layer in skip_layers]
        if in_features < 1:
            raise ValueError(f"in_features must be >= 1, got {in_features}")
        if out_features < 1:
            raise ValueError(f"out_features must be >= 1, got {out_features}")
        if len(hidden) < 1:
            raise ValueError("hidden must name at least one hidden layer, got an empty sequence")
        if any(h < 1 for h in hidden):
            raise ValueError(f"hidden sizes must all be >= 1, got hidden={hidden}")
        if max_hidden is not None and max_hidden < max(hidden):
            raise ValueError(f"max_hidden={max_hidden} is smaller than a hidden size in {hidden}")
        if not dtype.is_floating_point:
            raise ValueError(f"dtype must be a floating dtype, got {dtype}")
        if skip_layers != sorted(set(skip_layers)) or any(not 0 <= layer < len(hidden) - 1 for layer in skip_layers):
            raise ValueError(
                f"skip_layers must be distinct hidden layers below the top, in increasing order, in "
                f"[0, {len(hidden) - 1}), got {skip_layers}"
            )

        self.in_features = int(in_features)
        self.out_features = int(out_features)
        self.max_hidden = None if max_hidden is None else int(max_hidden)
        self.init_scale = float(init_scale)
        self.new_unit_scale = float(new_unit_scale)
        self.function_preserving = bool(function_preserving)
        self.dtype = dtype
        self.output_activation = output_activation
        self.generator = generator

        sizes = [self.in_features, *hidden, self.out_features]
        self.layers = cast(
            "ModuleListOf[nn.Linear]",
            nn.ModuleList(nn.Linear(fan_in, fan_out, dtype=dtype) for fan_in, fan_out in zip(sizes[:-1], sizes[1:])),
        )
        with torch.no_grad():
            for linear in self.layers:
                linear.weight.copy_(_uniform(tuple(linear.weight.shape), init_scale, generator, linear.weight))
                linear.bias.copy_(_uniform(tuple(linear.bias.shape), init_scale, generator, linear.bias))
        # the skip readouts (O, h_l), one per skip layer; none for a plain MLP (no state_dict entries then)
        self.skip_layers = skip_layers
        self.skips = nn.ParameterList(
            nn.Parameter(torch.zeros(self.out_features, hidden[layer], dtype=dtype)) for layer in skip_layers
        )

    def forward(self, x: Tensor) -> Tensor:
        """Map inputs ``(N, in_features)`` to outputs ``(N, out_features)`` (in (0, 1) for sigmoid outputs)."""
        x = x.to(self.dtype)
        *hidden, output = self.layers  # not layers[:-1]: slicing builds a new ModuleList every pass
        if self.skip_layers:
            acts = []
            for linear in hidden:
                x = torch.sigmoid(linear(x))
                acts.append(x)
            x = output(x)
            for layer, weight in zip(self.skip_layers, self.skips):
                x = x + acts[layer] @ weight.T
        else:
            for linear in hidden:
                x = torch.sigmoid(linear(x))
            x = output(x)
        return x if self.output_activation == "identity" else torch.sigmoid(x)

    @property
    def hidden_sizes(self) -> list[int]:
        """Current number of units in each hidden layer."""
        return [linear.out_features for linear in self.layers[:-1]]

    @property
    def num_weights(self) -> int:
        """All weights and biases; the per-presentation factor of T (weight modifications)."""
        return sum(p.numel() for p in self.parameters())

    @property
    def depth(self) -> int:
        """The number of hidden layers."""
        return len(self.layers) - 1

    def _check_layer(self, layer: int) -> None:
        if not 0 <= layer < len(self.layers) - 1:
            raise ValueError(f"layer must index a hidden layer in [0, {len(self.layers) - 1}), got {layer}")

    def can_grow(self, layer: int = 0) -> bool:
        """Whether hidden layer ``layer`` is still below ``max_hidden``."""
        self._check_layer(layer)
        return self.max_hidden is None or self.hidden_sizes[layer] < self.max_hidden

    def grow(self, n: int, layer: int = 0, optimizer: torch.optim.Optimizer | None = None) -> int:
        """Add up to ``n`` units to hidden layer ``layer`` and return how many were added.

        The two ``nn.Linear`` modules around the layer stay the same objects; their ``weight`` and
        ``bias`` become new, larger Parameters whose old block is the old values, exactly. Growth
        stops at ``max_hidden`` (0 is returned at the cap).

        If ``optimizer`` is given, its ``param_groups`` are pointed at the new Parameters and every
        per-parameter state tensor shaped like the old Parameter (SGD ``momentum_buffer``, Adam
        ``exp_avg``/``exp_avg_sq``/``max_exp_avg_sq``, ...) is padded with zeros for the new entries,
        so growing never resets what the optimizer has accumulated. Scalar state (Adam ``step``) is
        kept; state of any other shape is left as it is. An optimizer that is not passed here keeps
        pointing at the old, now detached Parameters, and hooks registered on them are not carried
        over.
        """
        if n < 1:
            raise ValueError(f"n must be >= 1, got n={n}")
        self._check_layer(layer)
        old_size = self.hidden_sizes[layer]
        room = n if self.max_hidden is None else min(n, self.max_hidden - old_size)
        if room <= 0:
            return 0
        new_size = old_size + room
        into, out_of = self.layers[layer], self.layers[layer + 1]
        g, scale = self.generator, self.new_unit_scale

        with torch.no_grad():
            w_in, b_in, w_out = into.weight, into.bias, out_of.weight
            new_w_in = torch.cat([w_in, _uniform((room, w_in.shape[1]), scale, g, w_in)], dim=0)
            new_b_in = torch.cat([b_in, _uniform((room,), scale, g, b_in)], dim=0)
            if self.function_preserving:
                # Zero outgoing weights: the new units are invisible to the outputs until trained,
                # yet their outgoing weights still receive gradient (a_new * delta != 0).
                extra_out = torch.zeros((w_out.shape[0], room), dtype=w_out.dtype, device=w_out.device)
            else:
                extra_out = _uniform((w_out.shape[0], room), scale, g, w_out)
            new_w_out = torch.cat([w_out, extra_out], dim=1)
            if layer in self.skip_layers:  # the skip readout of this layer: the same rule as its outgoing weights
                j = self.skip_layers.index(layer)
                r = self.skips[j]
                extra_skip = torch.zeros((r.shape[0], room), dtype=r.dtype, device=r.device)
                if not self.function_preserving:
                    extra_skip = _uniform((r.shape[0], room), scale, g, r)
                new_skip = torch.cat([r, extra_skip], dim=1)

        replacements: list[tuple[nn.Module, str, Tensor, tuple[slice, ...]]] = [
            (into, "weight", new_w_in, (slice(0, old_size), slice(None))),
            (into, "bias", new_b_in, (slice(0, old_size),)),
            (out_of, "weight", new_w_out, (slice(None), slice(0, old_size))),
        ]
        if layer in self.skip_layers:
            replacements.append((self.skips, str(j), new_skip, (slice(None), slice(0, old_size))))
        for module, name, value, old_block in replacements:
            old = getattr(module, name)
            new = nn.Parameter(value, requires_grad=old.requires_grad)
            setattr(module, name, new)
            if optimizer is not None:
                _retarget(optimizer, old, new, old_block)
        into.out_features = new_size
        out_of.in_features = new_size
        return room

    def insert(self, units: int) -> int:
        """Insert a new top hidden layer of ``units`` units below the output; return ``units``.

        Function preserving (always): the old output weights become the skip readout of the old top
        layer, unchanged, and the output layer reads the new layer through zero weights (random ones
        without ``function_preserving``), its bias kept; the new layer's incoming weights and biases are
        uniform in ``[-new_unit_scale, new_unit_scale]`` from the generator. The old ``Linear`` modules
        stay the same objects; the output layer is a new ``Linear`` (an optimizer that holds the old one
        is not retargeted: insertion is for the converged optimisers, which keep no state).
        """
        units = int(units)
        if units < 1:
            raise ValueError(f"units must be >= 1, got units={units}")
        if self.max_hidden is not None and units > self.max_hidden:
            raise ValueError(f"a new layer of {units} units exceeds max_hidden={self.max_hidden}")
        top = self.depth - 1
        old_out = self.layers[-1]
        width = old_out.in_features
        g, scale = self.generator, self.new_unit_scale
        hidden = nn.Linear(width, units, dtype=self.dtype)
        output = nn.Linear(units, self.out_features, dtype=self.dtype)
        with torch.no_grad():
            hidden.weight.copy_(_uniform((units, width), scale, g, hidden.weight))
            hidden.bias.copy_(_uniform((units,), scale, g, hidden.bias))
            if self.function_preserving:
                output.weight.zero_()
            else:
                output.weight.copy_(_uniform(tuple(output.weight.shape), scale, g, output.weight))
            output.bias.copy_(old_out.bias)
            skip = nn.Parameter(old_out.weight.detach().clone(), requires_grad=old_out.weight.requires_grad)
        self.layers[-1] = hidden
        self.layers.append(output)
        self.skip_layers = [*self.skip_layers, top]
        self.skips.append(skip)
        return units

    def state(self) -> dict[str, Any]:
        """Checkpoint: constructor arguments, current hidden sizes and a copy of the weights.

        ``load_state_dict`` alone cannot restore a grown network (the shapes differ from a fresh
        one), hence this. The generator is not stored: its owner checkpoints it.
        """
        return {
            "in_features": self.in_features,
            "out_features": self.out_features,
            "hidden": self.hidden_sizes,
            "max_hidden": self.max_hidden,
            "init_scale": self.init_scale,
            "new_unit_scale": self.new_unit_scale,
            "function_preserving": self.function_preserving,
            "dtype": self.dtype,
            "output_activation": self.output_activation,
            **({"skip_layers": list(self.skip_layers)} if self.skip_layers else {}),
            "state_dict": {k: v.detach().clone() for k, v in self.state_dict().items()},
        }

    @classmethod
    def from_state(cls, state: dict[str, Any], generator: torch.Generator | None = None) -> GrowingMLP:
        """Rebuild a network saved by ``state``; ``generator`` is used for later growth."""
        net = cls(
            state["in_features"],
            state["out_features"],
            hidden=state["hidden"],
            max_hidden=state["max_hidden"],
            init_scale=state["init_scale"],
            new_unit_scale=state["new_unit_scale"],
            function_preserving=state["function_preserving"],
            # A private generator for the throwaway initial weights, so that restoring does not
            # advance the caller's random stream.
            generator=torch.Generator().manual_seed(0),
            dtype=state["dtype"],
            output_activation=state.get("output_activation", "sigmoid"),
            skip_layers=state.get("skip_layers", ()),
        )
        net.load_state_dict(state["state_dict"])
        net.generator = generator
        return net


def _retarget(
    optimizer: torch.optim.Optimizer, old: nn.Parameter, new: nn.Parameter, old_block: tuple[slice, ...]
) -> None:
    """Make ``optimizer`` optimize ``new`` in place of ``old``, padding its state with zeros."""
    for group in optimizer.param_groups:
        group["params"] = [new if p is old else p for p in group["params"]]
    if old not in optimizer.state:
        return
    moved = {}
    for key, value in optimizer.state.pop(old).items():
        if isinstance(value, Tensor) and value.shape == old.shape:
            padded = torch.zeros(new.shape, dtype=value.dtype, device=value.device)
            padded[old_block] = value
            moved[key] = padded
        else:
            moved[key] = value
    optimizer.state[new] = moved
