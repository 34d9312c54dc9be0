"""The rules between settings, one table: what one setting allows depends on another.

Each row of :data:`CROSS_RULES` names the key it reports under, the settings it reads, the condition
under which they do not go together and what is wrong then; :func:`cross_problems`, the one function
that reads the table, asks every row once before a run starts (``selfteach.run.validation``), only
when each setting it reads passed its own rule (so a bad value is reported once, by its own rule), and
reports under each key the first of its rows that fails. The parts of a run trust what they are given
and check none of these again; a part that guards a caller who builds it without settings asks the
same function a row asks (``workspace_problem``: ``GridTask``; ``orientation_problem``:
``KinematicTeacher``), never a copy of it. The checks that open files (the URDF, the run directory to
resume) and that build the codes stay in ``selfteach.run.validation``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from typing import Any

from .settings import CONVERGED_OPTIMIZERS, ExperimentSettings

__all__ = [
    "CrossRule",
    "CROSS_RULES",
    "cross_problems",
    "reads_unchecked",
    "differs",
    "workspace_problem",
    "orientation_problem",
]

Condition = Callable[[ExperimentSettings, Any], bool]
Message = Callable[[ExperimentSettings, Any], "str | None"]


@dataclass(frozen=True)
class CrossRule:
    """A row of the table: where ``fails(settings, task_class)`` holds, ``message`` says what is wrong under ``key``.

    ``task_class`` is the class ``task.kind`` names (None when it names none). ``message`` is a template
    formatted with the settings' top-level fields by name (``{network.hidden}``, ``{lessons}``,
    ``{exploration.frontier_step:g}``) and ``{task_class.__name__}``; or, where the text is computed, a
    function of (settings, task_class). The row is asked only when every setting in ``reads`` (dotted
    keys, or whole sections) passed its own rule."""

    name: str
    key: str
    reads: tuple[str, ...]
    fails: Condition
    message: str | Message

    def text(self, s: ExperimentSettings, task: Any) -> str:
        """What is wrong, for settings on which the row fails."""
        if callable(self.message):
            return str(self.message(s, task))
        names = {f.name: getattr(s, f.name) for f in dataclasses.fields(s)}
        return self.message.format(**names, task_class=task)


def problem_rule(name: str, key: str, reads: tuple[str, ...], problem: Message) -> CrossRule:
    """A row whose condition and text are one function, ``problem(settings, task_class)`` (None: nothing wrong),
    shared with a part that checks the same for a caller without settings (``workspace_problem``)."""
    return CrossRule(name, key, reads, lambda s, t: problem(s, t) is not None, problem)


def reads_unchecked(reads: Collection[str], unchecked: Collection[str]) -> bool:
    """Whether a setting in ``reads`` (or a section above or below it) is one the field rules could not vouch for."""
    return any(r == u or r.startswith(u + ".") or u.startswith(r + ".") for r in reads for u in unchecked)


def cross_problems(
    s: ExperimentSettings, task: Any, unchecked: Collection[str] = (), rules: Sequence[CrossRule] | None = None
) -> list[str]:
    """``key: what is wrong`` for every key of the table with a failing row (its first), in the table's order.

    ``task`` is the class ``task.kind`` names (None: none); rows that read a key in ``unchecked`` are skipped.
    ``rules``: the table (default :data:`CROSS_RULES`; validation reads ``selfteach.tasks.rules.RULES``, which
    puts the rows that ask a task's capabilities before these)."""
    problems: list[str] = []
    failed: set[str] = set()
    for rule in CROSS_RULES if rules is None else rules:
        if rule.key in failed or reads_unchecked(rule.reads, unchecked):
            continue
        if rule.fails(s, task):
            problems.append(f"{rule.key}: {rule.text(s, task)}")
            failed.add(rule.key)
    return problems


def workspace_problem(low: Any, high: Any) -> str | None:
    """What is wrong with a workspace box of ``low`` and ``high`` corners (None: nothing)."""
    if len(low) != len(high) or not len(low):
        return f"need one low and one high per coordinate, got {len(low)} lows and {len(high)} highs"
    names = ("x", "y", "z") if len(low) == 3 else [f"x{i + 1}" for i in range(len(low))]
    bad = [f"{axis}: {lo:g} > {hi:g}" for axis, lo, hi in zip(names, low, high) if lo > hi]
    if bad:
        return f"low must be <= high on every axis (equal: a fixed axis, no input), got {', '.join(bad)}"
    if not any(lo < hi for lo, hi in zip(low, high)):
        return f"at least one axis must have low < high (an input), got {list(low)}..{list(high)}"
    return None


def orientation_problem(hand_down: Any, end_yaw: float | None) -> str | None:
    """What is wrong with an arm's orientation rule of ``hand_down`` and ``end_yaw`` (None: nothing)."""
    if end_yaw is not None and hand_down:
        return (
            f"hand_down and end_yaw are two orientation rules, set one: got hand_down=true "
            f"and end_yaw={end_yaw} (a planar arm: hand_down: false)"
        )
    return None


def differs(section: Any, names: Collection[str]) -> bool:
    """Whether a field of ``section`` (a settings dataclass) in ``names`` differs from the default its class declares."""
    declared = {f.name: f for f in dataclasses.fields(section)}

    def default(name: str) -> Any:
        f = declared[name]
        if f.default is dataclasses.MISSING and f.default_factory is not dataclasses.MISSING:
            return f.default_factory()
        return f.default

    return any(getattr(section, name) != default(name) for name in names)


def _converged(s: ExperimentSettings) -> bool:
    return s.adaptation.optimizer in CONVERGED_OPTIMIZERS


def _moves(s: ExperimentSettings) -> bool:
    return s.lessons != "teacher"


_NO_GRID = (
    " every input before its first step, and a box that cannot be listed has no 'every': set task.grid: true, "
    "or selection.strategy: random or igs (a pool of random samples of the box), or creation.source: genetic "
    "with method: incremental"
)


def _depth(s: ExperimentSettings, _task: Any) -> str | None:
    d, n = s.development, s.network
    if d.max_layers is None:
        if d.deepen_at is not None or d.new_layer is not None:
            return "deepen_at and new_layer are read only with growth in depth: set development.max_layers"
        return None
    if d.max_layers < len(n.hidden):
        return f"max_layers={d.max_layers} is below the {len(n.hidden)} hidden layers network.hidden starts with"
    if s.adaptation.optimizer not in CONVERGED_OPTIMIZERS:
        return (
            f"growth in depth is for adaptation.optimizer=lbfgs or lm (it keeps no optimizer state), "
            f"got {s.adaptation.optimizer}"
        )
    if d.deepen_at is None and n.max_hidden is None:
        return "growth in depth inserts a layer at development.deepen_at units (else network.max_hidden): set one"
    if d.new_layer is not None and n.max_hidden is not None and d.new_layer > n.max_hidden:
        return f"new_layer={d.new_layer} exceeds network.max_hidden={n.max_hidden}"
    if d.layer != 0:
        return f"with growth in depth the top layer widens: development.layer is unused, leave it at 0 (got {d.layer})"
    return None


_MOVEMENT = (
    "policy",
    "goals",
    "weighting",
    "wasted",
    "posture",
    "posture_pull",
)  # the exploration settings of movements
_CRITIC = ("search", "neighbours", "give_up", "newton", "stop_at")  # those of a critic's search

CROSS_RULES: tuple[CrossRule, ...] = (
    problem_rule(
        "workspace low <= high",
        "task.workspace_low/high",
        ("task.workspace_low", "task.workspace_high"),
        lambda s, t: workspace_problem(s.task.workspace_low, s.task.workspace_high),
    ),
    problem_rule(
        "one orientation rule",
        "task.teacher.end_yaw",
        ("task.teacher.end_yaw", "task.teacher.hand_down"),
        lambda s, t: orientation_problem(s.task.teacher.hand_down, s.task.teacher.end_yaw),
    ),
    CrossRule(
        "max_hidden >= hidden",
        "network.max_hidden",
        ("network.max_hidden", "network.hidden"),
        lambda s, t: s.network.max_hidden is not None and s.network.max_hidden < max(s.network.hidden),
        "must be >= every hidden size {network.hidden}, got {network.max_hidden}",
    ),
    CrossRule(
        "target scaling needs identity outputs",
        "network.target_scaling",
        ("network.target_scaling", "network.output_activation"),
        lambda s, t: s.network.target_scaling != "none" and s.network.output_activation != "identity",
        "standardised targets need linear output units (network.output_activation=identity), "
        "got {network.target_scaling!r} with {network.output_activation!r}",
    ),
    CrossRule(
        "lbfgs and lm are full batch",
        "adaptation.batch_size",
        ("adaptation.optimizer", "adaptation.batch_size"),
        lambda s, t: _converged(s) and s.adaptation.batch_size != 0,
        "adaptation.optimizer={adaptation.optimizer} is full batch: must be 0, got {adaptation.batch_size}",
    ),
    CrossRule(
        "an ensemble needs lbfgs or lm",
        "network.members",
        ("network.members", "adaptation.optimizer"),
        lambda s, t: s.network.members > 1 and not _converged(s),
        "an ensemble ({network.members} members) trains as one batched model on the hand-written pass: "
        "set adaptation.optimizer=lbfgs or lm (got {adaptation.optimizer})",
    ),
    CrossRule(
        "bootstrap needs members >= 2",
        "network.bootstrap",
        ("network.bootstrap", "network.members"),
        lambda s, t: s.network.bootstrap and s.network.members < 2,
        "bootstrap weights differ between ensemble members: needs network.members >= 2",
    ),
    CrossRule(
        "weight decay only with lbfgs or lm",
        "adaptation.weight_decay",
        ("adaptation.weight_decay", "adaptation.optimizer"),
        lambda s, t: bool(s.adaptation.weight_decay) and not _converged(s),
        "is used by adaptation.optimizer=lbfgs or lm only; got {adaptation.weight_decay} with {adaptation.optimizer}",
    ),
    CrossRule(
        "full fits need lbfgs or lm",
        "adaptation.full_fit_every",
        ("adaptation.full_fit_every", "adaptation.optimizer"),
        lambda s, t: s.adaptation.full_fit_every is not None and not _converged(s),
        "full fits grow the net at convergence: set adaptation.optimizer=lbfgs or lm (got {adaptation.optimizer})",
    ),
    CrossRule(
        "final rounds need lbfgs or lm",
        "adaptation.final_rounds",
        ("adaptation.final_rounds", "adaptation.optimizer"),
        lambda s, t: s.adaptation.final_rounds > 1 and not _converged(s),
        "rounds until the last fit converges need an optimiser that converges: set adaptation.optimizer=lbfgs "
        "or lm (got {adaptation.optimizer})",
    ),
    CrossRule(
        "full fits need capped phases",
        "adaptation.full_fit_every",
        ("adaptation.full_fit_every", "adaptation.step_iterations"),
        lambda s, t: s.adaptation.full_fit_every is not None and s.adaptation.step_iterations is None,
        "full fits every {adaptation.full_fit_every} labels need capped phases between them: set "
        "adaptation.step_iterations (without it every phase is a full fit)",
    ),
    CrossRule(
        "layer indexes a hidden layer",
        "development.layer",
        ("development.layer", "network.hidden"),
        lambda s, t: s.development.layer >= len(s.network.hidden),
        lambda s, t: f"must index a hidden layer in [0, {len(s.network.hidden) - 1}], got {s.development.layer}",
    ),
    problem_rule(
        "growth in depth",
        "development.max_layers",
        (
            "development.max_layers",
            "development.deepen_at",
            "development.new_layer",
            "development.layer",
            "network.hidden",
            "network.max_hidden",
            "adaptation.optimizer",
        ),
        _depth,
    ),
    CrossRule(
        "a committee needs brood > offspring",
        "creation.committee.size",
        ("creation.committee.size", "creation.brood", "creation.offspring"),
        lambda s, t: s.creation.committee.size >= 2 and not s.creation.brood > s.creation.offspring,
        "a committee scores a brood: set creation.brood > creation.offspring "
        "(got brood={creation.brood}, offspring={creation.offspring})",
    ),
    # Without a grid a pool is random samples of the box (creation.pool_samples): random or greedy picks
    # ask only what they pick, but eq. 10 and passive training would label the whole pool up front, and
    # there is no whole to label.
    CrossRule(
        "passive training needs a grid",
        "task.grid",
        ("task.grid", "method"),
        lambda s, t: s.task.grid is False and s.method == "passive",
        "without a grid passive training labels" + _NO_GRID,
    ),
    CrossRule(
        "eq. 10 from a pool needs a grid",
        "task.grid",
        ("task.grid", "creation.source", "selection.strategy"),
        lambda s, t: s.task.grid is False and s.creation.source == "pool" and s.selection.strategy == "criticality",
        "without a grid selection by eq. 10 from a pool labels" + _NO_GRID,
    ),
    CrossRule(
        "a task without a grid needs a reference set",
        "task.offgrid_targets",
        ("task.grid", "task.offgrid_targets"),
        lambda s, t: s.task.grid is False and s.task.offgrid_targets < 1,
        "a task without a grid reads G on its reference set: must be >= 1 with task.grid: false, "
        "got {task.offgrid_targets}",
    ),
    CrossRule(
        "real genes need a thermometer or real input code",
        "creation.genes",
        ("creation.genes", "task.input_code.kind"),
        lambda s, t: s.creation.genes == "real" and s.task.input_code.kind not in ("thermometer", "real"),
        "'real' labels children where they lie, between grid levels, which a {task.input_code.kind} input code "
        "cannot code (it rounds to a level): use a thermometer or real task.input_code, or genes 'code'",
    ),
    CrossRule(
        "a start region needs real genes and a widening",
        "creation.start",
        ("creation.start", "creation.genes", "creation.widen"),
        lambda s, t: s.creation.start < 1.0 and (s.creation.genes != "real" or s.creation.widen == 0),
        "a start region shrinks real genes and widens to the whole box at creation.widen known inputs: set "
        "creation.genes=real and creation.widen > 0, or creation.start=1 (got genes={creation.genes}, "
        "widen={creation.widen})",
    ),
    CrossRule(
        "movements need the genetic loop",
        "lessons",
        ("lessons", "method", "creation.source"),
        lambda s, t: _moves(s) and (s.method != "incremental" or s.creation.source != "genetic"),
        "'{lessons}' makes its examples by moving, goal by goal: needs method=incremental and "
        "creation.source=genetic (got method={method}, creation.source={creation.source})",
    ),
    CrossRule(
        "movements reject no goal to learn reachability from",
        "lessons",
        ("lessons", "creation.reachability", "exploration.give_up", "exploration.wasted"),
        lambda s, t: (
            _moves(s)
            and s.creation.reachability.enabled
            and (s.lessons != "critic" or s.exploration.give_up != "reject")
            and (s.lessons != "movement" or s.exploration.wasted != "reject")
        ),
        "'{lessons}' rejects no goal, so creation.reachability has nothing to learn from (a critic's "
        "given-up goals are its rejections, with exploration.give_up=reject; a movement's wasted goals, with "
        "exploration.wasted=reject): disable it",
    ),
    CrossRule(
        "movements need real genes or a real input code",
        "lessons",
        ("lessons", "creation.genes", "task.input_code"),
        lambda s, t: _moves(s) and s.creation.genes != "real" and s.task.input_code.kind != "real",
        "'{lessons}' learns where the hand went, between the grid's levels, which bit genes cannot breed "
        "from: set creation.genes=real or task.input_code.kind=real (got genes={creation.genes}, input "
        "code {task.input_code.kind})",
    ),
    CrossRule(
        "exploration needs movements",
        "exploration",
        ("lessons", *(f"exploration.{name}" for name in _MOVEMENT)),
        lambda s, t: s.lessons == "teacher" and differs(s.exploration, _MOVEMENT),
        "the exploration settings shape movements: they need lessons=movement (got lessons=teacher with "
        "policy={exploration.policy}, goals={exploration.goals}, weighting={exploration.weighting}, "
        "wasted={exploration.wasted}, posture={exploration.posture}, posture_pull={exploration.posture_pull})",
    ),
    CrossRule(
        "a critic's search needs the critic",
        "exploration",
        ("lessons", *(f"exploration.{name}" for name in _CRITIC)),
        lambda s, t: s.lessons != "critic" and differs(s.exploration, _CRITIC),
        "search, neighbours, give_up, newton and stop_at shape a critic's search for a goal's angles: they "
        "need lessons=critic (got lessons={lessons}, search={exploration.search}, neighbours="
        "{exploration.neighbours}, give_up={exploration.give_up}, newton={exploration.newton}, "
        "stop_at={exploration.stop_at})",
    ),
    CrossRule(
        "a critic rejects by its own rule",
        "exploration.wasted",
        ("lessons", "exploration.wasted"),
        lambda s, t: s.lessons == "critic" and s.exploration.wasted != "keep",
        "wasted={exploration.wasted} rejects the goals of wasted movements (lessons=movement); a critic gives up "
        "on a goal by exploration.give_up",
    ),
    CrossRule(
        "motor babbling has no answer to shape",
        "exploration.posture",
        ("exploration.policy", "exploration.posture"),
        lambda s, t: s.exploration.policy == "random" and s.exploration.posture != "free",
        "posture={exploration.posture} shapes the net's answer and its noise; policy=random draws the angles "
        "whatever the net answers (motor babbling): use posture=free or policy=prediction",
    ),
    CrossRule(
        "a pull needs the home posture rule",
        "exploration.posture_pull",
        ("exploration.posture", "exploration.posture_pull"),
        lambda s, t: s.exploration.posture == "free" and s.exploration.posture_pull != 1.0,
        "posture_pull={exploration.posture_pull} is the share of the null-space offset that posture=home takes "
        "back; with posture=free nothing is pulled: set posture=home or leave posture_pull at 1",
    ),
    CrossRule(
        "a critic weighs no movements",
        "exploration",
        ("lessons", "exploration.weighting"),
        lambda s, t: s.lessons == "critic" and s.exploration.weighting != "none",
        "weighting={exploration.weighting} weighs a sequence of movements: it needs lessons=movement, not critic",
    ),
    CrossRule(
        "a critic's generation fits its trials",
        "exploration",
        ("exploration.population", "exploration.trials"),
        lambda s, t: s.exploration.population > s.exploration.trials,
        "a critic's search needs population <= trials, got population={exploration.population}, "
        "trials={exploration.trials}",
    ),
    CrossRule(
        "located hands need the directed critic",
        "exploration.estimates",
        ("exploration.estimates", "lessons", "exploration.search"),
        lambda s, t: (
            s.exploration.estimates != "none" and (s.lessons != "critic" or s.exploration.search != "directed")
        ),
        "estimates={exploration.estimates} learns the hands a critic's directed search located by trilateration: it "
        "needs lessons=critic and exploration.search=directed (got lessons={lessons}, search={exploration.search})",
    ),
    CrossRule(
        "an estimate tolerance needs located hands",
        "exploration.estimate_tolerance",
        ("exploration.estimate_tolerance", "exploration.estimates"),
        lambda s, t: s.exploration.estimates == "none" and differs(s.exploration, ("estimate_tolerance",)),
        "estimate_tolerance bounds the located hands a critic learns: it needs exploration.estimates=checked "
        "(got estimates=none, estimate_tolerance={exploration.estimate_tolerance:g})",
    ),
    CrossRule(
        "a frontier step needs frontier goals",
        "exploration.frontier_step",
        ("exploration.frontier_step", "exploration.goals"),
        lambda s, t: s.exploration.goals != "frontier" and differs(s.exploration, ("frontier_step",)),
        "frontier_step bounds how far a frontier goal lies from D: it needs exploration.goals=frontier "
        "(got goals={exploration.goals}, frontier_step={exploration.frontier_step:g})",
    ),
    CrossRule(
        "a frontier end needs frontier goals and a shrinking",
        "exploration.frontier_end",
        ("exploration.frontier_end", "exploration.goals", "exploration.frontier_shrink"),
        lambda s, t: (
            s.exploration.frontier_end is not None
            and (s.exploration.goals != "frontier" or s.exploration.frontier_shrink == 0)
        ),
        "frontier_end is where a shrinking frontier step ends: it needs exploration.goals=frontier and "
        "exploration.frontier_shrink > 0 (got goals={exploration.goals}, "
        "frontier_shrink={exploration.frontier_shrink})",
    ),
    CrossRule(
        "a frontier shrinking needs its end",
        "exploration.frontier_shrink",
        ("exploration.frontier_shrink", "exploration.frontier_end"),
        lambda s, t: bool(s.exploration.frontier_shrink) and s.exploration.frontier_end is None,
        "frontier_shrink is the examples at which the frontier step reaches exploration.frontier_end: set "
        "exploration.frontier_end (got frontier_shrink={exploration.frontier_shrink}, frontier_end=null)",
    ),
    CrossRule(
        "a noise end needs movements and a shrinking",
        "exploration.noise_end",
        ("exploration.noise_end", "lessons", "exploration.policy", "exploration.noise_shrink"),
        lambda s, t: (
            s.exploration.noise_end is not None
            and (s.lessons != "movement" or s.exploration.policy != "prediction" or s.exploration.noise_shrink == 0)
        ),
        "noise_end is where a movement's shrinking noise ends: it needs lessons=movement, "
        "exploration.policy=prediction and exploration.noise_shrink > 0 (got lessons={lessons}, "
        "policy={exploration.policy}, noise_shrink={exploration.noise_shrink})",
    ),
    CrossRule(
        "a noise shrinking needs its end",
        "exploration.noise_shrink",
        ("exploration.noise_shrink", "exploration.noise_end"),
        lambda s, t: bool(s.exploration.noise_shrink) and s.exploration.noise_end is None,
        "noise_shrink is the examples at which a movement's noise reaches exploration.noise_end: set "
        "exploration.noise_end (got noise_shrink={exploration.noise_shrink}, noise_end=null)",
    ),
    CrossRule(
        "movement weights need lbfgs or lm",
        "exploration.weighting",
        ("exploration.weighting", "adaptation.optimizer"),
        lambda s, t: s.exploration.weighting != "none" and not _converged(s),
        "'{exploration.weighting}' weighs examples in adaptation, which L-BFGS and LM do: set "
        "adaptation.optimizer=lbfgs or lm (got {adaptation.optimizer})",
    ),
    CrossRule(
        "movement weights are not bootstrap weights",
        "exploration.weighting",
        ("exploration.weighting", "network.bootstrap"),
        lambda s, t: s.exploration.weighting != "none" and s.network.bootstrap,
        "movement weights and an ensemble's bootstrap weights are two weightings: use one",
    ),
)
