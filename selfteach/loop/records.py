"""A run's records and summaries (the run machinery, ``selfteach.run``, writes them to files): what each selection step measured (metrics.jsonl, TensorBoard) and the
run's summary (summary.json). The loop (``selfteach.learner``) hands them its state; nothing here changes it."""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Protocol

import torch

from ..nets.adaptation import AdaptationResult
from ..search.counts import CreationCounts
from ..tasks.capabilities import Covering
from ..tasks.examples import Examples
from ..tasks.interface import Task
from ..tasks.metrics import evaluate, metric_names

__all__ = ["PHASES", "WALL_CLOCK_KEYS", "PhaseTimers", "Coverage", "Recorder", "Loop", "run_summary", "evaluated"]

# Where a run's wall time goes: seconds per phase, kept by the learner (``SelfTeacher.timers``, a PhaseTimers)
# and recorded as ``time/<phase>`` in every step's record and ``time_<phase>`` in the summary. creation
# holds the teacher's labelling and selection too; logging is the step callback (metrics, TensorBoard,
# checkpoints). Together they cover the step loop, so their sum is the run's wall time.
PHASES = ("adaptation", "evaluation", "creation", "logging")
# Keys of records and summaries that hold wall-clock seconds: never equal between two runs.
WALL_CLOCK_KEYS = ("time/wall", "wall_time", *(f"time/{p}" for p in PHASES), *(f"time_{p}" for p in PHASES))
_EVALUATED = ("grid/", "offgrid/")


class PhaseTimers:
    """Seconds per phase of a run (``PHASES``), this session and earlier ones; ``with timers.phase(p):`` counts a block."""

    def __init__(self, seconds: dict[str, float] | None = None) -> None:
        self.seconds = {p: 0.0 for p in PHASES}
        self.seconds.update(seconds or {})

    @contextmanager
    def phase(self, name: str) -> Iterator[None]:
        start = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[name] += time.perf_counter() - start

    def record(self) -> dict[str, float]:
        """The cumulative seconds per phase as a record's ``time/<phase>`` keys."""
        return {f"time/{p}": self.seconds[p] for p in PHASES}


class Coverage:
    """``logging.coverage_mm``: the share of reference targets a model puts the hand within ``mm`` of."""

    def __init__(self, task: Covering, mm: float) -> None:
        self.task, self.mm = task, float(mm)

    def share(self, model, examples: Examples) -> float:
        with torch.no_grad():
            errors = self.task.reach_errors_mm(model(examples.inputs), examples)
        return float((errors <= self.mm).to(torch.float64).mean())


def run_summary(
    task: Task,
    last: dict,
    *,
    stop_reason: str | None,
    method: str,
    steps: int,
    hidden_sizes: list[int],
    train_size: int,
    queries: int,
    labelled: int,
    weight_updates: float,
    epochs: int,
    wall_time: float,
    candidates: int = 0,
    unreachable: int = 0,
    invalid: int = 0,
    duplicates: int = 0,
    skipped: int = 0,
    timers: dict[str, float] | None = None,
    message: str | None = None,
) -> dict:
    """A run's summary (summary.json): its counts and every metric of ``task`` at ``last``, the last evaluated
    step's record; the same keys for the learner (:meth:`Recorder.summary`) and for anything else that
    writes a run the comparison reads (the peers). A phase missing from ``timers`` is NaN."""
    timers = timers or {}
    return {
        "stop_reason": stop_reason,
        "method": method,
        "steps": steps,
        "hidden": sum(hidden_sizes),
        "hidden_sizes": list(hidden_sizes),
        "train_size": train_size,
        "candidates": candidates,
        "queries": queries,
        "labelled": labelled,
        "unreachable": unreachable,
        "invalid": invalid,
        "duplicates": duplicates,
        "skipped": skipped,
        "wasted_share": unreachable / max(queries, 1),
        "weight_updates": weight_updates,
        "epochs": epochs,
        "grid_points": task.space.num_points,
        "grid_reachable": task.space.num_reachable,
        **{
            f"{where}_{k}": last.get(f"{where}/{k}", math.nan)
            for where in ("grid", "offgrid")
            for k in metric_names(task)
            if k != "error"
        },
        "evaluated_step": last.get("step"),
        "wall_time": wall_time,
        **{f"time_{p}": timers.get(p, math.nan) for p in PHASES},
        "message": message,
    }


class Loop(Protocol):
    """What a record and a summary read of the loop (``selfteach.learner.SelfTeacher``)."""

    @property
    def step(self) -> int: ...

    @property
    def epochs(self) -> int: ...

    @property
    def weight_updates(self) -> float: ...

    @property
    def history(self) -> list[dict]: ...

    @property
    def stop_reason(self) -> str | None: ...

    @property
    def message(self) -> str | None: ...

    @property
    def timers(self) -> PhaseTimers: ...

    @property
    def model(self) -> Any: ...

    @property
    def network(self) -> Any: ...

    @property
    def scaling(self) -> Any: ...

    @property
    def budget(self) -> Any: ...

    @property
    def training_set(self) -> Examples: ...

    @property
    def candidates(self) -> Examples: ...

    @property
    def counts(self) -> CreationCounts: ...

    @property
    def wall_time(self) -> float: ...


def evaluated(record: dict) -> bool:
    """Whether a step's record holds its net's metrics (logging.eval_every skips some steps)."""
    return not math.isnan(record["grid/G"])


