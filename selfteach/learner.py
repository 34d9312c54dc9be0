"""The self-teaching loop: adaptation, development, selection and creation around D and w (METHOD.md §2)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict

import torch

from .config.errors import ConfigError
from .config.ranges import require
from .config.settings import StoppingSettings
from .nets.adaptation import Adaptation, NonFiniteLossError
from .nets.development import Development
from .nets.ensemble import GrowingEnsemble, bootstrap_weights, network_from_state
from .nets.network import GrowingMLP
from .nets.scaling import ScaledNetwork, Scaling
from .search.creation import Creation, CreationCounts
from .search.selection import Selection, criticality
from .tasks.metrics import evaluate, metric_names, spearman
from .tasks.task import Examples, GridTask

__all__ = [
    "SelfTeacher",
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

METHODS = ("incremental", "passive")
SOURCES = ("genetic", "pool")
POOLS = ("reachable", "box")
STOP_REASONS = (
    "target_g",
    "max_queries",
    "max_labels",
    "max_steps",
    "max_seconds",
    "converged",
    "exhausted",
    "interrupted",
    "non_finite",
)
# The stopping rules of StoppingSettings: a run they stopped may be resumed with a larger budget.
BUDGETS = ("target_g", "max_queries", "max_labels", "max_steps", "max_seconds")
# The budgets after which stopping.final_fit trains once more on every labelled example (target_g met
# needs no more training).
FINAL_FIT_AFTER = ("max_queries", "max_labels", "max_steps", "max_seconds")
# Where a run's wall time goes: seconds per phase, kept by the learner (``SelfTeacher.timers``) and
# recorded as ``time/<phase>`` in every step's record and ``time_<phase>`` in the summary. creation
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


class SelfTeacher:
    """A network that creates its own training examples by genetic search and grows when it needs to.

    One selection step s: adapt w on D (growing by ν units when training stalls), measure, stop if a
    rule says so, breed candidates into C when fewer than λ remain (or every step), and move the λ
    most critical candidates into D. ``method='passive'`` trains instead on every reachable grid
    example at once (conventional backprop); ``source='pool'`` takes candidates from the whole
    reachable grid instead of breeding them (selection from a fixed pool).

    The sets: ``training_set`` is D, ``candidates`` C, ``rejected`` the inputs the teacher could not answer.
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
        scaling: Scaling | None = None,
        bootstrap_seed: int | None = None,
    ) -> None:
        for key, value in (
            ("seed_examples", seed_examples),
            ("creation.schedule", schedule),
            ("creation.source", source),
            ("creation.pool", pool),
            ("method", method),
            ("logging.eval_every", eval_every),
        ):
            require(key, value)  # selfteach.config.ranges, as validation checks them
        require("stopping.final_fit", stopping.final_fit)
        if seed_examples > task.space.num_reachable:
            raise ValueError(
                f"seed_examples={seed_examples} exceeds the {task.space.num_reachable} reachable grid examples"
            )
        scaling = scaling or Scaling()
        if scaling.scales_targets and network.output_activation != "identity":
            raise ValueError(
                f"network.target_scaling={scaling.target_scaling} needs linear output units "
                f"(network.output_activation=identity), got {network.output_activation}"
            )
        self.task = task
        self.network = network
        self.adaptation = adaptation
        self.development = development
        self.selection = selection
        self.creation = creation
        self.stopping = stopping
        self.generator = generator
        self.schedule = schedule
        self.source = source
        self.pool = pool
        self.method = method
        self.eval_every = int(eval_every)
        # What the net reads and emits (nets/scaling.py): ``model`` is the net as the loop sees it (input
        # code in, coded targets out); ``network`` the GrowingMLP adaptation trains on the scaled problem.
        self.scaling = scaling
        self.model = ScaledNetwork(network, scaling)
        self.precision = adaptation.precision  # in coded units; adaptation gets it in the net's
        self.optimizer = adaptation.make_optimizer(network)
        # An ensemble's members weigh D's examples by their own Poisson(1) counts (network.bootstrap); None: all 1
        if bootstrap_seed is not None and self.model.members < 2:
            raise ValueError("network.bootstrap needs an ensemble (network.members >= 2)")
        self.bootstrap_seed = bootstrap_seed
        self.counts = CreationCounts()
        self.step = 0
        self.epochs = 0
        self.weight_updates = 0
        self.elapsed = 0.0  # seconds spent in earlier sessions of this run (resume)
        self.timers = {p: 0.0 for p in PHASES}  # seconds per phase, this session and earlier ones
        self.history: list[dict] = []
        self.stop_reason: str | None = None
        self.message: str | None = None  # why a fault (non_finite) stopped the run
        self.rank_corr = math.nan  # Spearman of the committee's estimate against eq. 10, last creation phase
        self.final_fitted = False  # stopping.final_fit has moved C into D (it happens once)
        self._start = time.perf_counter()
        self._init_sets(seed_examples)
        self._check_up_front_budget()

    # ----------------------------------------------------------------------------------- state
    def _init_sets(self, seed_examples: int) -> None:
        space = self.task.space.examples
        if self.method == "passive":
            self.training_set = space
            self.train_generation = torch.zeros(len(space), dtype=torch.long)
            # Every grid point is asked; only the reachable ones come back labelled (as in creation).
            self.counts.queries = self.task.space.num_points
            self.counts.labelled = self.task.space.num_reachable
            self.counts.unreachable = self.task.space.num_points - self.task.space.num_reachable
            self.candidates = space.empty()
            self.candidate_generation = torch.zeros(0, dtype=torch.long)
            self.rejected = space.inputs[:0]
            return
        order = torch.randperm(len(space), generator=self.generator)
        self.training_set = space.take(order[:seed_examples])
        self.train_generation = torch.zeros(seed_examples, dtype=torch.long)
        self.counts.queries = self.counts.labelled = seed_examples
        if self.source == "pool":
            rest = order[seed_examples:].sort().values
            self.candidates = space.take(rest)
            if self.selection.needs_labels:  # eq. 10 needs every candidate's label before selection
                self.counts.queries = self.task.space.num_points
                self.counts.labelled = self.task.space.num_reachable
                self.counts.unreachable = self.task.space.num_points - self.task.space.num_reachable
            elif self.pool == "box":
                # The unreachable grid points join the pool unlabelled (NaN): picking one costs a query.
                self.candidates = Examples.cat([self.candidates, self._unreachable_grid()])
        else:
            self.candidates = space.empty()
        self.candidate_generation = torch.zeros(len(self.candidates), dtype=torch.long)
        self.rejected = space.inputs[:0]

    def _unreachable_grid(self) -> Examples:
        """The grid points the teacher cannot answer, as Examples with NaN values and targets."""
        like = self.task.space.examples
        positions = self.task.grid_positions()[~self.task.space.reachable].to(like.positions.dtype)
        n = positions.shape[0]
        return Examples(
            positions,
            torch.full((n, like.values.shape[1]), math.nan, dtype=like.values.dtype),
            self.task.encode_positions(positions).to(like.inputs.dtype),
            torch.full((n, like.targets.shape[1]), math.nan, dtype=like.targets.dtype),
        )

    def _check_up_front_budget(self) -> None:
        """Methods that label the whole grid before their first step cannot keep a smaller budget: refuse."""
        s, c = self.stopping, self.counts
        for key, spent, budget in (("max_queries", c.queries, s.max_queries), ("max_labels", c.labelled, s.max_labels)):
            if spent > budget:
                what = "passive training" if self.method == "passive" else "selection by eq. 10 from the pool"
                raise ConfigError(
                    [
                        f"stopping.{key}={budget} is below the {spent} {key[4:]} that {what} spends before its "
                        f"first step (it labels the whole grid up front); raise stopping.{key} or pick a method "
                        "that labels as it goes"
                    ],
                    "a budget this method cannot keep",
                )

    def budget_left(self) -> int:
        """Teacher queries the budgets still allow: the fewer of the queries and the labels left."""
        s, c = self.stopping, self.counts
        return max(0, min(s.max_queries - c.queries, s.max_labels - c.labelled))

    @property
    def wall_time(self) -> float:
        return self.elapsed + time.perf_counter() - self._start

    # ------------------------------------------------------------------------------ the loop
    def _create(self) -> None:
        """Creation phase: breed until C holds at least λ candidates, or nothing new can be made."""
        lam = self.selection.lam
        rounds = 0
        every = self.schedule == "every_step"
        # Neither w nor D changes during creation, so the parents' criticality is computed once.
        scores = criticality(self.model, self.training_set.inputs, self.training_set.targets)
        # ... and so is the committee, rebuilt from D every phase from the run's generator (no state
        # across steps: a resumed run draws the same bootstraps and weights).
        estimate, committee, model = None, self.creation.committee, None
        estimated, true = [], []
        self.rank_corr = math.nan
        if committee is not None and self.model.members > 1:
            # The ensemble is the committee (issue 19): its members' disagreement, no second set of nets.
            def estimate(inputs):
                with torch.no_grad():
                    members = self.model.member_outputs(inputs)
                    return committee.disagreement(members, members.mean(dim=0))

        elif (
            committee is not None
            and len(self.training_set) >= 2
            and self.counts.queries < self.stopping.max_queries
            and self.counts.labelled < self.stopping.max_labels
        ):
            features = self.scaling.features
            model = committee.fit(
                features(self.training_set.inputs),
                self.scaling.scale_targets(self.training_set.targets),
                self.generator,
                self.network.hidden_sizes[0],
                identity_output=self.network.output_activation == "identity",
            )

            def estimate(inputs):
                with torch.no_grad():
                    x = features(inputs)
                    return committee.estimate(model, x, self.network(x.to(self.network.dtype)))

        while (len(self.candidates) < lam or (every and rounds == 0)) and rounds < self.creation.max_rounds:
            if self.counts.queries >= self.stopping.max_queries or self.counts.labelled >= self.stopping.max_labels:
                break
            known = torch.cat([self.training_set.inputs, self.candidates.inputs, self.rejected])
            reachable = torch.cat([self.training_set.inputs, self.candidates.inputs])
            new, rejected, counts = self.creation.round(
                self.training_set,
                scores,
                known,
                self.generator,
                estimate=estimate,
                reachable=reachable,
                unreachable=self.rejected,
                limit=self.budget_left(),
            )
            if self.creation.last_estimates is not None and len(new):
                estimated.append(self.creation.last_estimates)
                true.append(criticality(self.model, new.inputs, new.targets))
            self.counts.add(counts)
            self.candidates = Examples.cat([self.candidates, new])
            self.candidate_generation = torch.cat(
                [self.candidate_generation, torch.full((len(new),), self.step, dtype=torch.long)]
            )
            self.rejected = torch.cat([self.rejected, rejected])
            rounds += 1
        if estimated:  # how well the label-free estimate ranked the labelled children (eq. 10's truth)
            self.rank_corr = spearman(torch.cat(estimated), torch.cat(true))

    def _select(self) -> int:
        """Move the chosen candidates into D; the number of candidates taken out of C (asked, for a pool)."""
        if len(self.candidates) == 0:
            return 0
        pays = self.source == "pool" and not self.selection.needs_labels  # only what is picked is asked
        count = min(self.selection.lam, self.budget_left()) if pays else self.selection.lam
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
        if pays:
            answered = torch.isfinite(self.candidates.targets[chosen]).all(dim=1)  # NaN: off the box pool's reach
            self.counts.queries += len(chosen)
            self.counts.labelled += int(answered.sum())
            self.counts.unreachable += int((~answered).sum())
            rejected = self.candidates.inputs[chosen[~answered]].to(self.rejected.dtype)
            self.rejected = torch.cat([self.rejected, rejected])
            chosen = chosen[answered]
        self.training_set = Examples.cat([self.training_set, self.candidates.take(chosen)])
        self.train_generation = torch.cat(
            [self.train_generation, torch.full((len(chosen),), self.step, dtype=torch.long)]
        )
        self.candidates = self.candidates.take(keep.nonzero().flatten())
        self.candidate_generation = self.candidate_generation[keep]
        return int((~keep).sum())

    def _stop_reason(self, record: dict) -> str | None:
        s = self.stopping
        if record["grid/G"] >= s.target_g:
            return "target_g"
        if self.counts.queries >= s.max_queries:
            return "max_queries"
        if self.counts.labelled >= s.max_labels:
            return "max_labels"
        if self.step >= s.max_steps:
            return "max_steps"
        if self.wall_time >= s.max_seconds:
            return "max_seconds"
        return None

    def run_step(self) -> dict:
        """One selection step; returns its metrics (the caller logs them)."""
        if self.stop_reason is not None:
            raise RuntimeError(f"the run has stopped ({self.stop_reason}); no further steps")
        self.step += 1
        dev = self.development if self.method == "incremental" else None
        clock = time.perf_counter()
        inputs, targets = self.training_set.inputs, self.training_set.targets
        if not self.scaling.identity:  # the net's own inputs and targets (nets/scaling.py)
            self.model.refit_targets(targets)
            inputs, targets = self.scaling.features(inputs), self.scaling.scale_targets(targets)
            self.adaptation.precision = self.scaling.precision(self.precision)
        weights = None
        if self.bootstrap_seed is not None:
            weights = bootstrap_weights(self.bootstrap_seed, self.model.members, len(self.training_set))
        try:
            result = self.adaptation.train(self.network, self.optimizer, inputs, targets, dev, example_weights=weights)
        finally:
            clock = self._lap("adaptation", clock)
        self.epochs += result.epochs
        self.weight_updates += result.weight_updates
        record = self._record(result, evaluate=self.step % self.eval_every == 0)
        reason = self._stop_reason(record)
        if reason is None and self.method == "passive" and (result.converged or result.reached) and not result.grown:
            reason = "converged"  # D never changes: a converged phase has nothing left to learn
        if reason is not None and not self._evaluated(record):
            self._evaluate(record)  # the step a run stops on is always evaluated
            reason = self._stop_reason(record) or reason
        clock = self._lap("evaluation", clock)
        self._finish_step(record, reason)
        clock = self._lap("creation", clock)
        if self.stop_reason is not None and not self._evaluated(record):  # exhausted, or the query budget
            self._evaluate(record)
            clock = self._lap("evaluation", clock)
        self._time_record(record)
        self.history.append(record)
        return record

    def _lap(self, phase: str, since: float) -> float:
        """Add the seconds since ``since`` to ``phase``; returns now."""
        now = time.perf_counter()
        self.timers[phase] += now - since
        return now

    def _time_record(self, record: dict) -> None:
        """Cumulative seconds per phase into ``record`` (logging: up to the previous step's callback)."""
        for phase in PHASES:
            record[f"time/{phase}"] = self.timers[phase]
        record["time/wall"] = self.wall_time

    def _finish_step(self, record: dict, reason: str | None) -> None:
        """The second half of a step: creation and selection unless a stopping rule holds."""
        self.rank_corr = math.nan
        if reason is None and self.method == "incremental":
            if self.source == "genetic":
                self._create()
            if self._select() == 0:
                # Creation also stops at the query budget: an empty C then means the budget, not the GA.
                reason = (
                    "max_queries"
                    if self.counts.queries >= self.stopping.max_queries
                    else "max_labels"
                    if self.counts.labelled >= self.stopping.max_labels
                    else "exhausted"
                )
        record["train/final_fit"] = 0
        if reason in FINAL_FIT_AFTER and self._final_fit():
            record["train/final_fit"] = len(self.training_set) - record["train/size"]
            reason = None  # one more step adapts on every labelled example, then the budget stops the run
        record["train/added"] = len(self.training_set) - record["train/size"]
        record["search/budget_left"] = self.budget_left()
        if self.creation.committee is not None:
            record["search/criticality_rank_corr"] = self.rank_corr if reason is None else math.nan
        self.stop_reason = reason
        record["stop_reason"] = reason

    def _final_fit(self) -> bool:
        """stopping.final_fit: move the labelled candidates still in C into D, once; True if any moved.

        Only bred candidates are labelled (a pool's are not, or were all labelled up front)."""
        if not self.stopping.final_fit or self.final_fitted or self.source != "genetic" or not len(self.candidates):
            return False
        self.final_fitted = True
        self.training_set = Examples.cat([self.training_set, self.candidates])
        self.train_generation = torch.cat([self.train_generation, self.candidate_generation])
        self.candidates = self.candidates.take(torch.zeros(0, dtype=torch.long))
        self.candidate_generation = self.candidate_generation[:0]
        return True

    def resume(self) -> bool:
        """Reopen a run restored from a checkpoint under the current stopping rules; True if it goes on.

        The step that hit a budget (``BUDGETS``) skipped creation and selection. If the rules no longer
        stop the run (a larger budget), that half of the step runs now and its record is updated, so a
        run of k steps continued for k more equals a run of 2k steps. A run that ended otherwise
        (``exhausted``) stays stopped.
        """
        if self.stop_reason is None:
            return True
        if self.stop_reason not in BUDGETS or not self.history:
            return False
        record = self.history[-1]
        reason = self._stop_reason(record)
        if reason is not None:
            self.stop_reason = record["stop_reason"] = reason
            return False
        clock = time.perf_counter()
        self._finish_step(record, None)
        self._lap("creation", clock)
        if self.stop_reason is not None and not self._evaluated(record):
            clock = time.perf_counter()
            self._evaluate(record)
            self._lap("evaluation", clock)
        self._time_record(record)
        return self.stop_reason is None

    def run(self, callback: Callable[[dict], None] | None = None) -> dict:
        """Run selection steps until a stopping rule holds; ``callback`` receives each step's metrics."""
        self._start = time.perf_counter()  # time between construction and run() is not the run's
        try:
            while self.stop_reason is None:
                record = self.run_step()
                if callback is not None:
                    clock = time.perf_counter()
                    try:
                        callback(record)
                    finally:
                        self._lap("logging", clock)
        except KeyboardInterrupt:
            self.stop_reason = "interrupted"  # mid-step: the caller may roll back to its last checkpoint
        except NonFiniteLossError as err:
            self.stop_reason = "non_finite"  # the weights are broken: the caller rolls back, never saves them
            self.message = str(err)
        self.elapsed = self.wall_time
        self._start = time.perf_counter()
        return self.summary()

    def _evaluated(self, record: dict) -> bool:
        return not math.isnan(record["grid/G"])

    def _evaluate(self, record: dict) -> None:
        """The grid and off-grid metrics of the current network into ``record``."""
        for prefix, examples in (("grid/", self.task.space.examples), ("offgrid/", self.task.offgrid)):
            for k, v in evaluate(self.model, examples, self.task).items():
                record[prefix + k] = v
        if self.model.members > 1:  # how far the members are apart off the grid: the ensemble's own doubt
            with torch.no_grad():
                members = self.model.member_outputs(self.task.offgrid.inputs)
                record["offgrid/member_spread"] = float(members.var(dim=0, unbiased=False).mean().sqrt())

    def _record(self, result, evaluate: bool = True) -> dict:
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
        if self.creation.committee is not None:  # set by the creation phase; NaN on steps without one
            record["search/criticality_rank_corr"] = math.nan
        if self.model.members > 1:  # an ensemble (issue 19): K, and the members' spread on evaluated steps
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
        return run_summary(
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
            timers=self.timers,
            message=self.message,
        )

    # ------------------------------------------------------------------------- checkpoints
    def state_dict(self) -> dict:
        """Everything needed to continue this run exactly: weights, optimizer, D, C, counters, RNG."""
        return {
            "network": self.network.state(),
            "optimizer": self.optimizer.state_dict(),
            "train": self.training_set.as_dict(),
            "train_generation": self.train_generation,
            "candidates": self.candidates.as_dict(),
            "candidate_generation": self.candidate_generation,
            "rejected": self.rejected,
            "counts": asdict(self.counts),
            "step": self.step,
            "epochs": self.epochs,
            "weight_updates": self.weight_updates,
            "elapsed": self.wall_time,
            "timers": dict(self.timers),
            "history": [dict(r) for r in self.history],  # copies: resume() edits the last record
            "stop_reason": self.stop_reason,
            "message": self.message,
            "final_fitted": self.final_fitted,
            "generator": self.generator.get_state(),
            "scaling": self.scaling.state(),
        }

    def load_state_dict(self, state: dict) -> None:
        """Continue from ``state_dict()``. ``self.network``, ``self.model`` and ``self.optimizer`` become new objects:
        re-read them after this call, never keep the old ones."""
        # The rebuilt network grows from the learner's generator, as the original did.
        self.network = network_from_state(state["network"], generator=self.generator)
        # A fresh optimizer lists the Parameters in the network's order, which is the order the saved
        # one had (growth swaps Parameters in place), so the saved state maps onto the right tensors.
        if "scaling" in state:  # checkpoints before issue 19 have none: the paper's identity
            self.scaling.load_state(state["scaling"])
        self.model = ScaledNetwork(self.network, self.scaling)
        self.optimizer = self.adaptation.make_optimizer(self.network)
        self.optimizer.load_state_dict(state["optimizer"])
        self.training_set = Examples.from_dict(state["train"])
        self.train_generation = state["train_generation"]
        self.candidates = Examples.from_dict(state["candidates"])
        self.candidate_generation = state["candidate_generation"]
        self.rejected = state["rejected"]
        self.counts = CreationCounts(**state["counts"])
        self.step = state["step"]
        self.epochs = state["epochs"]
        self.weight_updates = state["weight_updates"]
        self.elapsed = state["elapsed"]
        self.timers = {p: 0.0 for p in PHASES}
        self.timers.update(state.get("timers", {}))  # checkpoints before the phase timers have none
        self._start = time.perf_counter()
        self.history = [dict(r) for r in state["history"]]
        self.stop_reason = state["stop_reason"]
        self.message = state.get("message")
        self.final_fitted = bool(state.get("final_fitted", False))  # older checkpoints: no final fit yet
        self.generator.set_state(state["generator"])
