"""The self-teaching loop: adaptation, development, selection and creation around D and w (METHOD.md §2)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict

import torch

from .config.errors import ConfigError
from .config.settings import METHODS, POOLS, SOURCES, StoppingSettings
from .nets.adaptation import Adaptation, AdaptationResult, NonFiniteLossError
from .nets.development import Development
from .nets.ensemble import GrowingEnsemble, bootstrap_weights, network_from_state
from .nets.network import GrowingMLP
from .nets.scaling import ScaledNetwork, Scaling
from .search.creation import Creation, CreationCounts
from .search.estimate import committee_estimate
from .search.selection import Selection, criticality
from .tasks.metrics import evaluate, metric_names, spearman
from .tasks.task import Examples, GridTask

__all__ = [
    "SelfTeacher",
    "Budget",
    "PhaseTimers",
    "run_summary",
    "METHODS",
    "SOURCES",
    "POOLS",
    "FINAL_FIT_AFTER",
    "STOP_REASONS",
    "BUDGETS",
    "PHASES",
    "WALL_CLOCK_KEYS",
]

STOP_REASONS = (
    "target_g",
    "max_queries",
    "max_labels",
    "max_steps",
    "max_seconds",
    "max_movements",
    "converged",
    "exhausted",
    "interrupted",
    "non_finite",
)
# The stopping rules of StoppingSettings: a run they stopped may be resumed with a larger budget.
BUDGETS = ("target_g", "max_queries", "max_labels", "max_steps", "max_seconds", "max_movements")
# The budgets after which stopping.final_fit trains once more on every labelled example (target_g met
# needs no more training).
FINAL_FIT_AFTER = ("max_queries", "max_labels", "max_steps", "max_seconds", "max_movements")
# Where a run's wall time goes: seconds per phase, kept by the learner (``SelfTeacher.timers``, a PhaseTimers)
# and recorded as ``time/<phase>`` in every step's record and ``time_<phase>`` in the summary. creation
# holds the teacher's labelling and selection too; logging is the step callback (metrics, TensorBoard,
# checkpoints). Together they cover the step loop, so their sum is the run's wall time.
PHASES = ("adaptation", "evaluation", "creation", "logging")
# Keys of records and summaries that hold wall-clock seconds: never equal between two runs.
WALL_CLOCK_KEYS = ("time/wall", "wall_time", *(f"time/{p}" for p in PHASES), *(f"time_{p}" for p in PHASES))
_EVALUATED = ("grid/", "offgrid/")


def run_summary(
    task: GridTask,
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
    step's record; the same keys for the learner (:meth:`SelfTeacher.summary`) and for anything else that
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


class Budget:
    """What a run may still spend and which stopping rule ends it: the rules of StoppingSettings (METHOD.md §2).

    The query and label budgets are hard (METHOD.md §10): creation asks, and a pool picks, at most
    :meth:`left` queries, so neither is ever exceeded. The counts are the learner's (``CreationCounts``).
    """

    def __init__(self, stopping: StoppingSettings, lessons: str = "teacher") -> None:
        self.stopping = stopping
        self.lessons = lessons

    def movements(self, counts: CreationCounts) -> int:
        """Lessons so far: the arm's movements, or (lessons=teacher) the teacher's queries, each one."""
        return counts.queries if self.lessons == "teacher" else counts.movements

    def left(self, counts: CreationCounts) -> int:
        """Lessons the budgets still allow: the fewest of the queries, the labels and the movements left."""
        s = self.stopping
        return max(
            0,
            min(
                s.max_queries - counts.queries, s.max_labels - counts.labelled, s.max_movements - self.movements(counts)
            ),
        )

    def spent(self, counts: CreationCounts) -> str | None:
        """The lessons' budget that is used up ('max_queries', then 'max_labels', then 'max_movements'), or None."""
        if counts.queries >= self.stopping.max_queries:
            return "max_queries"
        if counts.labelled >= self.stopping.max_labels:
            return "max_labels"
        if self.movements(counts) >= self.stopping.max_movements:
            return "max_movements"
        return None

    def stop_reason(self, g: float, counts: CreationCounts, step: int, seconds: float) -> str | None:
        """The first rule that stops the run after step ``step`` measured G = ``g`` (NaN, an unevaluated step,
        never meets target_g), ``seconds`` into it; None: go on."""
        s = self.stopping
        if g >= s.target_g:
            return "target_g"
        spent = self.spent(counts)
        if spent is not None:
            return spent
        if step >= s.max_steps:
            return "max_steps"
        if seconds >= s.max_seconds:
            return "max_seconds"
        return None

    def empty_reason(self, counts: CreationCounts) -> str:
        """Why a step that found no candidate to select ends the run: creation stops at a spent budget, so
        that budget; else creation could make nothing new (``exhausted``)."""
        return self.spent(counts) or "exhausted"

    def final_fit_after(self, reason: str | None) -> bool:
        """Whether ``stopping.final_fit`` moves C into D once more after a run stopped for ``reason``."""
        return bool(self.stopping.final_fit) and reason in FINAL_FIT_AFTER

    @staticmethod
    def may_resume(reason: str | None) -> bool:
        """Whether a run stopped for ``reason`` may go on under larger budgets (``BUDGETS``)."""
        return reason in BUDGETS

    def refuse_up_front(self, counts: CreationCounts, method: str | None) -> None:
        """Raise ConfigError if what a run spends before its first step (``counts``) is over a budget.

        ``method`` names what labels the whole grid up front (passive training, selection by eq. 10 from
        the pool): it cannot keep a smaller budget. None: only the seed examples were asked."""
        s = self.stopping
        for key, spent, budget in (
            ("max_queries", counts.queries, s.max_queries),
            ("max_labels", counts.labelled, s.max_labels),
            ("max_movements", self.movements(counts), s.max_movements),
        ):
            if spent <= budget:
                continue
            if method is None:
                problem = (
                    f"stopping.{key}={budget} is below the {spent} {key[4:]} the seed examples cost before the "
                    f"first step; raise stopping.{key} or lower seed_examples"
                )
            else:
                problem = (
                    f"stopping.{key}={budget} is below the {spent} {key[4:]} that {method} spends before its "
                    f"first step (it labels the whole grid up front); raise stopping.{key} or pick a method "
                    "that labels as it goes"
                )
            raise ConfigError([problem], "a budget this method cannot keep")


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


