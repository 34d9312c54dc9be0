"""The simulated teacher: a robot arm, loaded from a URDF, that answers inverse-kinematics queries."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import pytorch_kinematics as pk
import torch
from torch import Tensor

from ..config.ranges import argument_problems
from ..config.rules import orientation_problem
from ..config.settings import TeacherSettings

__all__ = ["KinematicTeacher", "TeacherError", "load_serial_chain", "chain_problems", "rotation_angle"]


class TeacherError(ValueError):
    """A URDF, link, joint or teacher setting that cannot be used; the message names it."""


def load_serial_chain(path: str | Path, end_link: str, root_link: str = "") -> pk.SerialChain:
    """Load a serial chain from a URDF file, naming the file, link or problem on any failure."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"URDF file not found: '{path}'")
    text = path.read_text()
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        raise TeacherError(f"malformed URDF '{path}': {err}") from None
    if root.tag != "robot":
        raise TeacherError(f"malformed URDF '{path}': the root element is <{root.tag}>, expected <robot>")
    links = [str(el.get("name")) for el in root.findall("link")]
    if not links:
        raise TeacherError(f"malformed URDF '{path}': it defines no <link>")
    for name, what in ((end_link, "end link"), (root_link, "root link")):
        if name and name not in links:
            raise TeacherError(f"{what} '{name}' is not a link of URDF '{path}'; its links are: {', '.join(links)}")
    try:
        chain = pk.build_serial_chain_from_urdf(text, end_link, root_link)
    except Exception as err:  # the parser's own errors say little about which file failed
        raise TeacherError(f"could not build a kinematic chain from URDF '{path}' to '{end_link}': {err}") from err
    return chain


def chain_problems(
    chain: pk.SerialChain, joints: Sequence[str] | None, home: Sequence[float] | None, name: str = "the chain"
) -> list[tuple[str, str]]:
    """(``joints`` or ``home``, what is wrong) where the labelled joints or the home posture do not fit ``chain``
    (``name`` says which chain): validation's check of ``task.teacher`` and the teacher's own. None: not asked."""
    names = list(chain.get_joint_parameter_names(exclude_fixed=True))
    out: list[tuple[str, str]] = []
    unknown = [j for j in joints or () if j not in names]
    if unknown:
        out.append(("joints", f"{unknown} are not joints of {name}; its joints are {names}"))
    if home is not None:
        home = [float(h) for h in home]
        if len(home) != len(names):
            out.append(("home", f"must have one angle per joint of the chain ({len(names)}: {names}), got {len(home)}"))
        else:
            low, high = (list(map(float, v)) for v in chain.get_joint_limits())
            beyond = [
                f"{n}={h:g} not in [{lo:g}, {hi:g}]"
                for n, h, lo, hi in zip(names, home, low, high)
                if not lo <= h <= hi
            ]
            if beyond:
                out.append(("home", f"puts joints beyond their limits (radians): {', '.join(beyond)}"))
    return out


def _hand_down_rotation(azimuth: Tensor) -> Tensor:
    """Rotations whose z axis points straight down and whose x axis follows the target's azimuth."""
    c, s = torch.cos(azimuth), torch.sin(azimuth)
    rot = torch.zeros(azimuth.shape[0], 3, 3, dtype=azimuth.dtype, device=azimuth.device)
    # Rz(azimuth) @ Ry(pi): the hand points down and its roll stays fixed relative to the arm.
    rot[:, 0, 0] = -c
    rot[:, 0, 1] = -s
    rot[:, 1, 0] = -s
    rot[:, 1, 1] = c
    rot[:, 2, 2] = -1.0
    return rot


def _yaw_rotation(yaw: float, n: int, dtype: torch.dtype) -> Tensor:
    """n copies of Rz(yaw): the end link's x axis at ``yaw`` from +x in the x-y plane, its z axis along +z."""
    c, s = math.cos(yaw), math.sin(yaw)
    rot = torch.tensor([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], dtype=dtype)
    return rot.expand(n, 3, 3)


def rotation_angle(a: Tensor, b: Tensor) -> Tensor:
    """(N,) the angle, radians, of the rotation that takes rotations ``a`` (N, 3, 3) to ``b``: acos((tr(aᵀb) − 1)/2)."""
    trace = (a.transpose(-1, -2) @ b).diagonal(dim1=-2, dim2=-1).sum(-1)
    return torch.acos(((trace - 1.0) / 2.0).clamp(-1.0, 1.0))


