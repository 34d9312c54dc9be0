"""The lessons tables' own columns: what a comparison of learning without a teacher reads off its runs.

A comparison file names them (``columns:`` in ``configs/comparison/<task>.yaml``, e.g. ``rvm1_lessons``) and
the report adds them to its tables (:mod:`selfteach.analysis.report`): the share of lessons wasted, the
movements spent per example learned (a critic searches each goal's angles by several movements), and on a
redundant arm how far its lessons disagree on the posture of one position and what a net that averaged
their postures would reach. Each is a function of a finished run (:class:`~selfteach.analysis.runs.MethodRun`).
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from pathlib import Path

__all__ = [
    "COLUMNS",
    "movements_per_example",
    "yaw_disagreement",
    "averaging_miss",
    "neighbour_pairs",
    "posture_disagreement",
    "mean_posture_miss",
    "posture_miss",
    "lessons_table_arguments",
]


def movements_per_example(summary: dict) -> float:
    """The lessons spent per example learned past the seed: a movement (movement modes), a query (the teacher,
    whose summary has no movements) or a critic's search (its movements)."""
    return summary.get("movements", summary["queries"]) / max(summary["labelled"] - 1, 1)


def yaw_disagreement(run_dir: str | Path, radius: float = 0.02) -> float:
    """The median difference, degrees, of the end yaw θ1 + θ2 + θ3 between examples of D within ``radius`` metres
    of each other: how far a redundant arm's lessons disagree on the posture of one position (0: one branch)."""
    import torch

    d = json.loads((Path(run_dir) / "training_set.json").read_text())
    p = torch.tensor(d["train_positions"], dtype=torch.float64)
    yaw = torch.tensor(d["train_angles"], dtype=torch.float64).sum(dim=1)
    near = torch.cdist(p, p) < radius
    near.fill_diagonal_(False)
    diff = (yaw[:, None] - yaw[None, :]).abs()[near]
    return float(diff.median()) * 180.0 / math.pi if diff.numel() else float("nan")


def averaging_miss(run_dir: str | Path, radius: float = 0.03) -> float:
    """The median distance, mm, from a reference target to where the mean posture of D's examples within
    ``radius`` metres of it puts the hand (targets with at least 3 such examples): what a net that averages
    its lessons' postures would reach."""
    import torch

    from ..run.model_io import load_model

    task = load_model(Path(run_dir)).build_task()
    d = json.loads((Path(run_dir) / "training_set.json").read_text())
    p = torch.tensor(d["train_positions"], dtype=torch.float64)
    angles = torch.tensor(d["train_angles"], dtype=torch.float64)
    targets = task.offgrid.positions.to(torch.float64)
    near = torch.cdist(targets, p) < radius
    enough = near.sum(dim=1) >= 3
    mean = (near[enough].to(torch.float64) @ angles) / near[enough].sum(dim=1, keepdim=True)
    return float((task.teacher.forward(mean) - targets[enough]).norm(dim=1).median()) * 1000.0


def neighbour_pairs(points, radius: float = 0.02, angle_deg: float = 5.0):
    """(P, 2) index pairs i < j of points (N, 3) or poses (N, 6: a position, metres, and a rotation vector about
    one nominal orientation, radians) within ``radius`` metres of each other and, for poses, whose orientations
    differ by at most ``angle_deg`` degrees: the examples that ask one pose of the arm."""
    import torch

    from ..tasks.pose import rotation_matrix
    from ..tasks.teacher import rotation_angle

    p = torch.as_tensor(points, dtype=torch.float64)
    near = torch.cdist(p[:, :3], p[:, :3]) < radius
    pairs = torch.nonzero(torch.triu(near, diagonal=1))
    if p.shape[1] >= 6 and pairs.numel():
        r = rotation_matrix(p[:, 3:6])
        angle = rotation_angle(r[pairs[:, 0]], r[pairs[:, 1]])
        pairs = pairs[angle <= math.radians(angle_deg)]
    return pairs


def _training_set(run_dir: str | Path):
    import torch

    d = json.loads((Path(run_dir) / "training_set.json").read_text())
    return (
        torch.tensor(d["train_positions"], dtype=torch.float64),
        torch.tensor(d["train_angles"], dtype=torch.float64),
    )


def posture_disagreement(run_dir: str | Path, radius: float = 0.02, angle_deg: float = 5.0) -> float:
    """The median joint-space distance, degrees (the norm of the angle differences), between examples of D that ask
    one pose (:func:`neighbour_pairs`: within ``radius`` metres and, on a pose task, ``angle_deg`` degrees): how far
    an arm's lessons disagree on its posture there. NaN where no two examples are that close."""
    points, angles = _training_set(run_dir)
    pairs = neighbour_pairs(points, radius, angle_deg)
    if not pairs.numel():
        return float("nan")
    return float((angles[pairs[:, 0]] - angles[pairs[:, 1]]).norm(dim=1).median()) * 180.0 / math.pi


