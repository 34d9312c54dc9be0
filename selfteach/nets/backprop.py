"""One hand-written forward and backward pass for K MLPs of one shape, on one flat parameter vector.

At the sizes of this task (30-h-24 nets, at most a thousand examples) an autograd epoch is mostly
per-call overhead: the graph, the optimiser's per-parameter loops, Python float conversions. The
full-batch optimiser that needs only the loss and its gradient (:mod:`selfteach.nets.lbfgs`) uses
this instead. The learner's network is K = 1; the committee (and an ensemble) is K > 1 nets of
one shape trained as one model: the same batched matrix products with a leading member axis.

The weights of every layer of every member live in one flat vector θ (all weight blocks W_l of
shape (K, out, in) first, then the skip readouts R_l (K, O, h_l) of a net grown in depth
(:meth:`GrowingMLP.insert`: the output reads those hidden layers too), then all bias blocks b_l of
shape (K, out)), the gradient in one flat
buffer of the same layout, and a pass is a fixed sequence of ``out=`` products into activations
allocated once: no allocation, no float(), no per-parameter Python loop per evaluation. The
hidden units are sigmoid (eq. 4), the outputs sigmoid or identity.

The objective is eq. 6 summed over the training set, each member's examples weighted by c_kp
(bootstrap counts; 1 without), plus an optional L2 penalty on the weights (not the biases), as
scikit-learn's MLPRegressor has it up to its constant factor 1/(2N):

    F(θ) = Σ_k Σ_p c_kp Σ_i (y_pi − f_ki(x_p; θ_k))² + α Σ_k (Σ_l ‖W_kl‖² + Σ_l ‖R_kl‖²)

The members interact only through F being one sum. ``tests/nets/test_backprop.py`` and
``tests/search/test_committee.py`` check the gradient against autograd's (K = 1, K > 1, after growth).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import Tensor

from .ensemble import GrowingEnsemble, members_of
from .network import GrowingMLP

__all__ = ["FlatMLP"]


class FlatMLP:
    """The loss and gradient of K nets of layer sizes ``sizes`` on (inputs, targets), on a flat θ.

    ``FlatMLP(network, inputs, targets, weight_decay)`` is one :class:`GrowingMLP` (K = 1) or a
    :class:`GrowingEnsemble` (K = its members), θ a copy of its weights (:meth:`write_back` copies θ
    into it); :meth:`batched` builds K nets of one shape from zero. Buffers are sized for the given
    batch once.
    """

    def __init__(
        self,
        network: GrowingMLP | GrowingEnsemble | None,
        inputs: Tensor,
        targets: Tensor,
        weight_decay: float = 0.0,
        *,
        sizes: Sequence[int] | None = None,
        members: int = 1,
        example_weights: Tensor | None = None,
        identity_output: bool | None = None,
        dtype: torch.dtype | None = None,
        skip_layers: Sequence[int] = (),
    ) -> None:
        if network is not None:
            sizes = [network.in_features, *network.hidden_sizes, network.out_features]
            skip_layers = members_of(network)[0].skip_layers
            identity_output = network.output_activation == "identity"
            dtype = network.dtype
            members = len(members_of(network))
        if sizes is None or len(sizes) < 2:
            raise ValueError("FlatMLP needs a network or layer sizes [in, hidden..., out]")
        dtype = torch.float64 if dtype is None else dtype
        self.network = network
        self.members = k = int(members)
        if k < 1:
            raise ValueError(f"members must be >= 1, got {members}")
        self.sizes = [int(s) for s in sizes]
        self.dtype = dtype
        self.weight_decay = float(weight_decay)
        self.identity_output = True if identity_output is None else bool(identity_output)
        self.shapes = [(o, i) for i, o in zip(self.sizes[:-1], self.sizes[1:])]  # (out, in) per layer
        # the hidden layers (0 = the first) the output layer reads besides the top one, and their readouts' shapes
        self.skip_layers = [int(layer) for layer in skip_layers]
        if any(not 0 <= layer < len(self.sizes) - 3 for layer in self.skip_layers):
            raise ValueError(f"skip_layers {self.skip_layers} must be hidden layers below the top of {self.sizes}")
        self.skip_shapes = [(self.sizes[-1], self.sizes[layer + 1]) for layer in self.skip_layers]
        self.member_weight_entries = sum(o * i for o, i in self.shapes + self.skip_shapes)  # the decayed part
        self.num_weight_entries = k * self.member_weight_entries
        size = self.num_weight_entries + k * sum(o for o, _ in self.shapes)
        self.theta = torch.zeros(size, dtype=dtype)
        self.grad = torch.zeros(size, dtype=dtype)
        self.weights, self.biases = self._views(self.theta)
        self.grad_weights, self.grad_biases = self._views(self.grad)
        self.skips, self.grad_skips = self._skip_views(self.theta), self._skip_views(self.grad)
        self.weights_t = [w.transpose(1, 2) for w in self.weights]
        self.bias_rows = [b.unsqueeze(1) for b in self.biases]  # (K, 1, out): broadcast over examples
        self.theta_weights = self.theta[: self.num_weight_entries]
        self.grad_weights_flat = self.grad[: self.num_weight_entries]
        self.set_data(inputs, targets, example_weights)
        if network is not None:
            with torch.no_grad():
                for k, net in enumerate(members_of(network)):
                    for lin, w, b in zip(net.layers, self.weights, self.biases):
                        w[k].copy_(lin.weight)
                        b[k].copy_(lin.bias)
                    for r, weight in zip(self.skips, net.skips):
                        r[k].copy_(weight)
        self.evaluations = 0

    @classmethod
    def batched(
        cls,
        sizes: Sequence[int],
        members: int,
        inputs: Tensor,
        targets: Tensor,
        weight_decay: float = 0.0,
        example_weights: Tensor | None = None,
        identity_output: bool = True,
        dtype: torch.dtype = torch.float64,
        skip_layers: Sequence[int] = (),
    ) -> FlatMLP:
        """K = ``members`` nets of layer sizes ``sizes`` ([in, hidden..., out]) whose output also reads
        the hidden layers ``skip_layers``; θ starts at zero."""
        return cls(
            None,
            inputs,
            targets,
            weight_decay,
            sizes=sizes,
            members=members,
            example_weights=example_weights,
            identity_output=identity_output,
            dtype=dtype,
            skip_layers=skip_layers,
        )

    def _views(self, flat: Tensor) -> tuple[list[Tensor], list[Tensor]]:
        """The chain's weight blocks (K, out, in) and bias blocks (K, out) of a vector in θ's layout."""
        k, weights, biases, offset = self.members, [], [], 0
        for o, i in self.shapes:
            weights.append(flat[offset : offset + k * o * i].view(k, o, i))
            offset += k * o * i
        offset = self.num_weight_entries  # the skip readouts lie between the chain's weights and the biases
        for o, _ in self.shapes:
            biases.append(flat[offset : offset + k * o].view(k, o))
            offset += k * o
        return weights, biases

    def _skip_views(self, flat: Tensor) -> list[Tensor]:
        """The skip readouts' blocks (K, O, h_l) of a vector in θ's layout (none for a plain MLP)."""
        k, skips, offset = self.members, [], self.members * sum(o * i for o, i in self.shapes)
        for o, i in self.skip_shapes:
            skips.append(flat[offset : offset + k * o * i].view(k, o, i))
            offset += k * o * i
        return skips

    def set_data(self, inputs: Tensor, targets: Tensor, example_weights: Tensor | None = None) -> None:
        """(Re)size the buffers for a training set; ``example_weights`` (K, N) per member, None: all 1."""
        k, dtype = self.members, self.dtype
        n = inputs.shape[0]
        if inputs.shape[1] != self.sizes[0] or targets.shape != (n, self.sizes[-1]):
            raise ValueError(
                f"inputs {tuple(inputs.shape)} and targets {tuple(targets.shape)} do not fit layer sizes {self.sizes}"
            )
        self.num_examples = n
        # a_0 = the inputs, one (contiguous) copy per member so that every product is one bmm
        self.inputs = inputs.to(dtype)
        self.targets = targets.to(dtype)
        self.acts = [self.inputs.unsqueeze(0).expand(k, n, -1).contiguous()]
        self.acts += [torch.empty(k, n, o, dtype=dtype) for o, _ in self.shapes]
        self.slopes = [torch.empty(k, n, o, dtype=dtype) for o, _ in self.shapes[:-1]]  # σ' = a − a² of hidden units
        self.deltas = [torch.empty(k, n, o, dtype=dtype) for o, _ in self.shapes]
        self.residual = torch.empty(k, n, self.sizes[-1], dtype=dtype)  # f − y, per member
        self.targets_k = self.targets.unsqueeze(0).expand(k, n, -1)
        self.seen = None
        if example_weights is None:
            self.example_weights = None
            self.weighted = self.residual
        else:
            if example_weights.shape != (k, n):
                raise ValueError(
                    f"example_weights must be (members, N) = ({k}, {n}), got {tuple(example_weights.shape)}"
                )
            self.example_weights = example_weights.to(dtype).reshape(k, n, 1)
            self.weighted = torch.empty(k, n, self.sizes[-1], dtype=dtype)
            # the (member, example) pairs with weight > 0: a member is judged on the examples it trains on
            seen = (self.example_weights > 0).expand(k, n, self.sizes[-1])
            self.seen = None if bool(seen.all()) else seen
        self.output_slope = None if self.identity_output else torch.empty(k, n, self.sizes[-1], dtype=dtype)
        self.flat_residual = self.residual.view(-1)
        self.flat_weighted = self.weighted.view(-1)
        self._kernels()

    def _kernels(self) -> None:
        """The products of the pass: for K = 1 the 2-D kernels on (N, ·) views (``addmm``/``mm``, what
        ``nn.Linear`` computes, bit for bit), for K > 1 the batched ones on (K, N, ·)."""
        two_d = self.members == 1
        view = (lambda t: t[0]) if two_d else (lambda t: t)
        self._addmm = torch.addmm if two_d else torch.baddbmm
        self._addmm_ = torch.Tensor.addmm_ if two_d else torch.Tensor.baddbmm_  # in place: out += a @ b
        self._mm = torch.mm if two_d else torch.bmm
        self._rows = 0 if two_d else 1  # the example axis
        self._acts = [view(a) for a in self.acts]
        self._slopes = [view(a) for a in self.slopes]
        self._deltas = [view(a) for a in self.deltas]
        self._deltas_t = [a.transpose(-1, -2) for a in self._deltas]
        self._residual, self._weighted = view(self.residual), view(self.weighted)
        self._targets = self.targets if two_d else self.targets_k
        self._output_slope = None if self.output_slope is None else view(self.output_slope)
        self._weights = [view(w) for w in self.weights]
        self._weights_t = [w.transpose(-1, -2) for w in self._weights]
        self._bias_rows = [b[0] for b in self.biases] if two_d else self.bias_rows
        self._grad_weights = [view(w) for w in self.grad_weights]
        self._grad_biases = [view(b) for b in self.grad_biases]
        self._skips = [view(r) for r in self.skips]
        self._skips_t = [r.transpose(-1, -2) for r in self._skips]
        self._grad_skips = [view(r) for r in self.grad_skips]
        self._skip_acts = [self._acts[layer + 1] for layer in self.skip_layers]
        # per hidden layer: the skip readouts (index into the skip lists) that feed the output from it
        self._skip_of = {layer: j for j, layer in enumerate(self.skip_layers)}
        self._example_weights = None if self.example_weights is None else view(self.example_weights)

    def initialise(self, scale: float, generator: torch.Generator | None) -> None:
        """Every weight and bias uniform in [-scale, scale], one draw for all of θ."""
        draw = torch.rand(self.theta.shape, generator=generator, dtype=torch.float64)
        self.theta.copy_(((2.0 * draw - 1.0) * scale).to(self.dtype))

    def member_index(self) -> Tensor:
        """(K, n_k): member k's entries of θ in this layout (every weight block, then every bias block),
        its weights first: row k lists member k's own parameter vector."""
        k, offset, weight_index, bias_index = self.members, 0, [], []
        for o, i in self.shapes + self.skip_shapes:
            weight_index.append(torch.arange(offset, offset + k * o * i).view(k, o * i))
            offset += k * o * i
        for o, _ in self.shapes:
            bias_index.append(torch.arange(offset, offset + k * o).view(k, o))
            offset += k * o
        return torch.cat(weight_index + bias_index, dim=1)

    @property
    def num_weights(self) -> int:
        """Weights and biases of every member: the length of θ."""
        return self.theta.numel()

    @property
    def outputs(self) -> Tensor:
        """The outputs (K, N, O) of the last evaluated θ."""
        return self.acts[-1]

    def forward(self) -> Tensor:
        """Outputs (K, N, O) of the current θ on the inputs; fills the activation buffers."""
        last = len(self.shapes) - 1
        acts, addmm = self._acts, self._addmm
        for layer in range(last + 1):
            out = acts[layer + 1]
            addmm(self._bias_rows[layer], acts[layer], self._weights_t[layer], out=out)
            if layer < last:
                torch.sigmoid(out, out=out)
                torch.addcmul(out, out, out, value=-1.0, out=self._slopes[layer])
            else:
                for a, r_t in zip(self._skip_acts, self._skips_t):  # the skip readouts (none in a plain MLP)
                    self._addmm_(out, a, r_t)
                if not self.identity_output:
                    torch.sigmoid(out, out=out)
        return self.acts[-1]

    def loss_and_grad(self) -> Tensor:
        """F(θ) as a 0-d tensor; the gradient lands in ``self.grad``. No autograd, no float(), no allocation
        beyond the 0-d results."""
        self.evaluations += 1
        self.forward()
        out = self._acts[-1]
        last = len(self.shapes) - 1
        torch.sub(out, self._targets, out=self._residual)
        if self._example_weights is not None:
            torch.mul(self._residual, self._example_weights, out=self._weighted)
        loss = torch.dot(self.flat_weighted, self.flat_residual)
        d = self._deltas[last]
        torch.mul(self._weighted, 2.0, out=d)
        if self._output_slope is not None:
            torch.addcmul(out, out, out, value=-1.0, out=self._output_slope)
            d.mul_(self._output_slope)
        mm, rows = self._mm, self._rows
        d_out = self._deltas[last]
        for a, g in zip(self._skip_acts, self._grad_skips):
            mm(self._deltas_t[last], a, out=g)
        for layer in range(last, -1, -1):
            d = self._deltas[layer]
            mm(self._deltas_t[layer], self._acts[layer], out=self._grad_weights[layer])
            torch.sum(d, dim=rows, out=self._grad_biases[layer])
            if layer > 0:
                prev = self._deltas[layer - 1]
                mm(d, self._weights[layer], out=prev)
                j = self._skip_of.get(layer - 1)
                if j is not None:  # hidden layer layer-1 feeds the output through its skip readout too
                    self._addmm_(prev, d_out, self._skips[j])
                prev.mul_(self._slopes[layer - 1])
        if self.weight_decay:
            self.grad_weights_flat.add_(self.theta_weights, alpha=2.0 * self.weight_decay)
            loss = loss + self.weight_decay * torch.dot(self.theta_weights, self.theta_weights)
        return loss

    @torch.no_grad()
    def unit_errors(self) -> tuple[float, float]:
        """The largest |target − output| of any unit and the root mean square unit error, of the last
        evaluation (no pass: read from its buffers). With example weights only the examples a member
        trains on (weight > 0) count for it: a bootstrap member is not asked to fit what it never sees."""
        if self.seen is not None:
            r = self.residual[self.seen]
            return float(r.abs().max()), math.sqrt(float(torch.dot(r, r)) / r.numel())
        r = self.residual
        return float(r.abs().max()), math.sqrt(float(torch.dot(self.flat_residual, self.flat_residual)) / r.numel())

    @torch.no_grad()
    def member_unit_errors(self, member: int) -> tuple[float, float]:
        """:meth:`unit_errors` of one member's units alone (of the last evaluation)."""
        r = self.residual[member]
        if self.seen is not None:
            r = r[self.seen[member]]
        r = r.reshape(-1)
        return float(r.abs().max()), math.sqrt(float(torch.dot(r, r)) / r.numel())

    @torch.no_grad()
    def objective(self) -> tuple[float, float, float]:
        """F(θ), the largest |target − output| of any unit and the root mean square unit error, from a
        forward pass only."""
        out = self.forward()
        torch.sub(out, self.targets_k, out=self.residual)
        if self.example_weights is not None:
            torch.mul(self.residual, self.example_weights, out=self.weighted)
        loss = float(torch.dot(self.flat_weighted, self.flat_residual))
        if self.weight_decay:
            loss += self.weight_decay * float(torch.dot(self.theta_weights, self.theta_weights))
        return (loss, *self.unit_errors())

    @torch.no_grad()
    def predict(self, inputs: Tensor) -> Tensor:
        """Every member's outputs on other ``inputs``: (K, M, O) (allocates: not for the training loop)."""
        a = inputs.to(self.dtype)
        if self.members > 1:
            a = a.unsqueeze(0).expand(self.members, -1, -1)
        last = len(self.shapes) - 1
        hidden: list[Tensor] = []
        for layer in range(last + 1):
            out = self._addmm(self._bias_rows[layer], a, self._weights_t[layer])
            if layer == last:
                for j, skip in enumerate(self.skip_layers):
                    out = self._addmm(out, hidden[skip], self._skips_t[j])
            a = torch.sigmoid(out) if layer < last or not self.identity_output else out
            hidden.append(a)
        return a if self.members > 1 else a.unsqueeze(0)

    def write_back(self, network: GrowingMLP | GrowingEnsemble | None = None) -> None:
        """Copy θ into the network's Parameters, member k's block into member k (in place: the Parameters
        stay the same objects)."""
        network = self.network if network is None else network
        nets = [] if network is None else members_of(network)
        if len(nets) != self.members:
            raise ValueError(f"write_back needs a network of {self.members} member(s), got {len(nets)}")
        with torch.no_grad():
            for k, net in enumerate(nets):
                for lin, w, b in zip(net.layers, self.weights, self.biases):
                    lin.weight.copy_(w[k])
                    lin.bias.copy_(b[k])
                for weight, r in zip(net.skips, self.skips):
                    weight.copy_(r[k])