class KinematicTeacher:
    """Leads the arm to a desired position and measures its joint angles (METHOD.md section 4).

    The answer comes from pytorch-kinematics' damped pseudo-inverse IK, started from one fixed home
    configuration, with the hand pointing straight down (METHOD.md 5.7: θ2 + θ3 + θ4 = −90° on the
    RV-M1), which leaves one solution within the joint limits. A planar arm fixes the end link's angle in
    the plane instead (``end_yaw``: its x axis at that angle from +x, METHOD.md §7). Every answer is checked by forward
    kinematics: a target missed by more than ``tolerance`` metres, or one that needs a joint beyond its
    limit, is unreachable and gets no label.

    Its arguments are asked the rules of the settings they come from (``TeacherSettings``' fields, the
    orientation rule, :func:`chain_problems`): the checks that validation makes, made once more by the same
    functions for a caller who builds a teacher without settings.
    """

    def __init__(
        self,
        chain: pk.SerialChain,
        joints: Sequence[str] | None = None,
        home: Sequence[float] | None = None,
        tolerance: float = 1e-3,
        rotation_tolerance: float = 1e-2,
        hand_down: bool = True,
        end_yaw: float | None = None,
        max_iterations: int = 60,
        step_size: float = 1.0,
        patience: int = 3,
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.chain = chain.to(dtype=dtype)
        self.dtype = dtype
        self.joint_names = list(self.chain.get_joint_parameter_names(exclude_fixed=True))
        low, high = self.chain.get_joint_limits()
        self.low = torch.as_tensor(low, dtype=dtype)
        self.high = torch.as_tensor(high, dtype=dtype)
        joints = self.joint_names if joints is None else list(joints)
        home = ((self.low + self.high) / 2).tolist() if home is None else list(home)
        arguments = {
            "joints": joints,
            "home": home,
            "tolerance": tolerance,
            "rotation_tolerance": rotation_tolerance,
            "end_yaw": end_yaw,
            "max_iterations": max_iterations,
            "step_size": step_size,
            "patience": patience,
        }
        problems = argument_problems(TeacherSettings, arguments)
        broken = {p.split(":")[0] for p in problems}  # asked no further, as validation asks no further
        fit = chain_problems(self.chain, None if "joints" in broken else joints, None if "home" in broken else home)
        problems += [f"{name}: {text}" for name, text in fit]
        orientation = None if "end_yaw" in broken else orientation_problem(hand_down, end_yaw)
        if orientation is not None:
            problems.append(f"end_yaw: {orientation}")
        if problems:
            raise TeacherError("; ".join(problems))
        self.joints = joints
        self.index = torch.tensor([self.joint_names.index(j) for j in self.joints])
        self.home = torch.as_tensor([float(h) for h in home], dtype=dtype)
        self.tolerance = float(tolerance)
        self.rotation_tolerance = float(rotation_tolerance)
        self.hand_down = bool(hand_down)
        self.end_yaw = None if end_yaw is None else float(end_yaw)
        self.max_iterations = int(max_iterations)
        self.step_size = float(step_size)
        # Unreachable targets never converge; stopping them once they stall keeps a batch fast.
        self.patience = int(patience)
        self._ik = self._solver(orientation_weight=1.0 if self.hand_down or self.end_yaw is not None else 0.0)
        self._path = self._end_path()
        self._pose_ik: pk.PseudoInverseIK | None = None  # solve_poses' solver, built when first asked
        self._closing: tuple[int, Tensor, float] | None = None  # the movement rule, found on first use

    def _solver(self, orientation_weight: float, clamp_to_limits: bool = False) -> pk.PseudoInverseIK:
        """pytorch-kinematics' damped pseudo-inverse from home, with this teacher's iterations, step and patience.

        It solves well below the acceptance tolerances so that labels are accurate; the forward-kinematics
        check decides what is reachable."""
        return pk.PseudoInverseIK(
            self.chain,
            retry_configs=self.home.unsqueeze(0),
            max_iterations=self.max_iterations,
            pos_tolerance=self.tolerance * 1e-3,
            rot_tolerance=self.rotation_tolerance * 1e-3,
            lr=self.step_size,
            early_stopping_any_converged=True,
            early_stopping_no_improvement="any",
            early_stopping_no_improvement_patience=self.patience,
            orientation_weight=orientation_weight,
            clamp_to_limits=clamp_to_limits,
        )

    def _end_path(self) -> list[tuple[Tensor, Tensor, Tensor | None, int, bool]] | None:
        """What the end link's position needs, cached once: per frame from the end link back to the root,
        (rotation, translation) of its fixed offset and, for a revolute frame, its joint axis and column
        in the joint vector, and whether the offset moves the origin. None where the chain has prismatic
        joints (``forward`` then asks the chain).
        """
        chain = self.chain
        try:
            types = chain.joint_type_indices.tolist()
            parents = chain._direct_parent_idx.tolist()
            joint_of = chain._joint_indices_clamped.tolist()
            offsets, axes = chain._static_offsets, chain.axes
            frame = int(chain.get_frame_indices(chain._serial_frames[-1].name)[0])
        except (AttributeError, IndexError, TypeError):  # another pytorch-kinematics layout
            return None
        path = []
        while frame >= 0:
            if types[frame] not in (0, 1):
                return None
            axis = axes[joint_of[frame]].clone() if types[frame] == 1 else None
            path.append(
                (
                    offsets[frame, :3, :3].clone(),
                    offsets[frame, :3, 3].clone(),
                    axis,
                    joint_of[frame],
                    bool((offsets[frame, :3, 3] != 0).any()),
                )
            )
            frame = parents[frame]
        return path

    def _end_position(self, q: Tensor) -> Tensor:
        """The end link's position for full joint vectors ``q``: the chain's product of transforms applied to
        the origin from the end back to the root, p <- R_offset (R_joint p) + t_offset, with R_joint p by
        Rodrigues' formula; no 4x4 matrix of any intermediate frame is formed."""
        p = torch.zeros(q.shape[0], 3, dtype=q.dtype)
        origin = True  # p is still the end link's origin: rotations leave it there
        assert self._path is not None  # only called where the chain's path was made
        for rotation, translation, axis, j, moves in self._path:
            if axis is not None and not origin:
                theta = q[:, j : j + 1]
                c, s = torch.cos(theta), torch.sin(theta)
                k = axis.expand_as(p)
                p = p * c + torch.linalg.cross(k, p) * s + k * ((p @ axis)[:, None] * (1 - c))
            p = p @ rotation.T + translation
            origin = origin and not moves
        return p

    @classmethod
    def from_urdf(cls, path: str | Path, end_link: str, root_link: str = "", **kwargs) -> KinematicTeacher:
        """Build a teacher from a URDF file; keyword arguments are those of the constructor."""
        return cls(load_serial_chain(path, end_link, root_link), **kwargs)

    @property
    def num_angles(self) -> int:
        return len(self.joints)

    @property
    def angle_low(self) -> Tensor:
        """Lower limits of the labelled joints, radians."""
        return self.low[self.index]

    @property
    def angle_high(self) -> Tensor:
        """Upper limits of the labelled joints, radians."""
        return self.high[self.index]

    def _check_positions(self, positions: Tensor) -> Tensor:
        positions = torch.as_tensor(positions)
        if positions.ndim != 2 or positions.shape[1] != 3:
            raise ValueError(f"positions must have shape (N, 3), got {tuple(positions.shape)}")
        if not torch.isfinite(positions).all():
            bad = (~torch.isfinite(positions).all(dim=1)).nonzero().flatten()[:5].tolist()
            raise ValueError(f"positions hold non-finite values (rows {bad} ...)")
        return positions

    def _full_config(self, angles: Tensor) -> Tensor:
        q = self.home.expand(angles.shape[0], -1).clone()
        q[:, self.index] = angles.to(self.dtype)
        return q

    def forward(self, angles: Tensor) -> Tensor:
        """Flange positions (N, 3), metres, for angles (N, len(joints)) of the labelled joints, radians."""
        angles = torch.as_tensor(angles)
        if angles.ndim != 2 or angles.shape[1] != self.num_angles:
            raise ValueError(
                f"angles must have shape (N, {self.num_angles}) for joints {self.joints}, got {tuple(angles.shape)}"
            )
        out_dtype = angles.dtype if angles.is_floating_point() else torch.get_default_dtype()
        if self._path is not None:
            return self._end_position(self._full_config(angles)).to(out_dtype)
        m = self.chain.forward_kinematics(self._full_config(angles)).get_matrix()
        return m[:, :3, 3].to(out_dtype)

    def forward_pose(self, angles: Tensor) -> Tensor:
        """Flange poses (N, 4, 4), metres, for angles (N, len(joints)) of the labelled joints, radians."""
        angles = torch.as_tensor(angles)
        return self.chain.forward_kinematics(self._full_config(angles)).get_matrix()

    def solve_poses(self, goals: Tensor) -> tuple[Tensor, Tensor]:
        """Joint angles (N, len(joints)) and a reachable flag (N,) for full flange poses ``goals`` (N, 4, 4).

        The whole pose is the goal (position and orientation, weighted alike), solved from home by the
        damped pseudo-inverse with each step clamped to the joint limits (a six-joint arm's limits leave
        one branch: ``urdf/ur5.urdf``; a seven-joint arm's answer is the posture the path from home ends on:
        ``urdf/panda.urdf``). Reachable: within ``tolerance`` metres of the position and
        ``rotation_tolerance`` radians of the orientation (:func:`rotation_angle`) by forward kinematics,
        and within the limits; the other rows hold NaN angles.
        """
        goals = torch.as_tensor(goals).to(self.dtype)
        if goals.ndim != 3 or goals.shape[1:] != (4, 4):
            raise ValueError(f"goals must have shape (N, 4, 4), got {tuple(goals.shape)}")
        if self._pose_ik is None:
            self._pose_ik = self._solver(orientation_weight=1.0, clamp_to_limits=True)
        with torch.inference_mode():
            q = self._pose_ik.solve(pk.Transform3d(matrix=goals, dtype=self.dtype)).solutions[:, 0]
            m = self.chain.forward_kinematics(q).get_matrix()
            reachable = (m[:, :3, 3] - goals[:, :3, 3]).norm(dim=1) <= self.tolerance
            reachable &= rotation_angle(m[:, :3, :3], goals[:, :3, :3]) <= self.rotation_tolerance
            reachable &= ((q >= self.low - 1e-9) & (q <= self.high + 1e-9)).all(dim=1) & torch.isfinite(q).all(dim=1)
            angles = q[:, self.index].clone()
            angles[~reachable] = float("nan")
        return angles.clone(), reachable.clone()

    # ------------------------------------------------------------------------- movements
    def _closing_rule(self) -> tuple[int, Tensor, float] | None:
        """How the orientation rule closes a movement: (column of the closing joint among the labelled ones,
        signs (labelled joints,) of the joints it sums, the sum it keeps); None without an orientation rule.

        The closing joint is the last labelled one; the joints it sums are the labelled joints whose axes
        are parallel to its own (the RV-M1's shoulder, elbow and wrist pitch about one horizontal axis:
        θ2 + θ3 + θ4 = −90°, METHOD.md 5.7; the planar arm's three joints about z: θ1 + θ2 + θ3 = end yaw).
        Turning those joints together turns the end link about that one axis, so their signed sum is
        its orientation; the sum is read at the home posture, which must meet the rule.
        """
        if not (self.hand_down or self.end_yaw is not None):
            return None
        if self._closing is not None:
            return self._closing
        home = self.home.unsqueeze(0)
        axes = self.chain.jacobian(home)[0, 3:, :][:, self.index]  # (3, labelled): world axes of the joints
        last = self.num_angles - 1
        signs = axes.T @ axes[:, last]
        signs = torch.where(signs.abs() > 1 - 1e-9, signs.sign(), torch.zeros_like(signs))
        total = float((signs * home[0, self.index]).sum())
        self._closing = (last, signs, total)
        if not bool(self.meets_orientation(home).all()):
            self._closing = None
            raise TeacherError(
                f"movements close the orientation rule from the home posture, which does not meet it: home "
                f"{self.home.tolist()} (hand_down={self.hand_down}, end_yaw={self.end_yaw})"
            )
        return self._closing

    def meets_orientation(self, q: Tensor) -> Tensor:
        """(N,) bool: full joint vectors ``q`` (N, all joints) that hold the hand as the orientation rule says."""
        m = self.chain.forward_kinematics(q.to(self.dtype)).get_matrix()
        ok = torch.ones(q.shape[0], dtype=torch.bool)
        if self.hand_down:
            ok &= torch.acos((-m[:, 2, 2]).clamp(-1.0, 1.0)) <= self.rotation_tolerance
        elif self.end_yaw is not None:
            want = torch.tensor([math.cos(self.end_yaw), math.sin(self.end_yaw), 0.0], dtype=self.dtype)
            ok &= torch.acos((m[:, :3, 0] @ want).clamp(-1.0, 1.0)) <= self.rotation_tolerance
        return ok

    def complete(self, angles: Tensor) -> tuple[Tensor, Tensor]:
        """A movement's joint angles: ``angles`` (N, labelled joints) with the free joints clamped to their limits
        and the closing joint set by the orientation rule (:meth:`_closing_rule`); and (N,) whether the
        closing joint then lies within its own limits (else the arm cannot hold the hand so: no movement).
        Without an orientation rule every joint is clamped and every movement holds."""
        angles = torch.as_tensor(angles).to(self.dtype)
        low, high = self.angle_low, self.angle_high
        out = torch.minimum(torch.maximum(angles, low), high)
        rule = self._closing_rule()
        if rule is None:
            return out, torch.ones(out.shape[0], dtype=torch.bool)
        last, signs, total = rule
        others = signs.clone()
        others[last] = 0.0
        out[:, last] = (total - out @ others) / signs[last]
        eps = 1e-9
        holds = (out[:, last] >= low[last] - eps) & (out[:, last] <= high[last] + eps)
        return out, holds & torch.isfinite(out).all(dim=1)

    def label(self, positions: Tensor) -> tuple[Tensor, Tensor]:
        """Joint angles (N, len(joints)), radians, and a reachable flag (N,) for positions (N, 3), metres.

        Rows that are not reachable hold NaN angles: they have no label.
        """
        positions = self._check_positions(positions)
        out_dtype = positions.dtype if positions.is_floating_point() else torch.get_default_dtype()
        n = positions.shape[0]
        if n == 0:
            return torch.empty(0, self.num_angles, dtype=out_dtype), torch.empty(0, dtype=torch.bool)
        with torch.inference_mode():  # the IK needs no autograd: fewer dispatch keys per op, the same numbers
            angles, reachable = self._label(positions.to(self.dtype))
        # copies made outside inference mode are ordinary tensors: labels may meet autograd later
        return angles.to(out_dtype, copy=True), reachable.clone()

    def _label(self, target: Tensor) -> tuple[Tensor, Tensor]:
        """The IK answer and the FK check for targets (N, 3) in the teacher's dtype."""
        n = target.shape[0]
        goal = torch.eye(4, dtype=self.dtype).repeat(n, 1, 1)
        goal[:, :3, 3] = target
        if self.hand_down:
            goal[:, :3, :3] = _hand_down_rotation(torch.atan2(target[:, 1], target[:, 0]))
        elif self.end_yaw is not None:
            goal[:, :3, :3] = _yaw_rotation(self.end_yaw, n, self.dtype)
        solution = self._ik.solve(pk.Transform3d(matrix=goal, dtype=self.dtype))
        q = solution.solutions[:, 0]
        # The solver's own convergence flags are not trusted: the forward kinematics decides.
        m = self.chain.forward_kinematics(q).get_matrix()
        reachable = (m[:, :3, 3] - target).norm(dim=1) <= self.tolerance
        if self.hand_down:
            down = -m[:, :3, 2]  # the tool axis must point along -z
            reachable &= torch.acos(down[:, 2].clamp(-1.0, 1.0)) <= self.rotation_tolerance
        elif self.end_yaw is not None:  # the end link's x axis must point along the yaw in the plane
            want = torch.tensor([math.cos(self.end_yaw), math.sin(self.end_yaw), 0.0], dtype=self.dtype)
            reachable &= torch.acos((m[:, :3, 0] @ want).clamp(-1.0, 1.0)) <= self.rotation_tolerance
        eps = 1e-9
        reachable &= ((q >= self.low - eps) & (q <= self.high + eps)).all(dim=1)
        reachable &= torch.isfinite(q).all(dim=1)
        angles = q[:, self.index].clone()
        angles[~reachable] = float("nan")
        return angles, reachable
