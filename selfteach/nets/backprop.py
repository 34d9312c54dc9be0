"""A hand-written forward and backward pass of the MLP on one flat parameter vector.

At the sizes of this task (30-h-24 nets, at most a thousand examples) an autograd epoch is mostly
per-call overhead: the graph, the optimiser's per-parameter loops, Python float conversions. The
full-batch optimisers that need only the loss and its gradient (L-BFGS) use this instead: the
weights of every layer live in one flat vector θ, the gradient is written into one preallocated
flat buffer, and a pass is a handful of matrix products into preallocated activations.

The objective is eq. 6 summed over the training set plus an optional L2 penalty on the weights
(not the biases), as scikit-learn's MLPRegressor has it, up to its constant factor 1/(2N):

    F(θ) = Σ_p Σ_i (y_pi − f_i(x_p; θ))² + α Σ_l ‖W_l‖²

``tests/test_backprop.py`` checks the gradient against autograd's to 1e-6 relative in float64.
"""

from __future__ import annotations

import math

import torch
from torch import Tensor

from .network import GrowingMLP

__all__ = ["FlatMLP"]


class FlatMLP:
    """The loss and gradient of ``network``'s function on (inputs, targets), on a flat θ.

    ``theta`` starts as a copy of the network's weights (layer by layer: W_l row-major, then b_l);
    :meth:`write_back` copies it into the network. Buffers are sized for the given batch once.
    """

    def __init__(self, network: GrowingMLP, inputs: Tensor, targets: Tensor, weight_decay: float = 0.0) -> None:
        dtype = network.dtype
        self.network = network
        self.inputs = inputs.to(dtype)
        self.targets = targets.to(dtype)
        self.weight_decay = float(weight_decay)
        self.identity_output = network.output_activation == "identity"
        n = self.inputs.shape[0]
        self.shapes = [(lin.out_features, lin.in_features) for lin in network.layers]
        size = sum(o * i + o for o, i in self.shapes)
        self.theta = torch.empty(size, dtype=dtype)
        self.grad = torch.zeros(size, dtype=dtype)
        self.weights, self.biases, self.grad_weights, self.grad_biases = [], [], [], []
        offset = 0
        for o, i in self.shapes:
            self.weights.append(self.theta[offset : offset + o * i].view(o, i))
            self.grad_weights.append(self.grad[offset : offset + o * i].view(o, i))
            offset += o * i
            self.biases.append(self.theta[offset : offset + o])
            self.grad_biases.append(self.grad[offset : offset + o])
            offset += o
        with torch.no_grad():
            for lin, w, b in zip(network.layers, self.weights, self.biases):
                w.copy_(lin.weight)
                b.copy_(lin.bias)
        # Activations of every layer (a_0 = the inputs) and one delta buffer per layer.
        self.acts = [self.inputs] + [torch.empty(n, o, dtype=dtype) for o, _ in self.shapes]
        self.deltas = [torch.empty(n, o, dtype=dtype) for o, _ in self.shapes]
        self.evaluations = 0

    @property
    def num_weights(self) -> int:
        return self.theta.numel()

    def forward(self) -> Tensor:
        """Outputs of the current θ on the inputs, (N, O); fills the activation buffers."""
        last = len(self.shapes) - 1
        for layer, (w, b) in enumerate(zip(self.weights, self.biases)):
            out = self.acts[layer + 1]
            torch.addmm(b, self.acts[layer], w.t(), out=out)
            if layer < last or not self.identity_output:
                torch.sigmoid(out, out=out)
        return self.acts[-1]

    def loss_and_grad(self) -> Tensor:
        """F(θ) as a 0-d tensor; the gradient lands in ``self.grad``. No autograd, no float()."""
        self.evaluations += 1
        out = self.forward()
        last = len(self.shapes) - 1
        d = self.deltas[last]
        torch.sub(out, self.targets, out=d)
        loss = (d * d).sum()
        d.mul_(2.0)
        if not self.identity_output:
            d.mul_(out * (1.0 - out))
        for layer in range(last, -1, -1):
            d = self.deltas[layer]
            a_prev = self.acts[layer]
            torch.mm(d.t(), a_prev, out=self.grad_weights[layer])
            torch.sum(d, dim=0, out=self.grad_biases[layer])
            if self.weight_decay:
                self.grad_weights[layer].add_(self.weights[layer], alpha=2.0 * self.weight_decay)
            if layer > 0:
                prev = self.deltas[layer - 1]
                torch.mm(d, self.weights[layer], out=prev)
                prev.mul_(a_prev * (1.0 - a_prev))
        if self.weight_decay:
            loss = loss + self.weight_decay * sum((w * w).sum() for w in self.weights)
        return loss

    @torch.no_grad()
    def objective(self) -> tuple[float, float, float]:
        """F(θ), the largest |target − output| of any unit and the root mean square unit error, from a
        forward pass only."""
        diff = self.forward() - self.targets
        sse = (diff * diff).sum()
        loss = sse
        if self.weight_decay:
            loss = loss + self.weight_decay * sum((w * w).sum() for w in self.weights)
        return float(loss), float(diff.abs().max()), math.sqrt(float(sse) / diff.numel())

    def write_back(self) -> None:
        """Copy θ into the network's Parameters (in place: the Parameters stay the same objects)."""
        with torch.no_grad():
            for lin, w, b in zip(self.network.layers, self.weights, self.biases):
                lin.weight.copy_(w)
                lin.bias.copy_(b)
