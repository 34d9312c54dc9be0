"""The tables of docs/REPRODUCTION.md §9 (learning without a teacher): reaching error and coverage at equal lessons.

Each method runs once per seed and budget M (a movement or a teacher query is one lesson), one run at a
time, and the table gives the mean over seeds of the off-grid position error (mm) and of the share of
reference targets reached within 5 mm, after the final fit on every lesson; beside them the share of
wasted lessons and the movements spent per example learned (a critic searches each goal's angles
by several movements; a goal it gives up is a wasted lesson).

Usage: python scripts/lessons_table.py --seeds 0 1 2 --budgets 51 101 251 501 --out /tmp/lessons
       python scripts/lessons_table.py --arm planar3_free --budgets 101 251 501 1001 --jobs 2 --out /tmp/free
       python scripts/lessons_table.py --arm planar3 --seeds 0 1 2 3 4 --budgets 101 251 501 --out /tmp/fixed
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

# rvm1_critic's goals bred as rvm1_movement's (the 5 farthest of a brood of 200), its Newton rounds only after stalls
BRED = [
    "exploration.goals=bred",
    "creation.brood=200",
    "creation.reachability.enabled=false",
    "exploration.newton=stalled",
]
METHODS = {  # row: the experiment and its overrides
    "movement (bred goals, own answers, no IK)": ["+experiment=rvm1_movement"],
    "the IK teacher, same creation and learner": ["+experiment=rvm1_movement", "lessons=teacher"],
    "the IK teacher, random box targets": ["+experiment=rvm1_random_box"],
    "goals at random in the box, no creation": ["+experiment=rvm1_random_goals"],
    "goal babbling's w_dir x w_eff, random goals": ["+experiment=rvm1_goal_babbling"],
    "goal babbling as published: paths from home, w_dir x w_eff": ["+experiment=rvm1_goal_babbling_paths"],
    "motor babbling": ["+experiment=rvm1_motor_babbling"],
    # rvm1_movement with goals at D's frontier (an RRT's step, 30 mm) and 0.15 rad, and with one of them changed
    "movement, frontier goals, 0.15 rad": ["+experiment=rvm1_movement_frontier"],
    "movement, frontier goals, 0.3 rad": ["+experiment=rvm1_movement_frontier", "exploration.noise=0.3"],
    "movement, frontier goals, 0.2 rad": ["+experiment=rvm1_movement_frontier", "exploration.noise=0.2"],
    "movement, frontier goals, 0.1 rad": ["+experiment=rvm1_movement_frontier", "exploration.noise=0.1"],
    "movement, frontier goals, 60 mm steps": ["+experiment=rvm1_movement_frontier", "exploration.frontier_step=0.06"],
    "movement, frontier goals, 120 mm steps": ["+experiment=rvm1_movement_frontier", "exploration.frontier_step=0.12"],
    "movement, frontier goals, 240 mm steps": ["+experiment=rvm1_movement_frontier_far"],
    "movement, frontier goals, 240 mm steps shrinking to 30 mm by 200 examples": [
        "+experiment=rvm1_movement_frontier_far",
        "exploration.frontier_shrink=200",
        "exploration.frontier_end=0.03",
    ],
    "movement, frontier goals, 240 mm steps shrinking to 30 mm by 400 examples": [
        "+experiment=rvm1_movement_frontier_far",
        "exploration.frontier_shrink=400",
        "exploration.frontier_end=0.03",
    ],
    "movement, frontier goals and noise shrinking as D grows (240 to 30 mm by 200 examples, 0.15 to 0.05 rad by 400)": [
        "+experiment=rvm1_movement_shrink"
    ],
    "movement, frontier goals, 240 mm steps, 0.15 rad shrinking to 0.05 by 400 examples": [
        "+experiment=rvm1_movement_frontier_far",
        "exploration.noise_end=0.05",
        "exploration.noise_shrink=400",
    ],
    "movement, frontier goals, 240 mm steps shrinking to 30 mm by 200 examples, 0.15 rad to 0.05 by 400": [
        "+experiment=rvm1_movement_frontier_far",
        "exploration.frontier_end=0.03",
        "exploration.frontier_shrink=200",
        "exploration.noise_end=0.05",
        "exploration.noise_shrink=400",
    ],
    "movement, frontier goals, 240 mm steps, 0.1 rad": [
        "+experiment=rvm1_movement_frontier_far",
        "exploration.noise=0.1",
    ],
    "movement, frontier goals, 240 mm steps, 5 a round": [
        "+experiment=rvm1_movement_frontier_far",
        "creation.offspring=5",
    ],
    "movement, frontier goals, 240 mm steps, 20 a round as drawn": [
        "+experiment=rvm1_movement_frontier_far",
        "creation.brood=0",
    ],
    "movement, frontier goals, 120 mm steps, 5 a round": [
        "+experiment=rvm1_movement_frontier",
        "creation.offspring=5",
        "exploration.frontier_step=0.12",
    ],
    "movement, frontier goals, 0.3 rad, 20 a round as drawn": [
        "+experiment=rvm1_movement_frontier",
        "creation.brood=0",
        "exploration.noise=0.3",
    ],
    "critic (told only the distance, frontier goals, directed search, 2 mm)": ["+experiment=rvm1_critic"],
    "critic, also the trials' hands located by trilateration (2 mm bound)": [
        "+experiment=rvm1_critic",
        "exploration.estimates=checked",
    ],
    "critic, bred goals": ["+experiment=rvm1_critic", *BRED],
    "critic, bred goals, 1 mm": ["+experiment=rvm1_critic", "exploration.tolerance=1e-3", *BRED],
    "critic, bred goals, the genetic search in joint space (1 mm, 200 trials)": [
        "+experiment=rvm1_critic",
        "exploration.search=genetic",
        "exploration.trials=200",
        "exploration.tolerance=1e-3",
        "exploration.give_up=retry",
        *BRED,
    ],
}
FREE = {  # the redundant planar arm (task=planar3_free): three joints for (x, y), the end yaw free
    "movement (bred goals, own answers, no IK)": ["+experiment=planar3_free_movement"],
    "the IK teacher, random box targets": ["+experiment=planar3_free_random_box"],
    "movement, frontier goals whose step shrinks as D grows (430 to 30 mm by 400 examples)": [
        "+experiment=planar3_free_movement_shrink"
    ],
    "movement, frontier goals, 430 mm steps (the box's half-diagonal)": [
        "+experiment=planar3_free_movement",
        "exploration.goals=frontier",
        "exploration.frontier_step=0.43",
    ],
    "movement, frontier goals, 430 mm steps shrinking to 30 mm by 400 examples": [
        "+experiment=planar3_free_movement",
        "exploration.frontier_shrink=400",
        "exploration.goals=frontier",
        "exploration.frontier_step=0.43",
        "exploration.frontier_end=0.03",
    ],
    "movement, frontier goals, 430 mm steps shrinking to 30 mm and 0.1 rad to 0.03 by 400 examples": [
        "+experiment=planar3_free_movement",
        "exploration.frontier_step=0.43",
        "exploration.goals=frontier",
        "exploration.noise_end=0.03",
        "exploration.frontier_shrink=400",
        "exploration.frontier_end=0.03",
        "exploration.noise_shrink=400",
    ],
    "movement, 0.1 rad shrinking to 0.03 by 400 examples": [
        "+experiment=planar3_free_movement",
        "exploration.noise_end=0.03",
        "exploration.noise_shrink=400",
    ],
    "goals at random in the box, no creation": ["+experiment=planar3_free_random_goals"],
    "goal babbling's w_dir x w_eff, random goals": ["+experiment=planar3_free_goal_babbling"],
    "motor babbling": ["+experiment=planar3_free_motor_babbling"],
}
FIXED = {  # the planar arm with its end yaw fixed (task=planar3): one posture per position, planar3_free's learner
    "movement (bred goals, own answers, no IK)": ["+experiment=planar3_movement"],
    "the IK teacher, random box targets": ["+experiment=planar3_movement_random_box"],
    "goals at random in the box, no creation": ["+experiment=planar3_random_goals"],
    "goal babbling's w_dir x w_eff, random goals": ["+experiment=planar3_goal_babbling"],
    "motor babbling": ["+experiment=planar3_motor_babbling"],
}
ARMS = {"rvm1": METHODS, "planar3_free": FREE, "planar3": FIXED}
COMMON = ["stopping.target_g=1.1", "stopping.max_seconds=900", "stopping.final_fit=true", "stopping.max_queries=100000"]
QUIET = ["logging.figures=false", "logging.tensorboard=false", "logging.checkpoint=false", "logging.console=false"]


def row_name(args: list[str]) -> str:
    """A row's name and folder: its experiment, then its override's value (rvm1_movement_teacher)."""
    return args[0].split("=")[1] + ("_" + args[1].split("=")[1] if len(args) > 1 else "")


def run(args: list[str], out: Path) -> dict:
    if not (out / "summary.json").is_file():
        cmd = [
            sys.executable,
            "-m",
            "selfteach",
            *args,
            *COMMON,
            *QUIET,
            "logging.coverage_mm=5",
            f"hydra.run.dir={out}",
        ]
        subprocess.run(cmd, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--budgets", type=int, nargs="+", default=[51, 101, 251, 501])
    parser.add_argument("--out", type=Path, default=Path("outputs/lessons"))
    parser.add_argument(
        "--arm",
        choices=sorted(ARMS),
        default="rvm1",
        help="whose rows: the RV-M1's, the planar arm's with its end yaw fixed, or the redundant arm's",
    )
    parser.add_argument(
        "--only", nargs="+", metavar="ROW", help="only these rows: the experiment, then the value of its override"
    )
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time (each is one process)")
    a = parser.parse_args()
    every = ARMS[a.arm]
    names = [row_name(args) for args in every.values()]
    assert len(set(names)) == len(names), f"two rows share a name (and a folder): {names}"
    methods = {n: args for n, args in every.items() if not a.only or row_name(args) in a.only}
    if not methods:
        parser.error(f"--only names none of the rows: {sorted(row_name(v) for v in every.values())}")
    rows = {name: {m: [] for m in a.budgets} for name in methods}
    cells = []
    for m in sorted(a.budgets, reverse=True):  # the largest budget first: the slowest runs
        for seed in a.seeds:
            for name, args in methods.items():
                out = a.out / row_name(args) / f"m{m}_s{seed}"
                cells.append((name, m, [*args, f"seed={seed}", f"stopping.max_movements={m}"], out))
    with ThreadPoolExecutor(max(1, a.jobs)) as pool:
        summaries = list(pool.map(lambda c: run(c[2], c[3]), cells))
    yaws = {name: [] for name in methods}
    for (name, m, _, out), s in zip(cells, summaries):
        # a lesson past the seed: one movement (movement modes), one query (the teacher: no movements in its summary),
        # or one critic's search (its movements)
        learned = max(s["labelled"] - 1, 1)
        spent = s.get("movements", s["queries"])
        rows[name][m].append(
            (s["offgrid_position_error_mm"], s["offgrid_coverage"], s["wasted_share"], spent / learned)
        )
        if m == max(a.budgets) and a.arm == "planar3_free":
            yaws[name].append((yaw_disagreement(out), averaging_miss(out)))
    print(f"mm (mean ± sd) / share of targets within 5 mm, seeds {a.seeds}\n")
    last = max(a.budgets)
    head = f" | wasted at {last} | movements per learned example at {last} |"
    print("| lessons from | " + " | ".join(f"M = {m}" for m in a.budgets) + head)
    print("|---|" + "---:|" * (len(a.budgets) + 2))
    for name, cells in rows.items():
        wasted = sum(r[2] for r in cells[last]) / len(cells[last])
        per = sum(r[3] for r in cells[last]) / len(cells[last])
        print(f"| {name} | " + " | ".join(cell(c) for c in cells.values()) + f" | {wasted:.0%} | {per:.1f} |")
    if a.arm == "planar3_free":
        print(
            f"\nat M = {last}, per seed: the median end-yaw disagreement (degrees) of D's examples within 20 mm of each"
            " other / the median miss (mm) of the mean posture of D's examples within 30 mm of a reference target:"
        )
        for name, values in yaws.items():
            print(f"  {name}: " + ", ".join(f"{y:.1f}° / {mm:.1f} mm" for y, mm in values))


def yaw_disagreement(run_dir: Path, radius: float = 0.02) -> float:
    """The median difference, degrees, of the end yaw θ1 + θ2 + θ3 between examples of D within ``radius`` metres
    of each other: how far a redundant arm's lessons disagree on the posture of one position (0: one branch)."""
    import torch

    d = json.loads((run_dir / "training_set.json").read_text())
    p = torch.tensor(d["train_positions"], dtype=torch.float64)
    yaw = torch.tensor(d["train_angles"], dtype=torch.float64).sum(dim=1)
    near = torch.cdist(p, p) < radius
    near.fill_diagonal_(False)
    diff = (yaw[:, None] - yaw[None, :]).abs()[near]
    return float(diff.median()) * 180.0 / math.pi if diff.numel() else float("nan")


