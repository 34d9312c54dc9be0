"""Saving a trained network with everything it needs to be used, and loading it back."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import torch
from torch import Tensor

from ..config.settings import CodeSettings, TaskSettings, TeacherSettings
from ..nets.ensemble import GrowingEnsemble, network_from_state
from ..nets.network import GrowingMLP
from ..nets.scaling import ScaledNetwork, Scaling
from ..tasks.codes import VectorCode, vector_code
from ..tasks.domain import Domain
from ..tasks.task import GridTask, build_task_of, coded_axes, input_code_of, task_class
from .checkpoint import LOAD_ERRORS, format_problem, load_error_reason
from .files import write_atomically

__all__ = [
    "TrainedModel",
    "save_model",
    "load_model",
    "ModelFileError",
    "MODEL_FILE",
    "FORMAT",
    "task_settings_from_dict",
]

MODEL_FILE = "model.pt"
FORMAT = "selfteach-model/1"


class ModelFileError(ValueError):
    """A model file that is missing, truncated or not a selfteach model; the message names it."""


def task_settings_from_dict(d: dict) -> TaskSettings:
    """The TaskSettings a model file or a run's config.yaml wrote as a plain dict."""
    d = dict(d)
    d["teacher"] = TeacherSettings(**d["teacher"])
    d["input_code"] = CodeSettings(**d["input_code"])
    d["output_code"] = CodeSettings(**d["output_code"])
    d["params"] = dict(d.get("params") or {})
    return TaskSettings(**d)


class TrainedModel:
    """A trained network that knows its task: its domain (workspace box, and the part of it the task states),
    joint limits, codes and URDF."""

    def __init__(
        self,
        network: GrowingMLP | GrowingEnsemble,
        task: TaskSettings,
        angle_low: list[float],
        angle_high: list[float],
        summary: dict | None = None,
        names: list[str] | None = None,
        scaling: dict | None = None,
    ) -> None:
        self.task = task
        self.joints = list(names) if names is not None else list(task.teacher.joints)  # the labelled values
        self.angle_low = torch.tensor(angle_low)
        self.angle_high = torch.tensor(angle_high)
        self.summary = summary or {}
        self.input_code: VectorCode = input_code_of(task)
        # where the task asks its questions, from its settings alone (no teacher, no grid): a pose task's
        # ball of rotations within its box, as the task's own ``inside`` states it (a task class that is
        # no GridTask and defines no ``domain_of``: its box)
        domain_of = getattr(task_class(getattr(task, "kind", "ik")), "domain_of", GridTask.domain_of)
        self.domain: Domain = domain_of(task)
        # the trained net and what it reads and emits (nets/scaling.py; None: the input code, the coded targets)
        self.core = network.eval()
        self.scaling = Scaling.from_state(scaling, self.input_code)
        self.network = ScaledNetwork(self.core, self.scaling).eval()
        self.axes = coded_axes(task.workspace_low, task.workspace_high)
        self.output_code: VectorCode = vector_code(
            task.output_code.kind,
            task.output_code.units,
            angle_low,
            angle_high,
            levels=task.output_code.levels,
            names=self.joints,
        )

    @property
    def workspace_low(self) -> Tensor:
        return torch.tensor(self.task.workspace_low)

    @property
    def workspace_high(self) -> Tensor:
        return torch.tensor(self.task.workspace_high)

    def inside(self, positions: Tensor) -> Tensor:
        """Per row: whether the position lies in the task's domain: within the workspace box the network was
        trained on and in the part of it the task states (a pose task: rotation vectors no longer than its
        ``max_rotation_deg``). A row holding NaN or an infinity is not inside.
        """
        return self.domain.inside(self._check(positions, finite=False))

    def _check(self, positions, finite: bool = True) -> Tensor:
        d = self.domain.dims  # the coordinates of a position: 3 for an arm, 6 for a pose
        layout = self.domain.layout()
        try:
            p = torch.as_tensor(positions)
        except (TypeError, ValueError, RuntimeError) as err:  # str, None, ragged lists, object arrays
            raise ValueError(
                f"positions must be an (N, {d}) array of numbers, {layout}, got {type(positions).__name__}: {err}"
            ) from None
        if p.ndim != 2 or p.shape[1] != d:
            raise ValueError(
                f"positions must have shape (N, {d}), one column per coordinate of the task's box ({layout}), got {tuple(p.shape)}"
            )
        if p.dtype == torch.bool or p.is_complex():
            raise ValueError(f"positions must be real numbers, {layout}, got dtype {p.dtype}")
        if not p.is_floating_point():
            p = p.to(torch.float32)
        if finite and not torch.isfinite(p).all():
            rows = (~torch.isfinite(p).all(dim=1)).nonzero().flatten()[:5].tolist()
            raise ValueError(
                f"positions hold NaN or infinite values (rows {rows} ...); pass outside='nan' "
                f"to get NaN angles in those rows instead"
            )
        return p

    def why_outside(self, positions: Tensor, limit: int = 5) -> list[str]:
        """For the first ``limit`` rows outside the domain: ``row i: <coordinate> = <value> is above the box's
        <high>`` and the like, in the coordinates' units (metres; a rotation in degrees)."""
        p = self._check(positions, finite=False)
        rows = (~self.domain.inside(p)).nonzero().flatten()[:limit].tolist()
        return [f"row {i}: {self.domain.why_outside(p[i])}" for i in rows]

    @torch.no_grad()
    def predict(self, positions: Tensor, outside: str = "raise") -> Tensor:
        """Joint angles (N, len(joints)), radians, for positions (N, D) in the task's domain: an arm's flange
        position x, y, z in metres (D = 3); a pose (``task=pose6``) that position, then the rotation vector
        r_x, r_y, r_z in radians about the nominal orientation (D = 6).

        A position outside the domain (the workspace box; a pose's rotation vector longer than the task's
        ``max_rotation_deg``) raises ValueError naming the rows and what is out, in metres and degrees
        (``outside='raise'``), or, with ``outside='nan'``, gets NaN angles in its row (so do rows holding
        NaN or infinities: ``inside(positions)`` is the per-row flag); ``outside='clamp'`` answers for the
        nearest point of the box, a rotation vector longer than the ball's radius shortened to it. Wrong
        shapes, non-numbers and (except with 'nan') non-finite values raise ValueError.
        """
        if outside not in ("raise", "nan", "clamp"):
            raise ValueError(f"outside must be 'raise', 'nan' or 'clamp', got '{outside}'")
        p = self._check(positions, finite=outside != "nan")
        inside = self.domain.inside(p)
        if outside == "nan":
            p = torch.where(inside[:, None], p, self.workspace_low.to(p.dtype))  # answered, then set to NaN
        if outside == "raise" and not inside.all():
            n = int((~inside).sum())
            raise ValueError(
                f"{n} position{'s' if n != 1 else ''} outside the task's domain ({self.domain.describe()}): "
                + "; ".join(self.why_outside(p))
                + (" ..." if n > 5 else "")
                + "; pass outside='nan' or 'clamp' to answer anyway"
            )
        if outside == "clamp":
            p = self.domain.clamp(p)
        units = self.input_code.encode(p[:, self.axes].to(torch.float32))
        angles = self.output_code.decode(self.network(units)).to(p.dtype)
        if outside == "nan":
            angles[~inside] = float("nan")
        return angles

    def build_task(self) -> GridTask:
        """The task the model was trained on, with its teacher (labels the grid: about a second for an arm)."""
        return build_task_of(self.task)


