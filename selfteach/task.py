"""A learning task: a teacher, a workspace box, its codes, and the space of all possible examples."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch
from torch import Tensor

from .codes import VectorCode, vector_code
from .resources import package_data
from .settings import TaskSettings
from .teacher import KinematicTeacher

__all__ = ["Examples", "ExampleSpace", "IKTask", "resolve_path"]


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

    levels: Tensor  # (G, 3) integer grid levels of every grid point
    reachable: Tensor  # (G,) bool
    examples: Examples  # the reachable grid points, labelled

    @property
    def num_points(self) -> int:
        return self.levels.shape[0]

    @property
    def num_reachable(self) -> int:
        return len(self.examples)


class IKTask:
    """Inverse kinematics of an arm: positions in a workspace box to joint angles, both coded as units."""

    def __init__(self, teacher: KinematicTeacher, input_code: VectorCode, output_code: VectorCode,
                 offgrid_targets: int = 500, offgrid_seed: int = 0, name: str = "ik",
                 dtype: torch.dtype = torch.float32) -> None:
        if input_code.dims != 3:
            raise ValueError(f"the input code must code 3 coordinates, it codes {input_code.dims}")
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
        self.offgrid_seed = offgrid_seed
        self.space = self._build_space()
        self.offgrid = self._random_reachable(offgrid_targets, offgrid_seed)

    @classmethod
    def from_settings(cls, s: TaskSettings, dtype: torch.dtype = torch.float32) -> "IKTask":
        t = s.teacher
        teacher = KinematicTeacher.from_urdf(
            resolve_path(t.urdf), t.end_link, t.root_link, joints=list(t.joints), home=list(t.home),
            tolerance=t.tolerance, rotation_tolerance=t.rotation_tolerance, hand_down=t.hand_down,
            max_iterations=t.max_iterations, step_size=t.step_size, patience=t.patience,
        )
        input_code = vector_code(s.input_code.kind, s.input_code.units, list(s.workspace_low),
                                 list(s.workspace_high), levels=s.input_code.levels, names=["x", "y", "z"])
        output_code = vector_code(s.output_code.kind, s.output_code.units, teacher.angle_low.tolist(),
                                  teacher.angle_high.tolist(), levels=s.output_code.levels, names=teacher.joints)
        return cls(teacher, input_code, output_code, s.offgrid_targets, s.offgrid_seed, s.name, dtype=dtype)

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

    def encode_positions(self, positions: Tensor) -> Tensor:
        return self.input_code.encode(positions.to(self.dtype)).to(self.dtype)

    def encode_angles(self, angles: Tensor) -> Tensor:
        return self.output_code.encode(angles.to(self.dtype)).to(self.dtype)

    def decode_angles(self, outputs: Tensor) -> Tensor:
        return self.output_code.decode(outputs)

    def genomes_to_positions(self, genomes: Tensor) -> tuple[Tensor, Tensor]:
        """Positions of input genomes (N, input units) and which genomes are valid codes."""
        valid = self.input_code.valid(genomes)
        return self.input_code.decode(genomes).to(self.dtype), valid

    def _build_space(self) -> ExampleSpace:
        levels = self.input_code.grid_levels()
        positions = self.input_code.level_to_value(levels.to(torch.float64))
        examples, reachable = self.label(positions)
        return ExampleSpace(levels, reachable, examples)

    def _random_reachable(self, n: int, seed: int) -> Examples:
        """n random reachable targets anywhere in the box (off the grid almost surely), drawn by seed."""
        g = torch.Generator().manual_seed(seed)
        low = self.input_code.low.to(torch.float64)
        high = self.input_code.high.to(torch.float64)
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