class Recorder:
    """Writes a step's record and the run's summary from the loop's state.

    What a record holds beyond the common keys follows the run's parts: movement counts where lessons are
    movements (``moves``), ``train/full_fit`` with a full-fit schedule, coverage with a :class:`Coverage`,
    the committee's rank correlation with a committee, the members' spread with an ensemble."""

    def __init__(
        self,
        task: Task,
        method: str,
        *,
        moves: bool = False,
        lessons: str = "teacher",
        scheduled: bool = False,
        coverage: Coverage | None = None,
        committee: bool = False,
    ) -> None:
        self.task, self.method, self.moves, self.lessons = task, method, moves, lessons
        self.scheduled, self.coverage, self.committee = scheduled, coverage, committee

    def evaluate(self, record: dict, model) -> None:
        """The grid and off-grid metrics of ``model`` (the net as the loop sees it) into ``record``."""
        task = self.task
        for prefix, examples in (("grid/", task.space.examples), ("offgrid/", task.offgrid)):
            for k, v in evaluate(model, examples, task).items():
                record[prefix + k] = v
        if self.coverage is not None:
            record["offgrid/coverage"] = self.coverage.share(model, task.offgrid)
        if model.members > 1:  # how far the members are apart off the grid: the ensemble's own doubt
            with torch.no_grad():
                members = model.member_outputs(task.offgrid.inputs)
                record["offgrid/member_spread"] = float(members.var(dim=0, unbiased=False).mean().sqrt())

    def record(self, loop: Loop, result: AdaptationResult, *, full: bool, evaluate: bool) -> dict:
        """The loop's record of its current step after its adaptation ``result``; evaluated (``evaluate``) or NaN."""
        train, counts, model, network = loop.training_set, loop.counts, loop.model, loop.network
        error, worst = result.error, result.max_unit_error
        if not loop.scaling.identity:  # adaptation saw the net's units: the errors in coded units
            with torch.no_grad():
                diff = train.targets - model(train.inputs)
            error, worst = float((diff**2).sum()), float(diff.abs().max())
        record = {
            "step": loop.step,
            "train/size": len(train),
            "train/error": error,
            "train/max_unit_error": worst,
            "train/reached_precision": float(result.reached),
            "train/epochs": result.epochs,
            "train/converged": float(result.converged),
            "net/hidden": sum(network.hidden_sizes),
            "net/weights": network.num_weights,
            "net/weight_updates": loop.weight_updates,
            "net/grown": len(result.grown),
            "search/candidates": len(loop.candidates),
            "search/queries": counts.queries,
            "search/labelled": counts.labelled,
            "search/unreachable": counts.unreachable,
            "search/invalid": counts.invalid,
            "search/duplicates": counts.duplicates,
            "search/bred": counts.bred,
            "search/skipped": counts.skipped,
            "search/budget_limited": counts.limited,  # creation rounds a budget cut short, so far
            # queries the teacher could not answer, of all queries so far (the seed examples included)
            "search/wasted_share": counts.unreachable / max(counts.queries, 1),
        }
        if self.moves:  # lessons so far (the seed movements included) and the wasted ones
            record["search/movements"] = loop.budget.movements(counts)
        if self.scheduled:  # 1: a full fit, whose phase may spend max_iterations and grow
            record["train/full_fit"] = float(full)
        if self.coverage is not None:
            record["offgrid/coverage"] = math.nan
        if self.committee:  # set by the creation phase; NaN on steps without one
            record["search/criticality_rank_corr"] = math.nan
        if model.members > 1:  # an ensemble (METHOD.md §11): K, and the members' spread on evaluated steps
            record["net/members"] = model.members
            record["offgrid/member_spread"] = math.nan
        # Skipped steps (logging.eval_every) hold NaN: G then never meets target_g.
        for prefix in _EVALUATED:
            for k in metric_names(self.task):
                record[prefix + k] = math.nan
        if evaluate:
            self.evaluate(record, model)
        record["time/wall"] = loop.wall_time
        return record

    def close_step(self, record: dict, *, budget_left: int, movements: int, rank_corr: float, stopped: bool) -> None:
        """What the second half of a step (creation, selection) adds to its record."""
        record["search/budget_left"] = budget_left
        if self.moves:  # what the step's creation spent too, as budget_left says
            record["search/movements"] = movements
        if self.committee:
            record["search/criticality_rank_corr"] = math.nan if stopped else rank_corr

    def summary(self, loop: Loop) -> dict:
        """The run's summary: its counts, and the metrics of its last evaluated record."""
        # The last evaluated step (the step a run stops on is evaluated, but a roll-back may land on a skipped one).
        last: dict = next((r for r in reversed(loop.history) if evaluated(r)), {})
        c = loop.counts
        summary = run_summary(
            self.task,
            last,
            method=self.method,
            stop_reason=loop.stop_reason,
            steps=loop.step,
            hidden_sizes=loop.network.hidden_sizes,
            train_size=len(loop.training_set),
            candidates=len(loop.candidates),
            queries=c.queries,
            labelled=c.labelled,
            unreachable=c.unreachable,
            invalid=c.invalid,
            duplicates=c.duplicates,
            skipped=c.skipped,
            weight_updates=loop.weight_updates,
            epochs=loop.epochs,
            wall_time=loop.wall_time,
            timers=loop.timers.seconds,
            message=loop.message,
        )
        if self.moves:
            summary["lessons"] = self.lessons
            summary["movements"] = loop.budget.movements(c)
        if self.coverage is not None:
            summary["offgrid_coverage"] = last.get("offgrid/coverage", math.nan)
        return summary
