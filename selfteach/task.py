"""A learning task: a teacher, a workspace box, its codes, and the space of all possible examples."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import torch
from torch import Tensor

from .codes import VectorCode, vector_code
from .resources import package_data
from .settings import TaskSettings
from .teacher import KinematicTeacher

__all__ = ["Examples", "ExampleSpace", "IKTask", "resolve_path", "coded_axes", "input_code_of"]

AXES = ("x", "y", "z")


def coded_axes(low: Sequence[float], high: Sequence[float]) -> list[int]:
    """The axes of a workspace box that are inputs: those with low < high. An axis with low == high is
    fixed (a planar arm's z): every position has that coordinate, and the input code spends no unit on it."""
    return [i for i, (lo, hi) in enumerate(zip(low, high)) if lo < hi]


def input_code_of(s: TaskSettings) -> VectorCode:
    """The input code of a task's settings: one code per coded axis of its workspace box."""
    axes = coded_axes(s.workspace_low, s.workspace_high)
    return vector_code(s.input_code.kind, s.input_code.units, [s.workspace_low[i] for i in axes],
                       [s.workspace_high[i] for i in axes], levels=s.input_code.levels,
                       names=[AXES[i] for i in axes])


def resolve_path(path: str | Path) -> Path:
    """A config path as given if it exists, else the packaged data of that name (``urdf/rvm1.urdf``).

    So ``task.teacher.urdf: urdf/rvm1.urdf`` finds the RV-M1 that ships with selfteach from any working
    directory, and a file of that name in the working directory still wins.
    """
    path = Path(path)
    if path.is_absolute() or path.exists():
        return path
    try:
        return package_data(*path.parts)
    except FileNotFoundError:
        return path


EXAMPLE_FIELDS = ("positions", "angles", "inputs", "targets")


@dataclass
class Examples:
    """A batch of labelled examples: positions and angles, and their unit codes."""

    positions: Tensor  # (N, 3) metres
    angles: Tensor  # (N, A) radians
    inputs: Tensor  # (N, input units)
    targets: Tensor  # (N, output units)

    def __len__(self) -> int:
        return self.positions.shape[0]

    def take(self, index: Tensor) -> "Examples":
        return Examples(self.positions[index], self.angles[index], self.inputs[index], self.targets[index])

    def empty(self) -> "Examples":
        """No examples, with this batch's dtypes and widths."""
        return self.take(torch.zeros(0, dtype=torch.long))

    @staticmethod
    def cat(parts: "list[Examples]") -> "Examples":
        """One batch of the given batches, in order."""
        return Examples(*(torch.cat([getattr(p, f) for p in parts]) for f in EXAMPLE_FIELDS))

    def as_dict(self) -> dict[str, Tensor]:
        return {f: getattr(self, f) for f in EXAMPLE_FIELDS}


@dataclass
class ExampleSpace:
    """Every possible input of the task's grid with the teacher's labels (the paper's "all possible examples")."""

    levels: Tensor  # (G, coded axes) integer grid levels of every grid point
    reachable: Tensor  # (G,) bool
    examples: Examples  # the reachable grid points, labelled

    @property
    def num_points(self) -> int:
        return self.levels.shape[0]

    @property
    def num_reachable(self) -> int:
        return len(self.examples)


class IKTask:
    """Inverse kinematics of an arm: positions in a workspace box to joint angles, both coded as units.

    Positions are always (x, y, z) in metres, the teacher's targets. The input code covers the box's
    coded axes (all three for the RV-M1; x and y for a planar arm, whose box has low == high in z): a
    fixed axis's coordinate is ``low`` of the box in every position and no input (``coded_axes``).
    """

    def __init__(self, teacher: KinematicTeacher, input_code: VectorCode, output_code: VectorCode,
                 offgrid_targets: int = 500, offgrid_seed: int = 0, name: str = "ik",
                 dtype: torch.dtype = torch.float32, workspace_low: Sequence[float] | None = None,
                 workspace_high: Sequence[float] | None = None) -> None:
        if workspace_low is None and workspace_high is None:
            workspace_low, workspace_high = input_code.low.tolist(), input_code.high.tolist()
        if workspace_low is None or workspace_high is None or len(workspace_low) != 3 or len(workspace_high) != 3:
            raise ValueError(f"the workspace box needs 3 lows and 3 highs (x, y, z), got {workspace_low} and "
                             f"{workspace_high}")
        self.axes = coded_axes(workspace_low, workspace_high)
        if input_code.dims != len(self.axes):
            raise ValueError(f"the input code must code the {len(self.axes)} coordinates "
                             f"{[AXES[i] for i in self.axes]} of the box {list(workspace_low)}..{list(workspace_high)}"
                             f" whose low < high, it codes {input_code.dims}")
        if output_code.dims != teacher.num_angles:
            raise ValueError(f"the output code codes {output_code.dims} values; the teacher labels "
                             f"{teacher.num_angles} joints {teacher.joints}")
        if offgrid_targets < 0:
            raise ValueError(f"offgrid_targets must be >= 0, got {offgrid_targets}")
        self.name = name
        self.teacher = teacher
        self.input_code = input_code
        self.output_code = output_code
        self.dtype = dtype
        self.low = torch.tensor([float(v) for v in workspace_low], dtype=torch.float64)
        self.high = torch.tensor([float(v) for v in workspace_high], dtype=torch.float64)
        self.offgrid_seed = offgrid_seed
        self.space = self._build_space()
        self.offgrid = self._random_reachable(offgrid_targets, offgrid_seed)

    @classmethod
    def from_settings(cls, s: TaskSettings, dtype: torch.dtype = torch.float32) -> "IKTask":
        t = s.teacher
        teacher = KinematicTeacher.from_urdf(
            resolve_path(t.urdf), t.end_link, t.root_link, joints=list(t.joints), home=list(t.home),
            tolerance=t.tolerance, rotation_tolerance=t.rotation_tolerance, hand_down=t.hand_down,
            end_yaw=t.end_yaw, max_iterations=t.max_iterations, step_size=t.step_size, patience=t.patience,
        )
        input_code = input_code_of(s)
        output_code = vector_code(s.output_code.kind, s.output_code.units, teacher.angle_low.tolist(),
                                  teacher.angle_high.tolist(), levels=s.output_code.levels, names=teacher.joints)
        return cls(teacher, input_code, output_code, s.offgrid_targets, s.offgrid_seed, s.name, dtype=dtype,
                   workspace_low=list(s.workspace_low), workspace_high=list(s.workspace_high))

    @property
    def num_inputs(self) -> int:
        return self.input_code.units

    @property
    def num_outputs(self) -> int:
        return self.output_code.units

    def label(self, positions: Tensor) -> tuple[Examples, Tensor]:
        """Ask the teacher for positions (N, 3): the reachable ones as Examples, and the reachable mask."""
        angles, reachable = self.teacher.label(positions.to(torch.float64))
        pos = positions[reachable].to(self.dtype)
        ang = angles[reachable].to(self.dtype)
        return Examples(pos, ang, self.encode_positions(pos), self.encode_angles(ang)), reachable

    def coordinates(self, positions: Tensor) -> Tensor:
        """The coded coordinates (N, coded axes) of positions (N, 3)."""
        return positions[:, self.axes]

    def positions_of(self, coordinates: Tensor) -> Tensor:
        """Positions (N, 3) of coded coordinates (N, coded axes): the fixed axes at the box's low."""
        out = self.low.to(coordinates.dtype).expand(coordinates.shape[0], 3).clone()
        out[:, self.axes] = coordinates
        return out

    def grid_positions(self) -> Tensor:
        """Positions (G, 3), float64, of every grid point, in the order of ``space.levels``."""
        return self.positions_of(self.input_code.level_to_value(self.space.levels.to(torch.float64)))

    def encode_positions(self, positions: Tensor) -> Tensor:
        return self.input_code.encode(self.coordinates(positions).to(self.dtype)).to(self.dtype)

    def encode_angles(self, angles: Tensor) -> Tensor:
        return self.output_code.encode(angles.to(self.dtype)).to(self.dtype)

    def decode_angles(self, outputs: Tensor) -> Tensor:
        return self.output_code.decode(outputs)

    def genomes_to_positions(self, genomes: Tensor) -> tuple[Tensor, Tensor]:
        """Positions of input genomes (N, input units) and which genomes are valid codes."""
        valid = self.input_code.valid(genomes)
        return self.positions_of(self.input_code.decode(genomes)).to(self.dtype), valid

    def _build_space(self) -> ExampleSpace:
        levels = self.input_code.grid_levels()
        positions = self.positions_of(self.input_code.level_to_value(levels.to(torch.float64)))
        examples, reachable = self.label(positions)
        return ExampleSpace(levels, reachable, examples)

    def _random_reachable(self, n: int, seed: int) -> Examples:
        """n random reachable targets anywhere in the box (off the grid almost surely), drawn by seed."""
        g = torch.Generator().manual_seed(seed)
        low, high = self.low, self.high
        parts, have = [], 0
        for _ in range(50):
            if have >= n:
                break
            draw = torch.rand(max(2 * (n - have), 16), 3, generator=g, dtype=torch.float64) * (high - low) + low
            ex, _ = self.label(draw)
            parts.append(ex)
            have += len(ex)
        if n and have == 0:
            raise ValueError(f"no reachable target found in the workspace box {low.tolist()}..{high.tolist()}")
        cat = Examples.cat(parts) if parts else self.space.examples.empty()
        return cat.take(torch.arange(min(n, len(cat))))