def mean_posture_miss(run_dir: str | Path, radius: float = 0.02, angle_deg: float = 5.0) -> float:
    """:func:`posture_miss` of a finished run: its task's reference targets and its training set D."""
    from ..run.model_io import load_model

    points, angles = _training_set(run_dir)
    return posture_miss(load_model(Path(run_dir)).build_task(), points, angles, radius, angle_deg)


def posture_miss(task, points, angles, radius: float = 0.02, angle_deg: float = 5.0) -> float:
    """The median distance, mm, between where the mean posture of the examples (``points``, ``angles``) near a
    reference target of ``task`` puts the hand and the mean of their own hand positions (examples within ``radius``
    metres and, on a pose task, ``angle_deg`` degrees of the target; targets with at least 3): what a net that
    averaged those lessons' postures would miss by. Postures of one smooth branch average to a posture of it (a
    miss near 0, the curvature's); postures of different branches average to none (a miss of the order of the
    arm's links). NaN where no target has 3 such examples.

    Unlike :func:`averaging_miss`, the miss is measured from the neighbours' mean position, not from the target,
    so the neighbourhood's own spread does not count."""
    import torch

    from ..tasks.pose import PoseTeacher, rotation_matrix
    from ..tasks.teacher import rotation_angle

    points = torch.as_tensor(points, dtype=torch.float64)
    angles = torch.as_tensor(angles, dtype=torch.float64)
    targets = task.offgrid.positions.to(torch.float64)
    near = torch.cdist(targets[:, :3], points[:, :3]) < radius
    if points.shape[1] >= 6:
        t_idx, p_idx = torch.nonzero(near, as_tuple=True)
        keep = rotation_angle(rotation_matrix(targets[t_idx, 3:6]), rotation_matrix(points[p_idx, 3:6]))
        near = torch.zeros_like(near)
        near[t_idx[keep <= math.radians(angle_deg)], p_idx[keep <= math.radians(angle_deg)]] = True
    enough = near.sum(dim=1) >= 3
    if not bool(enough.any()):
        return float("nan")
    weights = near[enough].to(torch.float64)
    weights = weights / weights.sum(dim=1, keepdim=True)
    mean_angles, mean_positions = weights @ angles, weights @ points[:, :3]
    teacher = task.teacher
    if isinstance(teacher, PoseTeacher):
        reached = teacher.points_of(mean_angles)[:, :3]
    else:
        reached = teacher.forward(mean_angles)[:, :3]
    return float((reached - mean_positions).norm(dim=1).median()) * 1000.0


# name in a comparison file -> (header, a function of a finished run, format: selfteach.analysis.tables._fmt)
COLUMNS: dict[str, tuple[str, Callable, str]] = {
    "wasted_share": ("wasted", lambda r: r.summary["wasted_share"], "%"),
    "movements_per_example": ("movements per learned example", lambda r: movements_per_example(r.summary), "g"),
    "posture_disagreement": (
        "end-yaw disagreement within 20 mm (°)",
        lambda r: yaw_disagreement(r.path),
        "g",
    ),
    "averaging_miss": ("miss of the mean posture within 30 mm (mm)", lambda r: averaging_miss(r.path), "g"),
    # on a 6-D pose D is sparse (novelty spreads it: a self-taught D of 3,661 poses has no two within 50 mm and
    # 11°), so the pose's columns read wider neighbourhoods than the planar arm's
    "pose_posture_disagreement": (
        "joint-space disagreement within 50 mm, 10° (°)",
        lambda r: posture_disagreement(r.path, 0.05, 10.0),
        "g",
    ),
    "mean_posture_miss": (
        "miss of the mean posture within 80 mm, 15° (mm)",
        lambda r: mean_posture_miss(r.path, 0.08, 15.0),
        "g",
    ),
}


def lessons_table_arguments(argv: list[str] | None = None) -> list[str]:
    """selfteach-compare's arguments for scripts/lessons_table.py's (the alias the docs' commands name)."""
    p = argparse.ArgumentParser(description="the lessons tables, as comparisons of selfteach-compare")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--budgets", type=int, nargs="+", help="default: the comparison's (label_budgets)")
    p.add_argument("--out", type=Path, default=Path("outputs/lessons"))
    p.add_argument("--arm", choices=["rvm1", "planar3_free", "planar3"], default="rvm1")
    p.add_argument("--only", nargs="+", metavar="ROW", help="only these rows (the comparison's method names)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time")
    a = p.parse_args(argv)
    seeds = ",".join(str(s) for s in a.seeds) + ("," if len(a.seeds) == 1 else "")  # a list, not a count
    out = [f"task={a.arm}_lessons", "--seeds", seeds, "--jobs", str(a.jobs)]
    out += ["--sweep-dir", str(a.out), "--resume"]
    if a.budgets:
        out += ["--budgets", ",".join(str(b) for b in a.budgets)]
    if a.only:
        out += ["--methods", ",".join(a.only)]
    return out