def save_model(
    path: str | Path,
    network: GrowingMLP | GrowingEnsemble,
    task: GridTask,
    task_settings: TaskSettings,
    summary: dict | None = None,
    scaling: Scaling | None = None,
) -> Path:
    """Write the network, what it reads and emits (``scaling``) and its task atomically (temporary file, then rename)."""
    path = Path(path)
    payload = {
        "format": FORMAT,
        "network": network.state(),
        "task": dataclasses.asdict(task_settings),
        "angle_low": task.teacher.angle_low.tolist(),
        "angle_high": task.teacher.angle_high.tolist(),
        "names": list(task.teacher.joints),
        "summary": summary or {},
        "scaling": None if scaling is None else scaling.state(),
    }
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    return write_atomically(path, buffer.getvalue())


def load_model(path: str | Path) -> TrainedModel:
    """Load a model from a run directory (its ``model.pt``) or from a model file."""
    path = Path(path)
    if path.is_dir():
        path = path / MODEL_FILE
    if not path.is_file():
        raise ModelFileError(f"no model file at '{path}'")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except LOAD_ERRORS as err:
        raise ModelFileError(
            f"'{path}' is not a readable model file (truncated or foreign?): {load_error_reason(err)}"
        ) from None
    problem = format_problem(payload, FORMAT, "selfteach model file")
    if problem is not None:
        raise ModelFileError(f"'{path}' {problem}")
    try:
        task = task_settings_from_dict(payload["task"])
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise ModelFileError(f"'{path}' holds a damaged selfteach model: {type(err).__name__}: {err}") from None
    try:
        task_class(task.kind)  # its domain (TrainedModel.domain) is the task class's to say
    except ValueError as err:
        raise ModelFileError(
            f"'{path}': the model's task class cannot be loaded, and with it the task's domain: {err}"
        ) from None
    try:
        network = network_from_state(payload["network"])
        model = TrainedModel(
            network,
            task,
            payload["angle_low"],
            payload["angle_high"],
            payload["summary"],
            payload["names"],
            payload["scaling"],
        )
    except (KeyError, TypeError, ValueError, RuntimeError, IndexError, AttributeError) as err:
        raise ModelFileError(f"'{path}' holds a damaged selfteach model: {type(err).__name__}: {err}") from None
    inputs = model.scaling.num_features(model.input_code.units)
    if (network.in_features, network.out_features) != (inputs, model.output_code.units):
        raise ModelFileError(
            f"'{path}' holds a damaged selfteach model: a {network.in_features}-input, "
            f"{network.out_features}-output network for {inputs} inputs ({model.scaling.inputs}) "
            f"and {model.output_code.units} output units"
        )
    return model
