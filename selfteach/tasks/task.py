"""A learning task: a teacher, a workspace box, its codes, and the space of all possible examples."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar

import torch
from torch import Tensor

from ..config.ranges import argument_problems
from ..config.resources import package_data
from ..config.rules import workspace_problem
from ..config.settings import TaskSettings
from .capabilities import Covering, Differentiable, Searchable, central_jacobian
from .codes import VectorCode, vector_code
from .domain import Domain, plain_coordinates
from .examples import EXAMPLE_FIELDS, Examples, ExampleSpace
from .metrics import grid_scores
from .teacher import KinematicTeacher

__all__ = [
    "Examples",  # from .examples, where they live
    "ExampleSpace",
    "EXAMPLE_FIELDS",
    "GridTask",
    "ArmTask",
    "IKTask",
    "FunctionTeacher",
    "redraw_outside",
    "resolve_path",
    "coded_axes",
    "axis_names",
    "input_code_of",
    "TASK_KINDS",
    "register_task",
    "task_class",
    "build_task_of",
]

AXES = ("x", "y", "z")


def axis_names(dims: int) -> tuple[str, ...]:
    """The names of a box's coordinates: x, y, z for three (an arm's position), else x1 .. xD."""
    return AXES if dims == 3 else tuple(f"x{i + 1}" for i in range(dims))


def coded_axes(low: Sequence[float], high: Sequence[float]) -> list[int]:
    """The axes of a workspace box that are inputs: those with low < high. An axis with low == high is
    fixed (a planar arm's z): every position has that coordinate, and the input code spends no unit on it."""
    return [i for i, (lo, hi) in enumerate(zip(low, high)) if lo < hi]


def input_code_of(s: TaskSettings) -> VectorCode:
    """The input code of a task's settings: one code per coded axis of its workspace box."""
    axes = coded_axes(s.workspace_low, s.workspace_high)
    return vector_code(
        s.input_code.kind,
        s.input_code.units,
        [s.workspace_low[i] for i in axes],
        [s.workspace_high[i] for i in axes],
        levels=s.input_code.levels,
        names=[axis_names(len(s.workspace_low))[i] for i in axes],
    )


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


def redraw_outside(task, positions: Tensor, draw, tries: int = 1000) -> Tensor:
    """``positions`` (N, D) with those outside ``task.inside`` (the task's stated domain) drawn again by
    ``draw(n)`` until inside: uniform in the domain. A task whose domain is its whole box draws nothing more."""
    outside = ~task.inside(positions)
    for _ in range(tries):
        if not bool(outside.any()):
            return positions
        positions = positions.clone()
        positions[outside] = draw(int(outside.sum())).to(positions.dtype)
        outside = ~task.inside(positions)
    raise ValueError(f"no point of the task's domain found in {tries} draws of its box: is the domain empty?")


class FunctionTeacher:
    """A teacher given by a function: positions (N, D) float64 -> values (N, A), NaN where it cannot answer.

    The simplest teacher of a new task (README "Add your own task"): ``fn`` labels a batch at once; a row
    with any NaN counts as a query the teacher could not answer (an unreachable target for an arm).
    ``names`` are the labelled values' names and ``low``/``high`` their ranges, which the output code covers.
    """

    def __init__(
        self, fn: Callable[[Tensor], Tensor], names: Sequence[str], low: Sequence[float], high: Sequence[float]
    ) -> None:
        if not (len(names) == len(low) == len(high)) or not names:
            raise ValueError(
                f"a teacher needs one name, low and high per labelled value, got names={list(names)}, "
                f"low={list(low)}, high={list(high)}"
            )
        bad = [n for n, lo, hi in zip(names, low, high) if not lo < hi]
        if bad:
            raise ValueError(f"every labelled value needs low < high, not so for {bad}")
        self.fn = fn
        self.joints = list(names)
        self._low = torch.tensor([float(v) for v in low], dtype=torch.float64)
        self._high = torch.tensor([float(v) for v in high], dtype=torch.float64)

    @property
    def num_values(self) -> int:
        return len(self.joints)

    @property
    def angle_low(self) -> Tensor:
        return self._low

    @property
    def angle_high(self) -> Tensor:
        return self._high

    def label(self, positions: Tensor) -> tuple[Tensor, Tensor]:
        """Values (N, A), float64 (zeros where unanswered), and the (N,) answered mask."""
        values = torch.as_tensor(self.fn(positions.to(torch.float64))).to(torch.float64)
        if values.dim() == 1:
            values = values.unsqueeze(1)
        if values.shape != (positions.shape[0], self.num_values):
            raise ValueError(
                f"the teacher function returned shape {tuple(values.shape)} for {positions.shape[0]} "
                f"positions; expected ({positions.shape[0]}, {self.num_values}) for {self.joints}"
            )
        answered = torch.isfinite(values).all(dim=1)
        return torch.where(answered.unsqueeze(1), values, torch.zeros_like(values)), answered


class GridTask:
    """A task on a box of D coordinates: a teacher, its codes, the grid of all inputs (optional), a reference set.

    What every task of the loop shares (``selfteach.tasks.interface.Task``). Positions are points (N, D)
    of the box, D its number of coordinates (an arm's (x, y, z): D = 3); the input code covers the box's
    coded axes (those with low < high; a fixed axis's coordinate is ``low`` of the box in every position
    and no input, see ``coded_axes``). The teacher's answers are called *angles* for the arm they were
    first written for: any labelled values, coded by ``output_code``.

    With ``grid`` (the default) the teacher labels every grid point of the input code up front
    (``space``: G's set, the pool of the pool methods). Without one (``grid=False``: a box of many
    coordinates, where no grid can be listed) the reference set takes the grid's place: ``space``
    holds its examples, all answered, so G and every ``grid/`` metric are read on it, and the seed
    examples are drawn from it, as they are drawn from the grid that G is read on otherwise.

    A new task subclasses this and defines ``make_teacher`` (README "Add your own task"); it may
    override ``metrics`` (what judges a model), ``categories`` (eq. 11's classes of a labelled example)
    and ``reference_set`` (the off-grid examples; default: random answered positions in the box).
    """

    #: The keys ``metrics`` returns (besides the prefix): every record and summary holds them.
    metric_names: tuple[str, ...] = ("G", "value_error", "error")
    #: The metric a sweep minimises, of the reference set: the summary key ``offgrid_<objective>``.
    objective: str = "value_error"
    #: Does ``categories`` give every labelled example a class (eq. 11 class-balanced reproductivity)?
    has_categories: bool = False
    num_categories: int | None = None
    #: The settings of ``task.params``: a dataclass whose fields carry their defaults and rules
    #: (``selfteach.config.constraints.setting``), which validation asks as it asks every other setting
    #: (``selfteach.config.ranges.params_problems``); None: the task declares none, and its params pass as given.
    Params: ClassVar[type | None] = None

    def __init__(
        self,
        teacher,
        input_code: VectorCode,
        output_code: VectorCode,
        offgrid_targets: int = 500,
        offgrid_seed: int = 0,
        name: str = "task",
        dtype: torch.dtype = torch.float32,
        workspace_low: Sequence[float] | None = None,
        workspace_high: Sequence[float] | None = None,
        params: Mapping[str, Any] | None = None,
        grid: bool = True,
    ) -> None:
        if workspace_low is None and workspace_high is None:
            workspace_low, workspace_high = input_code.low.tolist(), input_code.high.tolist()
        if workspace_low is None or workspace_high is None:
            raise ValueError(
                f"give both workspace_low and workspace_high, or neither (the input code's box), got "
                f"{workspace_low} and {workspace_high}"
            )
        # the rules validation asks of task.workspace_low/high and task.offgrid_targets, for a caller without settings
        problems = argument_problems(TaskSettings, {"offgrid_targets": offgrid_targets})
        box = workspace_problem(workspace_low, workspace_high)
        if box is not None:
            problems.insert(0, f"workspace_low/high: {box}")
        if problems:
            raise ValueError("; ".join(problems))
        self.axes = coded_axes(workspace_low, workspace_high)
        names = axis_names(len(workspace_low))
        if input_code.dims != len(self.axes):
            raise ValueError(
                f"the input code must code the {len(self.axes)} coordinates "
                f"{[names[i] for i in self.axes]} of the box {list(workspace_low)}..{list(workspace_high)}"
                f" whose low < high, it codes {input_code.dims}"
            )
        if output_code.dims != len(teacher.joints):
            raise ValueError(
                f"the output code codes {output_code.dims} values; the teacher labels "
                f"{len(teacher.joints)} values {teacher.joints}"
            )
        self.name = name
        self.teacher = teacher
        self.input_code = input_code
        self.output_code = output_code
        self.dtype = dtype
        self.params = dict(params or {})
        self.low = torch.tensor([float(v) for v in workspace_low], dtype=torch.float64)
        self.high = torch.tensor([float(v) for v in workspace_high], dtype=torch.float64)
        self.offgrid_seed = offgrid_seed
        self.gridded = bool(grid)
        if self.gridded:
            self.space = self._build_space()
            self.offgrid = self.reference_set(offgrid_targets, offgrid_seed)
        else:
            self.offgrid = self.reference_set(offgrid_targets, offgrid_seed)
            if len(self.offgrid) == 0:
                raise ValueError(
                    f"the task '{name}' has no grid and its reference set of offgrid_targets={offgrid_targets} "
                    f"came back empty: G is read on it"
                )
            self.space = ExampleSpace(None, torch.ones(len(self.offgrid), dtype=torch.bool), self.offgrid)

    # ------------------------------------------------------------------ what a new task defines
    @classmethod
    def make_teacher(cls, params: Mapping[str, Any]):
        """The teacher of this task from ``task.params`` (a :class:`FunctionTeacher` is the usual one), which
        validation has checked against ``Params`` (read them as ``Params(**params)``: the defaults fill in)."""
        raise NotImplementedError(f"{cls.__name__} must define make_teacher(params) (README 'Add your own task')")

    @classmethod
    def teacher_of(cls, s: TaskSettings):
        """The teacher of settings ``s``: ``make_teacher(s.params)``; an arm reads ``s.teacher`` instead."""
        return cls.make_teacher(dict(s.params))

    @classmethod
    def from_settings(cls, s: TaskSettings, dtype: torch.dtype = torch.float32) -> GridTask:
        """The task of ``s``: its box and input code, its teacher (``teacher_of``), an output code over its values."""
        teacher = cls.teacher_of(s)
        output_code = vector_code(
            s.output_code.kind,
            s.output_code.units,
            teacher.angle_low.tolist(),
            teacher.angle_high.tolist(),
            levels=s.output_code.levels,
            names=teacher.joints,
        )
        return cls(
            teacher,
            input_code_of(s),
            output_code,
            s.offgrid_targets,
            s.offgrid_seed,
            s.name,
            dtype=dtype,
            workspace_low=list(s.workspace_low),
            workspace_high=list(s.workspace_high),
            params=s.params,
            grid=s.grid,
        )

    def metrics(self, outputs: Tensor, examples: Examples) -> dict[str, float]:
        """What judges a model's ``outputs`` (N, output units) on labelled ``examples``: ``metric_names``.

        G is the fraction of examples whose every decoded value lies within half an output level of the
        teacher's (docs/METHOD.md §5.5); ``value_error`` the mean absolute difference of the decoded
        values; ``error`` the mean squared error of the output units (eq. 7 per example).
        """
        values = self.decode_angles(outputs)
        out = grid_scores(self.output_code, outputs, values, examples)
        out["value_error"] = float((values.to(torch.float64) - examples.values.to(torch.float64)).abs().mean())
        return out

    def categories(self, examples: Examples) -> Tensor:
        """(N,) integer class of each labelled example (eq. 11); only tasks with ``has_categories``."""
        raise NotImplementedError(f"the task '{self.name}' ({type(self).__name__}) defines no categories")

    def reference_set(self, n: int, seed: int) -> Examples:
        """The labelled examples off the grid that the ``offgrid/`` metrics use: n random answered positions."""
        return self.random_answered(n, seed)

    @property
    def num_inputs(self) -> int:
        return self.input_code.units

    @property
    def num_outputs(self) -> int:
        return self.output_code.units

    @property
    def dims(self) -> int:
        """D, the coordinates of a position (the box's, fixed axes included)."""
        return self.low.numel()

    @property
    def axis_names(self) -> tuple[str, ...]:
        """The names of the box's coordinates (:func:`axis_names`), as the figures label them."""
        return axis_names(self.dims)

    def label(self, positions: Tensor) -> tuple[Examples, Tensor]:
        """Ask the teacher for positions (N, D): the reachable ones as Examples, and the reachable mask."""
        angles, reachable = self.teacher.label(positions.to(torch.float64))
        pos = positions[reachable].to(self.dtype)
        ang = angles[reachable].to(self.dtype)
        return Examples(pos, ang, self.encode_positions(pos), self.encode_angles(ang)), reachable

    def coordinates(self, positions: Tensor) -> Tensor:
        """The coded coordinates (N, coded axes) of positions (N, D)."""
        return positions[:, self.axes]

    def positions_of(self, coordinates: Tensor) -> Tensor:
        """Positions (N, D) of coded coordinates (N, coded axes): the fixed axes at the box's low."""
        out = self.low.to(coordinates.dtype).expand(coordinates.shape[0], self.dims).clone()
        out[:, self.axes] = coordinates
        return out

    def inside(self, positions: Tensor) -> Tensor:
        """(N,) bool: which positions (N, D) lie in the task's stated input domain; the whole box here. A task
        whose domain is a part of its box (``PoseTask``: a ball of rotation vectors) says which part, and
        creation and the box pools then draw and propose only there: a point outside is no question of the
        task, not a query the teacher could not answer. Such a task says the same in ``domain_of``."""
        return torch.ones(positions.shape[0], dtype=torch.bool)

    @classmethod
    def domain_of(cls, s: TaskSettings) -> Domain:
        """The task's input domain from its settings alone, as a trained model checks it: the box
        ``s.workspace_low``..``high``, its coordinates named as :func:`axis_names` names them, plain numbers.
        A task whose ``inside`` is a part of its box (``PoseTask``) adds that part here."""
        return Domain(s.workspace_low, s.workspace_high, plain_coordinates(axis_names(len(s.workspace_low))))

    def grid_positions(self) -> Tensor:
        """Positions (G, D), float64, of every grid point, in the order of ``space.levels``; without a
        grid those of the reference set, which takes its place."""
        if not self.gridded:
            return self.space.examples.positions.to(torch.float64)
        levels = self.space.levels
        assert levels is not None  # a gridded task lists its grid's levels
        return self.positions_of(self.input_code.level_to_value(levels.to(torch.float64)))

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

    def random_answered(self, n: int, seed: int) -> Examples:
        """n random positions anywhere in the box (off the grid almost surely) that the teacher answered
        (an arm: reachable targets), labelled, drawn by ``seed``."""
        g = torch.Generator().manual_seed(seed)
        low, high = self.low, self.high
        parts, have = [], 0
        for _ in range(50):
            if have >= n:
                break
            draw = torch.rand(max(2 * (n - have), 16), self.dims, generator=g, dtype=torch.float64)
            ex, _ = self.label(draw * (high - low) + low)
            parts.append(ex)
            have += len(ex)
        if n and have == 0:
            raise ValueError(f"no reachable target found in the workspace box {low.tolist()}..{high.tolist()}")
        cat = Examples.cat(parts) if parts else self.space.examples.empty()
        return cat.take(torch.arange(min(n, len(cat))))


class ArmTask(GridTask):
    """An arm given by a URDF (``task.teacher``): its teacher is built from the arm's settings, and its joint
    limits and home posture are known. What it offers beyond that is in its capabilities
    (:mod:`selfteach.tasks.capabilities`): :class:`IKTask` moves and is searched by a critic, the pose moves."""

    metric_names: tuple[str, ...] = ("G", "angle_error_deg", "position_error_mm", "error")
    objective = "position_error_mm"

    @classmethod
    def teacher_of(cls, s: TaskSettings) -> Any:
        """The arm's teacher: the arm of ``s.teacher`` (:meth:`arm_of`); the pose wraps it."""
        return cls.arm_of(s)

    @classmethod
    def arm_of(cls, s: TaskSettings) -> KinematicTeacher:
        """The arm of ``s.teacher``: its URDF, chain, joints, home and orientation rule."""
        t = s.teacher
        return KinematicTeacher.from_urdf(
            resolve_path(t.urdf),
            t.end_link,
            t.root_link,
            joints=list(t.joints),
            home=list(t.home),
            tolerance=t.tolerance,
            rotation_tolerance=t.rotation_tolerance,
            hand_down=t.hand_down,
            end_yaw=t.end_yaw,
            max_iterations=t.max_iterations,
            step_size=t.step_size,
            patience=t.patience,
        )

    @classmethod
    def domain_of(cls, s: TaskSettings) -> Domain:
        """The box, its coordinates in metres (an arm's flange position)."""
        return Domain(s.workspace_low, s.workspace_high, plain_coordinates(axis_names(len(s.workspace_low)), "m"))

    # ------------------------------------------------------------------------- the arm
    @property
    def home_angles(self) -> Tensor:
        """The home posture's angles (labelled joints,), radians: where movements start."""
        return self.teacher.home[self.teacher.index]

    @property
    def joint_low(self) -> Tensor:
        """Lower limits (labelled joints,) of the joints a movement sets, radians."""
        return self.teacher.angle_low

    @property
    def joint_high(self) -> Tensor:
        """Upper limits (labelled joints,) of the joints a movement sets, radians."""
        return self.teacher.angle_high


class IKTask(ArmTask, Searchable, Differentiable, Covering):
    """Inverse kinematics of an arm: positions in a workspace box to joint angles, both coded as units.

    Any arm given by a URDF, chosen by config alone (``task=rvm1``, ``task=planar3``); its teacher is
    :class:`~selfteach.tasks.teacher.KinematicTeacher` (pytorch-kinematics). Its metrics add the mean joint-angle
    error (degrees) and the mean position error (mm) that the decoded angles lead to. It moves
    (:class:`Movable`), a critic can search it (:class:`Searchable`), its positions have a Jacobian in the angles
    (:class:`Differentiable`: a redundant arm's posture rule) and it measures coverage (:class:`Covering`).
    """

    # ------------------------------------------------------------------------- movements
    def move(self, angles: Tensor) -> tuple[Examples, Tensor]:
        """Move the arm to ``angles`` (N, labelled joints) and see where the hand went: forward kinematics only.

        How the task bounds a movement: the free joints are clamped to their limits and the closing
        joint is set by the orientation rule (``KinematicTeacher.complete``: the RV-M1's hand down fixes
        the wrist pitch, a planar arm's end yaw its last joint); a movement whose closing joint would
        pass its limit, or whose hand lands outside the workspace box, teaches nothing (a wasted
        movement). Returns the kept movements as Examples (the reached position, the angles that
        reached it) and the (N,) kept mask.
        """
        completed, reached, holds = self.reach(angles)
        eps = 1e-9
        inside = ((reached >= self.low - eps) & (reached <= self.high + eps)).all(dim=1)
        kept = holds & inside
        # a fixed axis (a planar arm's z) holds the box's value exactly, as every position of the task does
        pos = self.positions_of(self.coordinates(reached[kept])).to(self.dtype)
        ang = completed[kept].to(self.dtype)
        return Examples(pos, ang, self.encode_positions(pos), self.encode_angles(ang)), kept

    def complete(self, angles: Tensor) -> tuple[Tensor, Tensor]:
        """A movement's angles (N, joints) by the teacher's rule (``KinematicTeacher.complete``) and whether they hold."""
        return self.teacher.complete(angles.to(torch.float64))

    def reach(self, angles: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        """Where movements to ``angles`` (N, labelled joints) put the hand: the completed angles (N, joints), the
        reached positions (N, 3), both float64, and (N,) whether the arm can hold them (``KinematicTeacher.complete``)."""
        completed, holds = self.teacher.complete(angles.to(torch.float64))
        return completed, self.teacher.forward(completed), holds

    def coordinate_jacobian(self, angles: Tensor) -> Tensor:
        """(N, D, joints) float64: d(position)/d(angles) of the movement to ``angles`` (N, joints), by central
        differences of ``reach`` (the orientation rule's closing joint and the limits applied, so a joint the rule
        sets or a limit holds has no column: a posture rule may move it freely, the movement sets it anyway)."""
        return central_jacobian(lambda q: self.reach(q)[1], angles)

    def reach_errors_mm(self, outputs: Tensor, examples: Examples) -> Tensor:
        """(N,) distance, mm, from each example's position to where the decoded ``outputs`` put the hand."""
        reached = self.teacher.forward(self.decode_angles(outputs).to(torch.float64))
        return (reached - examples.positions.to(torch.float64)).norm(dim=1) * 1000.0

    def metrics(self, outputs: Tensor, examples: Examples) -> dict[str, float]:
        """G, mean joint-angle error (degrees), mean flange position error (mm) and the unit error.

        The angle error compares the decoded outputs with the teacher's angles; the position error runs
        the decoded angles through the teacher's forward kinematics and measures the distance to the target.
        """
        angles = self.decode_angles(outputs)
        out = grid_scores(self.output_code, outputs, angles, examples)
        out["angle_error_deg"] = float((angles - examples.angles).abs().mean() * 180.0 / math.pi)
        reached = self.teacher.forward(angles.to(torch.float64))
        out["position_error_mm"] = float((reached - examples.positions.to(torch.float64)).norm(dim=1).mean() * 1000.0)
        return out


# ------------------------------------------------------------------------------- which class a kind names
TASK_KINDS: dict[str, str] = {
    "ik": "selfteach.tasks.task:IKTask",
    "spirals": "selfteach.tasks.spirals:SpiralsTask",
    "ball": "selfteach.tasks.ball:BallTask",
    "pose": "selfteach.tasks.pose:PoseTask",
}


def register_task(kind: str, cls: type | str) -> None:
    """Make ``task.kind: <kind>`` build ``cls`` (a class, or its import path ``"package.module:Class"``)."""
    if not isinstance(kind, str) or not kind or ":" in kind:
        raise ValueError(f"a task kind is a plain name such as 'spirals', got {kind!r}")
    TASK_KINDS[kind] = cls if isinstance(cls, str) else f"{cls.__module__}:{cls.__qualname__}"


def task_class(kind: str) -> type:
    """The task class of ``task.kind``: a registered kind or an import path ``package.module:Class``.

    Raises ``ValueError`` naming the kind and what is wrong (unknown name, module not importable, no such
    class, not a task class with ``from_settings``).
    """
    if not isinstance(kind, str) or not kind:
        raise ValueError(
            f"task.kind must be a task name ({', '.join(sorted(TASK_KINDS))}) or 'package.module:Class', got {kind!r}"
        )
    path = TASK_KINDS.get(kind, kind)
    if ":" not in path:
        raise ValueError(
            f"task.kind '{kind}' is not a known task ({', '.join(sorted(TASK_KINDS))}) nor an import "
            f"path 'package.module:Class'"
        )
    module_name, _, attr = path.partition(":")
    import importlib

    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        raise ValueError(
            f"task.kind '{kind}': cannot import module '{module_name}' ({err}); is it on the Python "
            f"path (run from its folder, or PYTHONPATH)?"
        ) from None
    cls: Any = module
    for part in attr.split("."):
        cls = getattr(cls, part, None)
        if cls is None:
            raise ValueError(f"task.kind '{kind}': module '{module_name}' has no '{attr}'")
    if not (isinstance(cls, type) and callable(getattr(cls, "from_settings", None))):
        raise ValueError(
            f"task.kind '{kind}': '{path}' is not a task class with from_settings(settings, dtype) "
            f"(subclass selfteach.tasks.task.GridTask)"
        )
    return cls


def build_task_of(s: TaskSettings, dtype: torch.dtype = torch.float32) -> GridTask:
    """The task of settings ``s``: ``task_class(s.kind).from_settings(s, dtype)``."""
    cls: Any = task_class(getattr(s, "kind", "ik"))
    return cls.from_settings(s, dtype=dtype)
