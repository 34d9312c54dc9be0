"""G, the fraction of examples whose every decoded angle lies within half a level (METHOD.md §3), for every code."""

import pytest
import torch

from selfteach.tasks.codes import vector_code
from selfteach.tasks.metrics import evaluate
from selfteach.tasks.task import Examples, IKTask


class _FixedOutputs(torch.nn.Module):
    def __init__(self, outputs):
        super().__init__()
        self.outputs = outputs

    def forward(self, x):
        return self.outputs


class _Teacher:
    @staticmethod
    def forward(angles):
        return torch.cat([angles[:, :2], angles[:, 2:].sum(dim=1, keepdim=True)], dim=1)


class _Task:
    metric_names = IKTask.metric_names
    metrics = IKTask.metrics  # the arm's metrics, on a hand-made code and teacher

    def __init__(self, code):
        self.output_code = code
        self.teacher = _Teacher()

    def decode_angles(self, outputs):
        return self.output_code.decode(outputs)


@pytest.mark.parametrize("kind,units", [("binary", 3), ("gray", 3), ("thermometer", 6), ("real", 1)])
def test_g_counts_every_decoded_angle_within_half_a_level(kind, units):
    levels = 7 if kind in ("thermometer", "real") else 8
    code = vector_code(
        kind, units, [0.0] * 4, [float(levels - 1)] * 4, levels=None if kind == "thermometer" else levels
    )
    # angles in level units: one level = 1.0, so half a level is 0.5
    true = torch.tensor(
        [[2.0, 3.0, 1.0, 4.0], [2.0, 3.0, 1.0, 4.0], [2.2, 3.0, 1.0, 4.0], [5.0, 0.0, 6.0, 1.0]], dtype=torch.float64
    )
    predicted = true.clone()
    predicted[1, 2] += 1.0  # one angle a whole level off: wrong
    predicted[2, 0] = 2.0  # 0.2 of a level off: right
    outputs = code.encode(predicted)
    if kind in ("thermometer", "real"):
        predicted[3, 1] += 0.45  # real-valued outputs: 0.45 of a level off is still right ...
        outputs = code.encode(predicted)
        outputs[0, 0:units] = code.encode(torch.tensor([[2.6, 3.0, 1.0, 4.0]], dtype=torch.float64))[0, :units]
        # ... and 0.6 of a level off (row 0, first angle) is wrong
        expected = [0.0, 0.0, 1.0, 1.0]
    else:
        expected = [1.0, 0.0, 1.0, 1.0]
    examples = Examples(
        positions=_Teacher.forward(true), values=true, inputs=torch.zeros(4, 1), targets=code.encode(true)
    )
    got = evaluate(_FixedOutputs(outputs), examples, _Task(code))
    assert got["G"] == pytest.approx(sum(expected) / 4)
    # each example alone: which of them count as right
    for i, want in enumerate(expected):
        one = Examples(examples.positions[i : i + 1], true[i : i + 1], torch.zeros(1, 1), examples.targets[i : i + 1])
        assert evaluate(_FixedOutputs(outputs[i : i + 1]), one, _Task(code))["G"] == want, (kind, i)
