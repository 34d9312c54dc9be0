"""What several test files share: the repository's root, the tiny run of a few seconds on a 5 x 5 x 5 grid,
a toy set for a net alone, readers of a run directory that leave out the wall-clock fields, and the fuzzing
rule (a fuzzed input gives a valid result or a clear error).

Importable from every test folder (pyproject.toml's ``pythonpath``); not itself a test module.
"""

import copy
import functools
import json
import os
from pathlib import Path

import pytest
import torch
from hypothesis import HealthCheck, settings

from selfteach.cli import compose_settings
from selfteach.config.settings import CodeSettings, ExperimentSettings
from selfteach.learner import WALL_CLOCK_KEYS
from selfteach.tasks.capabilities import Covering, Searchable
from selfteach.tasks.task import ArmTask, IKTask

ROOT = Path(__file__).resolve().parents[1]

# The converged learner on the tiny run: L-BFGS, linear outputs, growth one stage a step (pass as **LBFGS).
LBFGS = dict(
    adaptation__optimizer="lbfgs",
    adaptation__stop_at_precision=False,
    adaptation__precision=0.02,
    network__output_activation="identity",
    development__max_stages_per_step=1,
)
# The tiny run as overrides of a composed config: its task (the peers' and the GP's), and two steps of a
# method on it without the files a comparison does not read.
TINY_TASK = ["task.input_code.units=4", "task.offgrid_targets=20"]
TINY_OVERRIDES = [
    *TINY_TASK,
    "adaptation.max_iterations=100",
    "stopping.max_steps=2",
    "logging.console=false",
    "logging.checkpoint=false",
    "logging.figures=false",
    "logging.tensorboard=false",
]
# What the shared learner reads and emits (METHOD.md §9): the decoded position centred, z-scored targets.
SCALED = dict(network__inputs="coordinates", network__input_scaling="centred", network__target_scaling="standard")


def tiny(steps: int = 6, **changes) -> ExperimentSettings:
    """A run of a few seconds: thermometer 4 units per coordinate (125 grid points), 100 epochs a step.

    ``changes`` set nested fields by ``section__name`` (``adaptation__optimizer="lbfgs"``).
    """
    s = ExperimentSettings()
    s.task.input_code = CodeSettings("thermometer", 4)
    s.task.offgrid_targets = 20
    s.adaptation.max_iterations = 100
    s.stopping.max_steps = steps
    s.stopping.max_seconds = 600.0
    s.logging.console = False
    s.logging.tensorboard = False
    s.logging.figures = False
    for key, value in changes.items():
        obj = s
        *parents, last = key.split("__")
        for p in parents:
            obj = getattr(obj, p)
        setattr(obj, last, value)
    return s


def composed(*overrides: str) -> ExperimentSettings:
    """``compose_settings(overrides)``, composed once per test process: Hydra takes a good part of a second a
    composition, and the suite asks for the same experiments many times. A copy each call: callers may change it."""
    return copy.deepcopy(_composed(overrides))


@functools.cache
def _composed(overrides: tuple[str, ...]) -> ExperimentSettings:
    return compose_settings(list(overrides))


def toy(n: int = 8, inputs: int = 6, seed: int = 0, dtype: torch.dtype = torch.float64):
    """A small learnable set for a net alone: ``n`` random bit rows and four targets made of them."""
    g = torch.Generator().manual_seed(seed)
    x = (torch.rand(n, inputs, generator=g) > 0.5).to(dtype)
    y = torch.stack([x[:, 0], 1 - x[:, 1], x[:, 2] * x[:, 3], (x[:, 4] + x[:, 5]) / 2], dim=1)
    return x, y


def slow_except(values, *fast):
    """``parametrize`` values, each marked slow but those in ``fast``: make test-fast runs a few cases of a
    long table, make test all of them."""
    return [
        v if v in fast else pytest.param(*(v if isinstance(v, tuple) else (v,)), marks=pytest.mark.slow) for v in values
    ]


# ------------------------------------------------------------------------- a run's files
def records(run_dir: Path) -> list[dict]:
    """metrics.jsonl's records without their wall-clock fields (time/wall, the phase timers: never equal twice)."""
    lines = (Path(run_dir) / "metrics.jsonl").read_text().splitlines()
    return [{k: v for k, v in json.loads(line).items() if k not in WALL_CLOCK_KEYS} for line in lines]


def without_wall(summary: dict) -> dict:
    """A summary or a step's record without its wall-clock fields."""
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK_KEYS}


def weights(run_dir: Path) -> dict:
    """The state dict of the network in a run's model.pt."""
    return torch.load(Path(run_dir) / "model.pt", weights_only=True)["network"]["state_dict"]


def same_weights(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


# ------------------------------------------------------------------------------- fuzzing
# SELFTEACH_FUZZ_EXAMPLES=2000 for a deeper search than the suite's quick one.
EXAMPLES = int(os.environ.get("SELFTEACH_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def clear_error(err: BaseException) -> None:
    """A fuzzed input may fail, but only with a ValueError that says something."""
    assert isinstance(err, ValueError), f"{type(err).__name__}: {err}"
    assert len(str(err)) > 10, repr(err)


def attempt(fn, *args, **kwargs):
    """``(result, None)``, or ``(None, error)`` for an error that :func:`clear_error` accepts."""
    try:
        return fn(*args, **kwargs), None
    except Exception as err:  # noqa: BLE001 - the property is about which exceptions occur
        clear_error(err)
        return None, err


class NoJacobianArm(ArmTask, Searchable, Covering):
    """An arm task that moves but whose type offers no Jacobian (not ``Differentiable``): IKTask's movements
    without its ``coordinate_jacobian``, for the refusal of ``exploration.posture=home`` (task.kind
    ``helpers:NoJacobianArm``)."""

    move = IKTask.move
    complete = IKTask.complete
    reach = IKTask.reach
    reach_errors_mm = IKTask.reach_errors_mm
    metrics = IKTask.metrics


def run_without_ik(settings, monkeypatch):
    """The task of ``settings`` and its learner after a run in which the arm's IK solver is forbidden (a call fails
    the test): movements learn by forward kinematics alone."""
    from selfteach.build import build_learner, build_task

    task = build_task(settings)

    def refuse(*args, **kwargs):
        raise AssertionError("the IK solver was asked")

    monkeypatch.setattr(task.teacher.arm, "solve_poses", refuse)
    learner = build_learner(settings, task)
    learner.run()
    return task, learner