def averaging_miss(run_dir: Path, radius: float = 0.03) -> float:
    """The median distance, mm, from a reference target to where the mean posture of D's examples within
    ``radius`` metres of it puts the hand (targets with at least 3 such examples): what a net that averages
    its lessons' postures would reach."""
    import torch

    from selfteach.run.model_io import load_model

    task = load_model(run_dir).build_task()
    d = json.loads((run_dir / "training_set.json").read_text())
    p = torch.tensor(d["train_positions"], dtype=torch.float64)
    angles = torch.tensor(d["train_angles"], dtype=torch.float64)
    targets = task.offgrid.positions.to(torch.float64)
    near = torch.cdist(targets, p) < radius
    enough = near.sum(dim=1) >= 3
    mean = (near[enough].to(torch.float64) @ angles) / near[enough].sum(dim=1, keepdim=True)
    return float((task.teacher.forward(mean) - targets[enough]).norm(dim=1).median()) * 1000.0


def cell(runs: list[tuple[float, float, float]]) -> str:
    mm = [r[0] for r in runs]
    mean = sum(mm) / len(mm)
    sd = (sum((v - mean) ** 2 for v in mm) / max(len(mm) - 1, 1)) ** 0.5
    return f"{mean:.1f} ± {sd:.1f} / {sum(r[1] for r in runs) / len(runs):.2f}"


if __name__ == "__main__":
    main()