class SelfTeacher:
    """A network that creates its own training examples by genetic search and grows when it needs to.

    One selection step s (METHOD.md §2, :meth:`run_step`): adapt w on D (growing by ν units when training
    stalls), measure, stop if a rule says so, breed candidates into C when fewer than λ remain (or every
    step), and move the λ most critical candidates into D. ``method='passive'`` trains instead on every
    reachable grid example at once (conventional backprop); ``source='pool'`` takes candidates from the
    whole reachable grid instead of breeding them (selection from a fixed pool), or on a task without a
    grid from random samples of the box (``pool_samples`` at a time).

    The sets: ``training_set`` is D, ``candidates`` C (both ``Examples``, each example with its
    generation), ``rejected`` the inputs the teacher could not answer. The settings are checked where
    they come in (``selfteach.run.validation``); the learner trusts them.
    """

    def __init__(
        self,
        task: GridTask,
        network: GrowingMLP | GrowingEnsemble,
        adaptation: Adaptation,
        development: Development,
        selection: Selection,
        creation: Creation,
        stopping: StoppingSettings,
        generator: torch.Generator,
        seed_examples: int = 1,
        schedule: str = "when_needed",
        source: str = "genetic",
        method: str = "incremental",
        eval_every: int = 1,
        pool: str = "reachable",
        pool_samples: int = 1000,
        scaling: Scaling | None = None,
        bootstrap_seed: int | None = None,
        lessons: str = "teacher",
        coverage_mm: float | None = None,
    ) -> None:
        if seed_examples > task.space.num_reachable:
            raise ValueError(
                f"seed_examples={seed_examples} exceeds the {task.space.num_reachable} reachable grid examples"
            )
        self.task = task
        self.network = network
        self.adaptation = adaptation
        self.development = development
        self.selection = selection
        self.creation = creation
        self.budget = Budget(stopping, lessons)
        # teacher: the IK teacher labels goals | movement: the arm's own movements (creation.lessons moves it)
        self.lessons = lessons
        # with a value: evaluated records also hold offgrid/coverage, the share of reference targets reached within it
        self.coverage_mm = coverage_mm
        self.generator = generator
        self.schedule = schedule
        self.source = source
        self.pool = pool
        self.pool_samples = int(pool_samples)  # without a grid: the box's random samples drawn at a time
        self.method = method
        self.eval_every = int(eval_every)
        # What the net reads and emits (METHOD.md §9): ``model`` is the net as the loop sees it (input code
        # in, coded targets out); ``network`` the GrowingMLP adaptation trains on the scaled problem.
        self.scaling = scaling or Scaling()
        self.model = ScaledNetwork(network, self.scaling)
        self.optimizer = adaptation.make_optimizer(network)
        # An ensemble's members weigh D's examples by their own Poisson(1) counts (network.bootstrap); None: all 1
        self.bootstrap_seed = bootstrap_seed
        self.counts = CreationCounts()
        self.step = 0
        self.epochs = 0
        self.weight_updates = 0
        self.elapsed = 0.0  # seconds spent in earlier sessions of this run (resume)
        self.timers = PhaseTimers()
        self.history: list[dict] = []
        self.stop_reason: str | None = None
        self.message: str | None = None  # why a fault (non_finite) stopped the run
        self.final_fitted = False  # stopping.final_fit has moved C into D (it happens once)
        self._start = time.perf_counter()
        self._init_sets(seed_examples)
        self.budget.refuse_up_front(self.counts, self._labels_the_grid_up_front())

    # ----------------------------------------------------------------------------------- state
    def _init_sets(self, seed_examples: int) -> None:
        space = self.task.space.examples
        self.rejected = space.inputs[:0]
        # (len(D),) and (len(C),) each example's weight in adaptation; None: all 1 (every mode but goal babbling)
        self.weights = self.candidate_weights = None
        if self.lessons != "teacher":
            self._seed_by_moving(seed_examples)
            return
        if self.method == "passive":
            self.training_set = space
            self._count_the_grid_asked()
            self.candidates = space.empty()
            return
        order = torch.randperm(len(space), generator=self.generator)
        self.training_set = space.take(order[:seed_examples])
        self.counts.queries = self.counts.labelled = seed_examples
        self.candidates = space.empty()
        if self.source == "pool" and not self.task.gridded:
            self._top_up_pool(0)  # random samples of the box: it has no grid to list
        elif self.source == "pool":
            self.candidates = space.take(order[seed_examples:].sort().values)
            if self.selection.needs_labels:  # eq. 10 needs every candidate's label before selection
                self._count_the_grid_asked()
            elif self.pool == "box":
                # The unreachable grid points join the pool unlabelled (NaN): picking one costs a query.
                self.candidates = Examples.cat([self.candidates, self._unreachable_grid()])

    def _seed_by_moving(self, seed_examples: int) -> None:
        """D's seed examples as movements: the home posture, then ``seed_examples - 1`` movements from it by
        the exploration policy (METHOD.md §12); those that land outside the box are wasted lessons."""
        lessons = self.creation.lessons
        home = self.task.home_angles.to(torch.float64).unsqueeze(0)
        counts = CreationCounts()
        examples, _ = lessons.move(home, counts)
        if not len(examples):
            raise ConfigError(
                [f"task.teacher.home: the home posture puts the hand outside the workspace box ({self.task.name})"],
                "movements start from the home posture",
            )
        lessons.start(examples)
        parts = [examples]
        if seed_examples > 1:  # from the home posture by the exploration noise (the untrained net answers nothing)
            goals = examples.positions.expand(seed_examples - 1, 3)
            more, _ = lessons.ask(goals, counts, None, self.generator, around=examples.angles[0])
            parts.append(more)
            if lessons.weighting != "none":
                seed_weights = torch.cat([torch.ones(1, dtype=torch.float64), lessons.last_weights])
        self.training_set = Examples.cat(parts)
        self.candidates = self.training_set.empty()
        self.counts.add(counts)
        if lessons.weighting != "none":
            self.weights = seed_weights if seed_examples > 1 else torch.ones(1, dtype=torch.float64)
            self.candidate_weights = torch.ones(0, dtype=torch.float64)

    def _labels_the_grid_up_front(self) -> str | None:
        """What of this run labels the whole grid before its first step, or None."""
        if self.method == "passive":
            return "passive training"
        if self.source == "pool" and self.selection.needs_labels:
            return "selection by eq. 10 from the pool"
        return None

    def _count_the_grid_asked(self) -> None:
        """Every grid point is asked; only the reachable ones come back labelled (as in creation)."""
        space = self.task.space
        self.counts.queries = space.num_points
        self.counts.labelled = space.num_reachable
        self.counts.unreachable = space.num_points - space.num_reachable

    @property
    def _asks_when_picked(self) -> bool:
        """Whether the pool's candidates are asked only when picked: a gridless task's box samples."""
        return self.source == "pool" and self.pool == "box" and not self.task.gridded

    def _top_up_pool(self, count: int) -> None:
        """A gridless task's pool (``creation.pool_samples``): while it holds fewer than ``count`` candidates (at
        the start: none), ``pool_samples`` more random points of the box, drawn from the run's generator. The
        box pool's join unasked (NaN, a query when picked); the oracle's are asked now, free, and only the
        answered ones join (it knows what the arm can reach); a draw the teacher answers none of ends it."""
        while len(self.candidates) < max(1, count):
            positions = self.creation.random_positions(self.pool_samples, self.generator)
            if self.pool == "box":
                drawn = self._unlabelled(positions)
            else:
                drawn, _ = self.task.label(positions)
            if not len(drawn):
                break  # nothing of the box answered: the run ends exhausted, not in an endless draw
            self.candidates = Examples.cat([self.candidates, drawn])

    def _unlabelled(self, positions: torch.Tensor) -> Examples:
        """Positions (N, D) as Examples with NaN values and targets: candidates the teacher has not answered."""
        like = self.task.space.examples
        positions = positions.to(like.positions.dtype)
        n = positions.shape[0]
        return Examples(
            positions,
            torch.full((n, like.values.shape[1]), math.nan, dtype=like.values.dtype),
            self.task.encode_positions(positions).to(like.inputs.dtype),
            torch.full((n, like.targets.shape[1]), math.nan, dtype=like.targets.dtype),
        )

    def _unreachable_grid(self) -> Examples:
        """The grid points the teacher cannot answer, as Examples with NaN values and targets."""
        return self._unlabelled(self.task.grid_positions()[~self.task.space.reachable])

    @property
    def wall_time(self) -> float:
        return self.elapsed + time.perf_counter() - self._start

    # ------------------------------------------------------------------------------ the step
    def run_step(self) -> dict:
        """One selection step s (METHOD.md §2): adapt, measure, stop?, create, select. Returns its record
        (the caller logs it)."""
        if self.stop_reason is not None:
            raise RuntimeError(f"the run has stopped ({self.stop_reason}); no further steps")
        self.step += 1
        full = self._full_fit_due()
        with self.timers.phase("adaptation"):
            result = self._adapt(self.adaptation.budget if full else self.adaptation.step_budget, grows=full)
        with self.timers.phase("evaluation"):
            record = self._record(result, evaluate=self._evaluates(full), full=full)
            reason = self._should_stop(record, result)
        if reason is not None and self._cut_short(result, full) and not self._final_fit_follows(reason):
            # the run stops here, so this net is the one read (summary, model): fit it fully
            with self.timers.phase("adaptation"):
                result = self._adapt(self.adaptation.budget, result, grows=True)
            with self.timers.phase("evaluation"):
                record = self._record(result, evaluate=self._evaluates(True), full=True)
                reason = self._should_stop(record, result)
        with self.timers.phase("creation"):
            self._create_and_select(record, reason)
        self._close(record)
        self.history.append(record)
        return record

    def _cut_short(self, result: AdaptationResult, full: bool) -> bool:
        """Whether this step's phase ended at ``adaptation.step_iterations``, short of its full budget; with full
        fits (``adaptation.full_fit_every``) whether it was not one (its net was not asked to grow either)."""
        if self.adaptation.full_fit_every is not None:
            return not full
        return self.adaptation.step_budget < self.adaptation.budget and not (result.reached or result.converged)

    def _full_fit_due(self) -> bool:
        """Whether this step is a full fit of ``adaptation.full_fit_every``: the examples labelled have reached a
        multiple of it since the last full fit (read from the records, so a resumed run decides as the original)."""
        every = self.adaptation.full_fit_every
        if every is None:
            return False
        last = next((r for r in reversed(self.history) if r.get("train/full_fit")), None)
        return self.counts.labelled // every > (0 if last is None else last["search/labelled"] // every)

    def _steps_since_full_fit(self) -> int:
        """The selection steps a full fit stands for: this one and the capped ones since the last full fit."""
        last = next((r["step"] for r in reversed(self.history) if r.get("train/full_fit")), 0)
        return self.step - last

    def _evaluates(self, full: bool) -> bool:
        """Whether this step's net is measured: logging.eval_every's steps; with full fits, only those."""
        return self.step % self.eval_every == 0 and (full or self.adaptation.full_fit_every is None)

    def _adapt(self, budget: int, earlier: AdaptationResult | None = None, grows: bool = False) -> AdaptationResult:
        """Adaptation (eq. 6-8) on D for at most ``budget`` iterations; development (eq. 9) grows the net when
        training stalls (incremental only). ``earlier``: this step's phase so far, which the result goes on from.
        ``grows``: this is a full fit. With ``adaptation.full_fit_every`` only full fits are asked to grow (a
        capped phase's error is not a converged one), each for up to as many stages as the steps it stands for."""
        inputs, targets = self.training_set.inputs, self.training_set.targets
        if not self.scaling.identity:  # the net's own inputs and targets (METHOD.md §9)
            self.model.refit_targets(targets)
            inputs, targets = self.scaling.features(inputs), self.scaling.scale_targets(targets)
        weights = None
        if self.bootstrap_seed is not None:
            weights = bootstrap_weights(self.bootstrap_seed, self.model.members, len(self.training_set))
        elif self.weights is not None:  # goal babbling's movement weights, scaled to mean 1 (α keeps its meaning)
            mean = float(self.weights.mean())
            scaled = self.weights / mean if mean > 0 else torch.ones_like(self.weights)
            weights = scaled.to(inputs.dtype).expand(self.model.members, -1).contiguous()
        scheduled = self.adaptation.full_fit_every is not None
        grows_here = self.method == "incremental" and (grows or not scheduled)
        result = self.adaptation.train(
            self.network,
            self.optimizer,
            inputs,
            targets,
            self.development if grows_here else None,
            example_weights=weights,
            budget=budget,
            precision=self.scaling.precision(self.adaptation.precision),  # a coded unit's, in the net's units
            steps=self._steps_since_full_fit() if scheduled else 1,
        )
        self.epochs += result.epochs
        self.weight_updates += result.weight_updates
        if earlier is not None:  # one step, one phase: its counts and growths are the sum of both
            result.epochs += earlier.epochs
            result.weight_updates += earlier.weight_updates
            result.iterations += earlier.iterations
            result.grown = earlier.grown + result.grown
        return result

    def _should_stop(self, record: dict, result: AdaptationResult) -> str | None:
        """The stopping rule that holds after this step's adaptation, or None; the step a run stops on is
        always evaluated (its G may stop it too)."""
        reason = self._stop_reason(record)
        if reason is None and self.method == "passive" and (result.converged or result.reached) and not result.grown:
            reason = "converged"  # D never changes: a converged phase has nothing left to learn
        if reason is not None and not self._evaluated(record):
            self._evaluate(record)
            reason = self._stop_reason(record) or reason
        return reason

    def _stop_reason(self, record: dict) -> str | None:
        return self.budget.stop_reason(record["grid/G"], self.counts, self.step, self.wall_time)

    def _create_and_select(self, record: dict, reason: str | None) -> None:
        """The second half of a step: creation and selection unless a stopping rule holds; a step that
        selects nothing ends the run, and the final fit may give it one more step."""
        rank_corr = math.nan
        if reason is None and self.method == "incremental":
            if self.source == "genetic":
                rank_corr = self._create()
            if self._select() == 0:
                reason = self.budget.empty_reason(self.counts)
        record["train/final_fit"] = 0
        if self.budget.final_fit_after(reason) and self._final_fit():
            record["train/final_fit"] = len(self.training_set) - record["train/size"]
            reason = None  # one more step adapts on every labelled example, then the budget stops the run
        record["train/added"] = len(self.training_set) - record["train/size"]
        record["search/budget_left"] = self.budget.left(self.counts)
        if self.lessons != "teacher":  # what the step's creation spent too, as budget_left says
            record["search/movements"] = self.budget.movements(self.counts)
        if self.creation.committee is not None:
            record["search/criticality_rank_corr"] = rank_corr if reason is None else math.nan
        self.stop_reason = reason
        record["stop_reason"] = reason

    def _close(self, record: dict) -> None:
        """Evaluate the step a run stopped on (exhausted, a budget) if it was not, and time the record."""
        if self.stop_reason is not None and not self._evaluated(record):
            with self.timers.phase("evaluation"):
                self._evaluate(record)
        record.update(self.timers.record())
        record["time/wall"] = self.wall_time

    # ------------------------------------------------------------------------- create, select
    def _create(self) -> float:
        """Creation phase: breed until C holds at least λ candidates, or nothing new can be made.

        Returns how well the committee's label-free estimate ranked the children labelled in this phase
        against their criticality (eq. 10): Spearman's rho, NaN without a committee or children."""
        train = self.training_set
        # Neither w nor D changes during creation: the parents' criticality and the estimator are made once.
        scores = criticality(self.model, train.inputs, train.targets)
        may_fit = self.budget.spent(self.counts) is None
        estimate = committee_estimate(self.creation.committee, self.model, train, self.generator, may_fit)
        estimated, true = [], []
        rounds = 0
        every = self.schedule == "every_step"
        while (
            len(self.candidates) < self.selection.lam or (every and rounds == 0)
        ) and rounds < self.creation.max_rounds:
            if self.budget.spent(self.counts) is not None:
                break
            made = self.creation.round(
                train,
                scores,
                torch.cat([train.inputs, self.candidates.inputs, self.rejected]),
                self.generator,
                estimate=estimate,
                reachable=torch.cat([train.inputs, self.candidates.inputs]),
                unreachable=self.rejected,
                limit=self.budget.left(self.counts),
                model=self.model,
            )
            if made.estimates is not None and len(made.examples):
                estimated.append(made.estimates)
                true.append(criticality(self.model, made.examples.inputs, made.examples.targets))
            self.counts.add(made.counts)
            self.candidates = Examples.cat([self.candidates, made.examples.of_generation(self.step)])
            if self.candidate_weights is not None and made.weights is not None:
                self.candidate_weights = torch.cat([self.candidate_weights, made.weights.to(torch.float64)])
            self.rejected = torch.cat([self.rejected, made.rejected])
            rounds += 1
        return spearman(torch.cat(estimated), torch.cat(true)) if estimated else math.nan

    def _select(self) -> int:
        """Move the chosen candidates into D; the number of candidates taken out of C (asked, for a pool)."""
        pays = self.source == "pool" and not self.selection.needs_labels  # only what is picked is asked
        count = min(self.selection.lam, self.budget.left(self.counts)) if pays else self.selection.lam
        if count and self.source == "pool" and not self.task.gridded:
            self._top_up_pool(count)
        if len(self.candidates) == 0:
            return 0
        if count == 0:
            return 0
        chosen = self.selection.choose(
            self.model,
            self.candidates.inputs,
            self.candidates.targets,
            self.training_set.inputs,
            self.training_set.targets,
            self.generator,
            count=count,
        )
        keep = torch.ones(len(self.candidates), dtype=torch.bool)
        keep[chosen] = False
        asked = None  # a gridless box pool's picks, as the teacher answered them
        if pays:
            if self._asks_when_picked:
                asked, answered = self.task.label(self.candidates.positions[chosen])
            else:
                answered = torch.isfinite(self.candidates.targets[chosen]).all(dim=1)  # NaN: off the box pool's reach
            self.counts.queries += len(chosen)
            self.counts.labelled += int(answered.sum())
            self.counts.unreachable += int((~answered).sum())
            rejected = self.candidates.inputs[chosen[~answered]].to(self.rejected.dtype)
            self.rejected = torch.cat([self.rejected, rejected])
            chosen = chosen[answered]
        selected = (self.candidates.take(chosen) if asked is None else asked).of_generation(self.step)
        self.training_set = Examples.cat([self.training_set, selected])
        self.candidates = self.candidates.take(keep.nonzero().flatten())
        if self.weights is not None:
            self.weights = torch.cat([self.weights, self.candidate_weights[chosen]])
            self.candidate_weights = self.candidate_weights[keep]
        return int((~keep).sum())

    def _final_fit_follows(self, reason: str | None) -> bool:
        """Whether a run stopped for ``reason`` goes on for one more step of stopping.final_fit."""
        return self.budget.final_fit_after(reason) and self._final_fit_left()

    def _final_fit_left(self) -> bool:
        """Whether stopping.final_fit has labelled candidates to move into D (it moves them once)."""
        return not self.final_fitted and self.source == "genetic" and bool(len(self.candidates))

    def _final_fit(self) -> bool:
        """stopping.final_fit: move the labelled candidates still in C into D, once; True if any moved.

        Only bred candidates are labelled (a pool's are not, or were all labelled up front); they keep
        the generation they were bred in."""
        if not self._final_fit_left():
            return False
        self.final_fitted = True
        self.training_set = Examples.cat([self.training_set, self.candidates])
        self.candidates = self.candidates.empty()
        if self.weights is not None:
            self.weights = torch.cat([self.weights, self.candidate_weights])
            self.candidate_weights = self.candidate_weights[:0]
        return True

    # ------------------------------------------------------------------------------- the run
    def resume(self) -> bool:
        """Reopen a run restored from a checkpoint under the current stopping rules; True if it goes on.

        The step that hit a budget (``BUDGETS``) skipped creation and selection. If the rules no longer
        stop the run (a larger budget), that half of the step runs now and its record is updated, so a
        run of k steps continued for k more equals a run of 2k steps. A run that ended otherwise
        (``exhausted``) stays stopped.
        """
        if self.stop_reason is None:
            return True
        if not self.budget.may_resume(self.stop_reason) or not self.history:
            return False
        record = self.history[-1]
        reason = self._stop_reason(record)
        if reason is not None:
            self.stop_reason = record["stop_reason"] = reason
            return False
        with self.timers.phase("creation"):
            self._create_and_select(record, None)
        self._close(record)
        return self.stop_reason is None

    def run(self, callback: Callable[[dict], None] | None = None) -> dict:
        """Run selection steps until a stopping rule holds; ``callback`` receives each step's metrics."""
        self._start = time.perf_counter()  # time between construction and run() is not the run's
        try:
            while self.stop_reason is None:
                record = self.run_step()
                if callback is not None:
                    with self.timers.phase("logging"):
                        callback(record)
        except KeyboardInterrupt:
            self.stop_reason = "interrupted"  # mid-step: the caller may roll back to its last checkpoint
        except NonFiniteLossError as err:
            self.stop_reason = "non_finite"  # the weights are broken: the caller rolls back, never saves them
            self.message = str(err)
        self.elapsed = self.wall_time
        self._start = time.perf_counter()
        return self.summary()

    # ---------------------------------------------------------------------------- the record
    def _evaluated(self, record: dict) -> bool:
        return not math.isnan(record["grid/G"])

    def _evaluate(self, record: dict) -> None:
        """The grid and off-grid metrics of the current network into ``record``."""
        for prefix, examples in (("grid/", self.task.space.examples), ("offgrid/", self.task.offgrid)):
            for k, v in evaluate(self.model, examples, self.task).items():
                record[prefix + k] = v
        if self.coverage_mm is not None:  # the share of reference targets the net puts the hand within coverage_mm of
            with torch.no_grad():
                errors = self.task.reach_errors_mm(self.model(self.task.offgrid.inputs), self.task.offgrid)
            record["offgrid/coverage"] = float((errors <= self.coverage_mm).to(torch.float64).mean())
        if self.model.members > 1:  # how far the members are apart off the grid: the ensemble's own doubt
            with torch.no_grad():
                members = self.model.member_outputs(self.task.offgrid.inputs)
                record["offgrid/member_spread"] = float(members.var(dim=0, unbiased=False).mean().sqrt())

    def _record(self, result: AdaptationResult, evaluate: bool = True, full: bool = False) -> dict:
        error, worst = result.error, result.max_unit_error
        if not self.scaling.identity:  # adaptation saw the net's units: the errors in coded units
            with torch.no_grad():
                diff = self.training_set.targets - self.model(self.training_set.inputs)
            error, worst = float((diff**2).sum()), float(diff.abs().max())
        record = {
            "step": self.step,
            "train/size": len(self.training_set),
            "train/error": error,
            "train/max_unit_error": worst,
            "train/reached_precision": float(result.reached),
            "train/epochs": result.epochs,
            "train/converged": float(result.converged),
            "net/hidden": sum(self.network.hidden_sizes),
            "net/weights": self.network.num_weights,
            "net/weight_updates": self.weight_updates,
            "net/grown": len(result.grown),
            "search/candidates": len(self.candidates),
            "search/queries": self.counts.queries,
            "search/labelled": self.counts.labelled,
            "search/unreachable": self.counts.unreachable,
            "search/invalid": self.counts.invalid,
            "search/duplicates": self.counts.duplicates,
            "search/bred": self.counts.bred,
            "search/skipped": self.counts.skipped,
            "search/budget_limited": self.counts.limited,  # creation rounds a budget cut short, so far
            # queries the teacher could not answer, of all queries so far (the seed examples included)
            "search/wasted_share": self.counts.unreachable / max(self.counts.queries, 1),
        }
        if self.lessons != "teacher":  # lessons so far (the seed movements included) and the wasted ones
            record["search/movements"] = self.budget.movements(self.counts)
        if self.adaptation.full_fit_every is not None:  # 1: a full fit, whose phase may spend max_iterations and grow
            record["train/full_fit"] = float(full)
        if self.coverage_mm is not None:
            record["offgrid/coverage"] = math.nan
        if self.creation.committee is not None:  # set by the creation phase; NaN on steps without one
            record["search/criticality_rank_corr"] = math.nan
        if self.model.members > 1:  # an ensemble (METHOD.md §11): K, and the members' spread on evaluated steps
            record["net/members"] = self.model.members
            record["offgrid/member_spread"] = math.nan
        # Skipped steps (logging.eval_every) hold NaN: G then never meets target_g.
        for prefix in _EVALUATED:
            for k in metric_names(self.task):
                record[prefix + k] = math.nan
        if evaluate:
            self._evaluate(record)
        record["time/wall"] = self.wall_time
        return record

    def summary(self) -> dict:
        # The last evaluated step (the step a run stops on is evaluated, but a roll-back may land on a skipped one).
        last = next((r for r in reversed(self.history) if self._evaluated(r)), {})
        summary = run_summary(
            self.task,
            last,
            stop_reason=self.stop_reason,
            method=self.method,
            steps=self.step,
            hidden_sizes=self.network.hidden_sizes,
            train_size=len(self.training_set),
            candidates=len(self.candidates),
            queries=self.counts.queries,
            labelled=self.counts.labelled,
            unreachable=self.counts.unreachable,
            invalid=self.counts.invalid,
            duplicates=self.counts.duplicates,
            skipped=self.counts.skipped,
            weight_updates=self.weight_updates,
            epochs=self.epochs,
            wall_time=self.wall_time,
            timers=self.timers.seconds,
            message=self.message,
        )
        if self.lessons != "teacher":
            summary["lessons"] = self.lessons
            summary["movements"] = self.budget.movements(self.counts)
        if self.coverage_mm is not None:
            summary["offgrid_coverage"] = last.get("offgrid/coverage", math.nan)
        return summary

    # ------------------------------------------------------------------------- checkpoints
    def state_dict(self) -> dict:
        """Everything needed to continue this run exactly: weights, optimizer, D, C, counters, RNG."""
        return {
            "network": self.network.state(),
            "optimizer": self.optimizer.state_dict(),
            "train": self.training_set.as_dict(),
            "candidates": self.candidates.as_dict(),
            "rejected": self.rejected,
            "counts": asdict(self.counts),
            "step": self.step,
            "epochs": self.epochs,
            "weight_updates": self.weight_updates,
            "elapsed": self.wall_time,
            "timers": dict(self.timers.seconds),
            "history": [dict(r) for r in self.history],  # copies: resume() edits the last record
            "stop_reason": self.stop_reason,
            "message": self.message,
            "final_fitted": self.final_fitted,
            "generator": self.generator.get_state(),
            "scaling": self.scaling.state(),
            **self._lesson_state(),
        }

    def _lesson_state(self) -> dict:
        """What the movement lessons carry between steps (nothing with the teacher)."""
        if self.lessons == "teacher":
            return {}
        return {
            "lessons": self.creation.lessons.state(),
            "weights": self.weights,
            "candidate_weights": self.candidate_weights,
        }

    def load_state_dict(self, state: dict) -> None:
        """Continue from ``state_dict()``. ``self.network``, ``self.model`` and ``self.optimizer`` become new objects:
        re-read them after this call, never keep the old ones."""
        # The rebuilt network grows from the learner's generator, as the original did.
        self.network = network_from_state(state["network"], generator=self.generator)
        self.scaling.load_state(state["scaling"])
        self.model = ScaledNetwork(self.network, self.scaling)
        # A fresh optimizer lists the Parameters in the network's order, which is the order the saved
        # one had (growth swaps Parameters in place), so the saved state maps onto the right tensors.
        self.optimizer = self.adaptation.make_optimizer(self.network)
        self.optimizer.load_state_dict(state["optimizer"])
        self.training_set = Examples.from_dict(state["train"])
        self.candidates = Examples.from_dict(state["candidates"])
        self.rejected = state["rejected"]
        self.counts = CreationCounts(**state["counts"])
        self.step = state["step"]
        self.epochs = state["epochs"]
        self.weight_updates = state["weight_updates"]
        self.elapsed = state["elapsed"]
        self.timers = PhaseTimers(state["timers"])
        self._start = time.perf_counter()
        self.history = [dict(r) for r in state["history"]]
        self.stop_reason = state["stop_reason"]
        self.message = state["message"]
        self.final_fitted = bool(state["final_fitted"])
        self.generator.set_state(state["generator"])
        if self.lessons != "teacher":
            self.creation.lessons.load_state(state["lessons"])
            self.weights, self.candidate_weights = state["weights"], state["candidate_weights"]
