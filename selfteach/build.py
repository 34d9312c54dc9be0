"""From typed settings to the objects of a run: the one place where settings become objects."""

from __future__ import annotations

from typing import Any

import torch

from .config.settings import CONVERGED_OPTIMIZERS, ExperimentSettings
from .learner import SelfTeacher
from .loop.budget import Budget
from .loop.records import Coverage, Recorder
from .nets.adaptation import make_adaptation
from .nets.development import Development
from .nets.ensemble import GrowingEnsemble
from .nets.network import GrowingMLP
from .nets.scaling import Scaling
from .search.committee import Committee
from .search.creation import Creation
from .search.lessons import LessonSource, make_lessons
from .search.reachability import Reachability
from .search.selection import Selection
from .search.sources import BoxSamples, Breeding, CandidateSource, GridPool, Passive
from .tasks.capabilities import Categorized, Covering
from .tasks.task import GridTask, build_task_of

__all__ = ["seed_everything", "build_task", "build_learner", "candidate_source", "DTYPES", "network_dtype"]


def seed_everything(seed: int, threads: int | None = 1) -> torch.Generator:
    """Seed torch's global RNG and set intra-op threads; returns the run's own generator."""
    torch.manual_seed(seed)
    if threads:
        torch.set_num_threads(int(threads))
    return torch.Generator().manual_seed(seed)


# The seed of an ensemble's members 1..K-1 (and of its bootstrap counts) is this plus the run's seed.
MEMBER_SEED = 7_919_000

DTYPES = {"float32": torch.float32, "float64": torch.float64}


def network_dtype(settings: ExperimentSettings) -> torch.dtype:
    """``network.dtype``; ``auto`` is float64 for lbfgs and lm (L-BFGS's line search stalls in float32), else float32."""
    name = settings.network.dtype
    if name == "auto":
        name = "float64" if settings.adaptation.optimizer in CONVERGED_OPTIMIZERS else "float32"
    return DTYPES[name]


def build_task(settings: ExperimentSettings) -> GridTask:
    """The task of ``settings.task`` (its ``kind``: the arm, the spirals or a class of your own)."""
    return build_task_of(settings.task, dtype=network_dtype(settings))


def build_learner(
    settings: ExperimentSettings, task: GridTask | None = None, generator: torch.Generator | None = None
) -> SelfTeacher:
    """The learner of ``settings`` (validated: ``selfteach.run.validation``), on ``task`` (built if not given),
    drawing from ``generator``."""
    if generator is None:
        generator = seed_everything(settings.seed, settings.threads)
    task = task or build_task(settings)
    n = settings.network
    # what the net reads and emits (METHOD.md §9): the input code or its coordinates, scaled; targets standardised
    scaling = Scaling.of_code(task.input_code, n.inputs, n.input_scaling, n.target_scaling)
    net_args: dict[str, Any] = dict(
        hidden=list(n.hidden),
        max_hidden=n.max_hidden,
        init_scale=n.init_scale,
        new_unit_scale=n.new_unit_scale,
        function_preserving=n.function_preserving,
        generator=generator,
        dtype=network_dtype(settings),
        output_activation=n.output_activation,
    )
    sizes = (scaling.num_features(task.num_inputs), task.num_outputs)
    # K = 1 is the single net; K > 1 draws the members one after the other (METHOD.md §11)
    network: GrowingMLP | GrowingEnsemble
    if n.members == 1:
        network = GrowingMLP(*sizes, **net_args)
    else:  # members 1..K-1 draw from their own stream: the run's stream (and every random pick) is K = 1's
        members = torch.Generator().manual_seed(MEMBER_SEED + settings.seed)
        network = GrowingEnsemble.build(n.members, *sizes, member_generator=members, **net_args)
    # Bootstrap counts are a function of the seed and the example's place in D (nets/ensemble.py)
    bootstrap_seed = MEMBER_SEED + settings.seed if n.bootstrap else None
    adaptation = make_adaptation(settings.adaptation, generator)
    development = Development(settings.development)
    selection = Selection(settings.selection)
    c, e = settings.creation, settings.exploration
    lessons = make_lessons(settings.lessons, task, e)
    creation = Creation(
        task,
        c,
        categories=task.categories if isinstance(task, Categorized) else None,
        committee=Committee(c.committee) if c.committee.size else None,
        reachability=Reachability(c.reachability) if c.reachability.enabled else None,
        lessons=lessons,
        goals=e.goal_settings(),
    )
    coverage = None
    if settings.logging.coverage_mm is not None:
        if not isinstance(task, Covering):  # validation refuses it by name first
            raise TypeError(f"logging.coverage_mm: the task {type(task).__name__} does not measure coverage")
        coverage = Coverage(task, settings.logging.coverage_mm)
    recorder = Recorder(
        task,
        settings.method,
        moves=lessons.moves,
        lessons=settings.lessons,
        scheduled=adaptation.full_fit_every is not None,
        coverage=coverage,
        committee=creation.committee is not None,
    )
    return SelfTeacher(
        task,
        network,
        adaptation,
        development,
        selection,
        candidate_source(settings, task, creation, lessons, selection),
        lessons,
        Budget(settings.stopping, moves=lessons.moves),
        generator,
        recorder,
        creation=creation,
        seed_examples=settings.seed_examples,
        eval_every=settings.logging.eval_every,
        scaling=scaling,
        bootstrap_seed=bootstrap_seed,
    )


def candidate_source(
    settings: ExperimentSettings, task: GridTask, creation: Creation, lessons: LessonSource, selection: Selection
) -> CandidateSource:
    """The candidate source of ``settings``: passive training, the genetic creation, the grid's pool or the box's samples."""
    c = settings.creation
    if settings.method == "passive":
        return Passive(task)
    if c.source == "genetic":
        return Breeding(task, creation, lessons, every_step=c.schedule == "every_step")
    if task.gridded:
        return GridPool(task, lessons, c.pool, needs_labels=selection.needs_labels)
    return BoxSamples(task, lessons, c.pool, c.pool_samples, creation.random_positions)
