"""The self-teaching loop: adaptation, development, selection and creation around D and w (METHOD.md §2).

The loop keeps the run's state (D, C, the counts, the step) and the order of a step; its strategies are
parts of their own, each behind a protocol: where candidates come from (a candidate source,
:mod:`selfteach.search.sources`), who answers them (a lesson source, :mod:`selfteach.search.lessons`),
when adaptation fits fully (:class:`~selfteach.run.full_fits.FullFits`), and what a step records
(:class:`~selfteach.run.records.Recorder`). It never asks which part it holds.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import torch

from .config.settings import METHODS, POOLS, SOURCES
from .loop.budget import BUDGETS, FINAL_FIT_AFTER, STOP_REASONS, Budget
from .loop.full_fits import FullFits
from .loop.records import PHASES, WALL_CLOCK_KEYS, PhaseTimers, Recorder, evaluated, run_summary
from .loop.state import learner_state, load_learner_state
from .nets.adaptation import Adaptation, AdaptationResult, NonFiniteLossError
from .nets.development import Development
from .nets.ensemble import GrowingEnsemble, bootstrap_weights
from .nets.network import GrowingMLP
from .nets.scaling import ScaledNetwork, Scaling
from .search.counts import CreationCounts
from .search.creation import Creation
from .search.lessons import LessonSource
from .search.selection import Selection
from .search.sources import CandidateSource, Step
from .tasks.examples import Examples
from .tasks.interface import Task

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


class SelfTeacher:
    """A network that creates its own training examples by genetic search and grows when it needs to.

    One selection step s (METHOD.md §2, :meth:`run_step`): adapt w on D (growing by ν units when training
    stalls), measure, stop if a rule says so, fill C from the candidate source, and move the λ most critical
    candidates into D. The sets: ``training_set`` is D, ``candidates`` C (both ``Examples``, each example
    with its generation and weight), ``rejected`` the inputs the teacher could not answer. The settings are
    checked where they come in (``selfteach.run.validation``); the learner trusts them.
    """

    def __init__(
        self,
        task: Task,
        network: GrowingMLP | GrowingEnsemble,
        adaptation: Adaptation,
        development: Development,
        selection: Selection,
        source: CandidateSource,
        lessons: LessonSource,
        budget: Budget,
        generator: torch.Generator,
        recorder: Recorder,
        *,
        creation: Creation | None = None,
        seed_examples: int = 1,
        eval_every: int = 1,
        scaling: Scaling | None = None,
        bootstrap_seed: int | None = None,
    ) -> None:
        if seed_examples > task.space.num_reachable:
            raise ValueError(
                f"seed_examples={seed_examples} exceeds the {task.space.num_reachable} reachable grid examples"
            )
        self.task, self.network, self.adaptation, self.development = task, network, adaptation, development
        self.selection, self.source, self.lessons, self.creation = selection, source, lessons, creation
        self.budget, self.generator, self.recorder = budget, generator, recorder
        self.eval_every = int(eval_every)
        self.full_fits = FullFits(adaptation.full_fit_every)
        # What the net reads and emits (METHOD.md §9): ``model`` is the net as the loop sees it (input code
        # in, coded targets out); ``network`` the GrowingMLP adaptation trains on the scaled problem.
        self.scaling = scaling or Scaling()
        self.model = ScaledNetwork(network, self.scaling)
        self.optimizer = adaptation.make_optimizer(network)
        # An ensemble's members weigh D's examples by their own Poisson(1) counts (network.bootstrap); None: all 1
        self.bootstrap_seed = bootstrap_seed
        self.step = self.epochs = self.weight_updates = 0
        self.elapsed = 0.0  # seconds spent in earlier sessions of this run (resume)
        self.timers = PhaseTimers()
        self.history: list[dict] = []
        self.stop_reason: str | None = None
        self.message: str | None = None  # why a fault (non_finite) stopped the run
        self.final_fitted = False  # stopping.final_fit has moved C into D (it happens once)
        self._start = time.perf_counter()
        self.sets = source.start(seed_examples, generator)
        self.budget.refuse_up_front(self.counts, source.up_front)

    # ----------------------------------------------------------------------------------- state
    @property
    def training_set(self) -> Examples:
        return self.sets.training

    @property
    def candidates(self) -> Examples:
        return self.sets.candidates

    @property
    def rejected(self) -> torch.Tensor:
        return self.sets.rejected

    @property
    def counts(self) -> CreationCounts:
        return self.sets.counts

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
        full = self.full_fits.due(self.counts.labelled)
        with self.timers.phase("adaptation"):
            result = self._adapt(self.adaptation.budget if full else self.adaptation.step_budget, grows=full)
        with self.timers.phase("evaluation"):
            record = self._record(result, evaluate=self._evaluates(full), full=full)
            reason = self._should_stop(record, result)
        if reason is not None and not self._final_fit_follows(reason):
            # the run stops here, so this net is the one read (summary, model): fit it fully, in up to
            # adaptation.final_rounds rounds of max_iterations until it converges
            rounds = 0 if self._cut_short(result, full) else 1
            while rounds < self.adaptation.final_rounds and (rounds == 0 or self._unconverged(result)):
                with self.timers.phase("adaptation"):
                    result = self._adapt(self.adaptation.budget, result, grows=True)
                rounds += 1
                with self.timers.phase("evaluation"):
                    record = self._record(result, evaluate=self._evaluates(True), full=True)
                    reason = self._should_stop(record, result)
        with self.timers.phase("creation"):
            self._create_and_select(record, reason)
        self._close(record)
        if record.get("train/full_fit"):
            self.full_fits.mark(self.step, record["search/labelled"])
        self.history.append(record)
        return record

    def _cut_short(self, result: AdaptationResult, full: bool) -> bool:
        """Whether this step's phase ended at ``adaptation.step_iterations``, short of its full budget; with full
        fits (``adaptation.full_fit_every``) whether it was not one (its net was not asked to grow either)."""
        if self.full_fits.scheduled:
            return not full
        return self.adaptation.step_budget < self.adaptation.budget and not (result.reached or result.converged)

    @staticmethod
    def _unconverged(result: AdaptationResult) -> bool:
        """Whether a phase ended on its budget, short of convergence and of the precision."""
        return not (result.converged or result.reached)

    def _evaluates(self, full: bool) -> bool:
        """Whether this step's net is measured: logging.eval_every's steps; with full fits, only those."""
        return self.step % self.eval_every == 0 and (full or not self.full_fits.scheduled)

    def _adapt(self, budget: int, earlier: AdaptationResult | None = None, grows: bool = False) -> AdaptationResult:
        """Adaptation (eq. 6-8) on D for at most ``budget`` iterations; development (eq. 9) grows the net when
        training stalls (a source that selects only). ``earlier``: this step's phase so far, which the result goes
        on from. ``grows``: this is a full fit. With full fits only those are asked to grow (a capped phase's
        error is not a converged one), each for up to as many stages as the steps it stands for."""
        train = self.training_set
        inputs, targets = train.inputs, train.targets
        if not self.scaling.identity:  # the net's own inputs and targets (METHOD.md §9)
            self.model.refit_targets(targets)
            inputs, targets = self.scaling.features(inputs), self.scaling.scale_targets(targets)
        weights = None
        if self.bootstrap_seed is not None:
            weights = bootstrap_weights(self.bootstrap_seed, self.model.members, len(train))
        elif self.lessons.weighs:  # the lessons' weights (goal babbling's), scaled to mean 1 (α keeps its meaning)
            mean = float(train.weight.mean())
            scaled = train.weight / mean if mean > 0 else torch.ones_like(train.weight)
            weights = scaled.to(inputs.dtype).expand(self.model.members, -1).contiguous()
        scheduled = self.full_fits.scheduled
        grows_here = self.source.selects and (grows or not scheduled)
        result = self.adaptation.train(
            self.network,
            self.optimizer,
            inputs,
            targets,
            self.development if grows_here else None,
            example_weights=weights,
            budget=budget,
            precision=self.scaling.precision(self.adaptation.precision),  # a coded unit's, in the net's units
            steps=self.full_fits.steps_since(self.step) if scheduled else 1,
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
        if reason is None and not self.source.selects and (result.converged or result.reached) and not result.grown:
            reason = "converged"  # D never changes: a converged phase has nothing left to learn
        if reason is not None and not evaluated(record):
            self.recorder.evaluate(record, self.model)
            reason = self._stop_reason(record) or reason
        return reason

    def _stop_reason(self, record: dict) -> str | None:
        return self.budget.stop_reason(record["grid/G"], self.counts, self.step, self.wall_time)

    def _create_and_select(self, record: dict, reason: str | None) -> None:
        """The second half of a step: creation and selection unless a stopping rule holds; a step that
        selects nothing ends the run, and the final fit may give it one more step."""
        rank_corr = float("nan")
        if reason is None and self.source.selects:
            count = self.source.picks(self.selection.lam, self.budget.left(self.counts))
            step = Step(self.model, self.generator, self.step, self.selection.lam, count, self.budget)
            rank_corr = self.source.fill(self.sets, step)
            if self._select(count) == 0:
                reason = self.budget.empty_reason(self.counts)
        record["train/final_fit"] = 0
        if self.budget.final_fit_after(reason) and self._final_fit():
            record["train/final_fit"] = len(self.training_set) - record["train/size"]
            reason = None  # one more step adapts on every labelled example, then the budget stops the run
        record["train/added"] = len(self.training_set) - record["train/size"]
        movements = self.budget.movements(self.counts)
        self.recorder.close_step(
            record,
            budget_left=self.budget.left(self.counts),
            movements=movements,
            rank_corr=rank_corr,
            stopped=reason is not None,
        )
        self.stop_reason = reason
        record["stop_reason"] = reason

    def _close(self, record: dict) -> None:
        """Evaluate the step a run stopped on (exhausted, a budget) if it was not, and time the record."""
        if self.stop_reason is not None and not evaluated(record):
            with self.timers.phase("evaluation"):
                self.recorder.evaluate(record, self.model)
        record.update(self.timers.record())
        record["time/wall"] = self.wall_time

    def _select(self, count: int) -> int:
        """Move the chosen candidates into D; the number of candidates taken out of C (asked, for a pool)."""
        sets = self.sets
        if len(sets.candidates) == 0 or count == 0:
            return 0
        c, d = sets.candidates, sets.training
        chosen = self.selection.choose(
            self.model, c.inputs, c.targets, d.inputs, d.targets, self.generator, count=count
        )
        keep = torch.ones(len(c), dtype=torch.bool)
        keep[chosen] = False
        selected = self.source.picked(sets, chosen).of_generation(self.step)
        sets.training = Examples.cat([sets.training, selected])
        sets.candidates = sets.candidates.take(keep.nonzero().flatten())
        return int((~keep).sum())

    def _final_fit_follows(self, reason: str | None) -> bool:
        """Whether a run stopped for ``reason`` goes on for one more step of stopping.final_fit."""
        return self.budget.final_fit_after(reason) and self._final_fit_left()

    def _final_fit_left(self) -> bool:
        """Whether stopping.final_fit has labelled candidates to move into D (it moves them once)."""
        return not self.final_fitted and self.source.labelled and bool(len(self.candidates))

    def _final_fit(self) -> bool:
        """stopping.final_fit: move the labelled candidates still in C into D, once; True if any moved. They keep
        the generation they were bred in."""
        if not self._final_fit_left():
            return False
        self.final_fitted = True
        self.sets.training = Examples.cat([self.training_set, self.candidates])
        self.sets.candidates = self.candidates.empty()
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
    def _record(self, result: AdaptationResult, evaluate: bool = True, full: bool = False) -> dict:
        return self.recorder.record(self, result, full=full, evaluate=evaluate)

    def summary(self) -> dict:
        return self.recorder.summary(self)

    # ------------------------------------------------------------------------- checkpoints
    def state_dict(self) -> dict:
        """Everything needed to continue this run exactly (:func:`selfteach.run.learner_state.learner_state`)."""
        return learner_state(self)

    def load_state_dict(self, state: dict) -> None:
        """Continue from ``state_dict()``. ``self.network``, ``self.model`` and ``self.optimizer`` become new objects:
        re-read them after this call, never keep the old ones."""
        load_learner_state(self, state)
