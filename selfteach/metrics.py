"""Generalization measures of a network on a set of labelled examples (METHOD.md 5.5)."""

from __future__ import annotations

import math

import torch

from .task import Examples, IKTask

__all__ = ["evaluate"]


@torch.no_grad()
def evaluate(network: torch.nn.Module, examples: Examples, task: IKTask, prefix: str = "") -> dict[str, float]:
    """G, mean joint-angle error (degrees) and mean flange position error (mm) on ``examples``.

    G is the fraction of examples whose every decoded angle lies within half an output level of the
    teacher's angle (docs/METHOD.md §5.5): the same question for every output code. For a binary or
    Gray code it is "every unit on the right side of 0.5" (the level decodes to the nearest one); for
    a thermometer or a real unit it asks that the decoded level be within ±0.5 of the true one. The
    angle error compares the decoded outputs with the teacher's angles; the position error runs the
    decoded angles through the teacher's forward kinematics and measures the distance to the target.
    """
    if len(examples) == 0:
        return {f"{prefix}G": math.nan, f"{prefix}angle_error_deg": math.nan,
                f"{prefix}position_error_mm": math.nan, f"{prefix}error": math.nan}
    out = network(examples.inputs)
    angles = task.decode_angles(out)
    code = task.output_code
    true_levels = code.value_to_level(examples.angles.to(torch.float64))
    levels = code.value_to_level(angles.to(torch.float64))
    correct = ((levels - true_levels).abs() <= 0.5 + 1e-9).all(dim=1)
    angle_err = (angles - examples.angles).abs().mean() * 180.0 / math.pi
    reached = task.teacher.forward(angles.to(torch.float64))
    pos_err = (reached - examples.positions.to(torch.float64)).norm(dim=1).mean() * 1000.0
    return {
        f"{prefix}G": float(correct.float().mean()),
        f"{prefix}angle_error_deg": float(angle_err),
        f"{prefix}position_error_mm": float(pos_err),
        f"{prefix}error": float(((examples.targets.to(out.dtype) - out) ** 2).sum(dim=1).mean()),
    }
