"""The rules between settings, each written once: what one setting allows depends on another.

Every rule names the key it reports under and the settings it reads; ``selfteach.run.validation``
asks it once before a run starts, only when each setting it reads passed its own rule (so a bad value
is reported once, by its own rule). The parts of a run trust what they are given and check none of
these again. The checks that open files (the URDF, the run directory to resume) and that build the
codes stay in ``selfteach.run.validation``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .settings import CONVERGED_OPTIMIZERS, ExperimentSettings, ExplorationSettings

__all__ = ["CrossRule", "CROSS_RULES"]


@dataclass(frozen=True)
class CrossRule:
    """A rule between settings: ``test(settings, task_class)`` says what is wrong under ``key`` (None: nothing).

    ``task_class`` is the class ``task.kind`` names (None when it names none). The rule is asked only
    when every setting in ``reads`` (dotted keys, or whole sections) passed its own rule."""

    name: str
    key: str
    reads: tuple[str, ...]
    test: Callable[[ExperimentSettings, Any], str | None]


def _workspace(s: ExperimentSettings, _task: Any) -> str | None:
    low, high = s.task.workspace_low, s.task.workspace_high
    if len(low) != len(high) or not len(low):
        return f"need one low and one high per coordinate, got {len(low)} lows and {len(high)} highs"
    names = ("x", "y", "z") if len(low) == 3 else [f"x{i + 1}" for i in range(len(low))]
    bad = [f"{axis}: {lo:g} > {hi:g}" for axis, lo, hi in zip(names, low, high) if lo > hi]
    if bad:
        return f"low must be <= high on every axis (equal: a fixed axis, no input), got {', '.join(bad)}"
    if not any(lo < hi for lo, hi in zip(low, high)):
        return f"at least one axis must have low < high (an input), got {list(low)}..{list(high)}"
    return None


def _teacher_orientation(s: ExperimentSettings, _task: Any) -> str | None:
    t = s.task.teacher
    if t.end_yaw is not None and t.hand_down is True:
        return (
            f"hand_down and end_yaw are two orientation rules, set one: got hand_down=true "
            f"and end_yaw={t.end_yaw} (a planar arm: hand_down: false)"
        )
    return None


def _max_hidden(s: ExperimentSettings, _task: Any) -> str | None:
    n = s.network
    if n.max_hidden is not None and n.max_hidden < max(n.hidden):
        return f"must be >= every hidden size {list(n.hidden)}, got {n.max_hidden}"
    return None


def _target_scaling(s: ExperimentSettings, _task: Any) -> str | None:
    n = s.network
    if n.target_scaling != "none" and n.output_activation != "identity":
        return (
            f"standardised targets need linear output units (network.output_activation=identity), "
            f"got {n.target_scaling!r} with {n.output_activation!r}"
        )
    return None


def _full_batch(s: ExperimentSettings, _task: Any) -> str | None:
    a = s.adaptation
    if a.optimizer in CONVERGED_OPTIMIZERS and a.batch_size != 0:
        return f"adaptation.optimizer={a.optimizer} is full batch: must be 0, got {a.batch_size}"
    return None


def _ensemble(s: ExperimentSettings, _task: Any) -> str | None:
    members, optimizer = s.network.members, s.adaptation.optimizer
    if members > 1 and optimizer not in CONVERGED_OPTIMIZERS:
        return (
            f"an ensemble ({members} members) trains as one batched model on the hand-written pass: "
            f"set adaptation.optimizer=lbfgs or lm (got {optimizer})"
        )
    return None


def _bootstrap(s: ExperimentSettings, _task: Any) -> str | None:
    if s.network.bootstrap and s.network.members < 2:
        return "bootstrap weights differ between ensemble members: needs network.members >= 2"
    return None


def _weight_decay(s: ExperimentSettings, _task: Any) -> str | None:
    a = s.adaptation
    if a.weight_decay and a.optimizer not in CONVERGED_OPTIMIZERS:
        return f"is used by adaptation.optimizer=lbfgs or lm only; got {a.weight_decay} with {a.optimizer}"
    return None


def _full_fits(s: ExperimentSettings, _task: Any) -> str | None:
    a = s.adaptation
    if a.full_fit_every is None:
        return None
    if a.optimizer not in CONVERGED_OPTIMIZERS:
        return f"full fits grow the net at convergence: set adaptation.optimizer=lbfgs or lm (got {a.optimizer})"
    if a.step_iterations is None:
        return (
            f"full fits every {a.full_fit_every} labels need capped phases between them: set "
            f"adaptation.step_iterations (without it every phase is a full fit)"
        )
    return None


def _layer(s: ExperimentSettings, _task: Any) -> str | None:
    layer, hidden = s.development.layer, s.network.hidden
    if layer >= len(hidden):
        return f"must index a hidden layer in [0, {len(hidden) - 1}], got {layer}"
    return None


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


def _class_balanced(s: ExperimentSettings, task: Any) -> str | None:
    if (
        s.creation.reproductivity == "class_balanced"
        and task is not None
        and not getattr(task, "has_categories", False)
    ):
        return (
            f"'class_balanced' (eq. 11) needs a task with categories; the task "
            f"'{s.task.kind}' ({task.__name__}) defines none: use 'general' (eq. 15)"
        )
    return None


def _committee_brood(s: ExperimentSettings, _task: Any) -> str | None:
    c = s.creation
    if c.committee.size >= 2 and not c.brood > c.offspring:
        return (
            f"a committee scores a brood: set creation.brood > creation.offspring "
            f"(got brood={c.brood}, offspring={c.offspring})"
        )
    return None


def _real_genes(s: ExperimentSettings, _task: Any) -> str | None:
    kind = s.task.input_code.kind
    if s.creation.genes == "real" and kind not in ("thermometer", "real"):
        return (
            f"'real' labels children where they lie, between grid levels, which a "
            f"{kind} input code cannot code (it rounds to a level): use a "
            f"thermometer or real task.input_code, or genes 'code'"
        )
    return None


def _start_region(s: ExperimentSettings, _task: Any) -> str | None:
    c = s.creation
    if c.start < 1.0 and (c.genes != "real" or c.widen == 0):
        return (
            f"a start region shrinks real genes and widens to the whole box at creation.widen known inputs: "
            f"set creation.genes=real and creation.widen > 0, or creation.start=1 (got genes={c.genes}, "
            f"widen={c.widen})"
        )
    return None


def _movements(s: ExperimentSettings, task: Any) -> str | None:
    if s.lessons == "teacher":
        return None
    if task is not None and not callable(getattr(task, "move", None)):
        return (
            f"'{s.lessons}' moves the arm: the task must say how a movement is made (an arm, task.kind=ik); "
            f"the task '{s.task.kind}' ({task.__name__}) cannot move"
        )
    if s.method != "incremental" or s.creation.source != "genetic":
        return (
            f"'{s.lessons}' makes its examples by moving, goal by goal: needs method=incremental and "
            f"creation.source=genetic (got method={s.method}, creation.source={s.creation.source})"
        )
    if s.creation.reachability.enabled and (s.lessons != "critic" or s.exploration.give_up != "reject"):
        return (
            f"'{s.lessons}' rejects no goal, so creation.reachability has nothing to learn from (a critic's "
            f"given-up goals are its rejections, with exploration.give_up=reject): disable it"
        )
    if s.creation.genes != "real" and s.task.input_code.kind != "real":
        return (
            f"'{s.lessons}' learns where the hand went, between the grid's levels, which bit genes cannot breed "
            f"from: set creation.genes=real or task.input_code.kind=real (got genes={s.creation.genes}, input "
            f"code {s.task.input_code.kind})"
        )
    return None


def _exploration(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if s.lessons == "teacher" and (e.policy, e.goals, e.weighting) != ("prediction", "bred", "none"):
        return (
            f"the exploration settings shape movements: they need lessons=movement (got lessons=teacher with "
            f"policy={e.policy}, goals={e.goals}, weighting={e.weighting})"
        )
    critic = (e.search, e.neighbours, e.give_up, e.newton, e.stop_at)
    if s.lessons != "critic" and critic != ("directed", 0, "reject", "stalled", "round"):
        return (
            f"search, neighbours, give_up, newton and stop_at shape a critic's search for a goal's angles: they "
            f"need lessons=critic (got lessons={s.lessons}, search={e.search}, neighbours={e.neighbours}, "
            f"give_up={e.give_up}, newton={e.newton}, stop_at={e.stop_at})"
        )
    if s.lessons == "critic" and e.weighting != "none":
        return f"weighting={e.weighting} weighs a sequence of movements: it needs lessons=movement, not critic"
    if e.population > e.trials:
        return f"a critic's search needs population <= trials, got population={e.population}, trials={e.trials}"
    return None


def _estimates(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.estimates != "none" and (s.lessons != "critic" or e.search != "directed"):
        return (
            f"estimates={e.estimates} learns the hands a critic's directed search located by trilateration: it "
            f"needs lessons=critic and exploration.search=directed (got lessons={s.lessons}, search={e.search})"
        )
    return None


def _estimate_tolerance(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.estimates == "none" and e.estimate_tolerance != ExplorationSettings.estimate_tolerance:
        return (
            f"estimate_tolerance bounds the located hands a critic learns: it needs exploration.estimates=checked "
            f"(got estimates=none, estimate_tolerance={e.estimate_tolerance:g})"
        )
    return None


def _frontier_step(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.goals != "frontier" and e.frontier_step != ExplorationSettings.frontier_step:
        return (
            f"frontier_step bounds how far a frontier goal lies from D: it needs exploration.goals=frontier "
            f"(got goals={e.goals}, frontier_step={e.frontier_step:g})"
        )
    return None


def _frontier_end(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.frontier_end is not None and (e.goals != "frontier" or e.frontier_shrink == 0):
        return (
            f"frontier_end is where a shrinking frontier step ends: it needs exploration.goals=frontier and "
            f"exploration.frontier_shrink > 0 (got goals={e.goals}, frontier_shrink={e.frontier_shrink})"
        )
    return None


def _frontier_shrink(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.frontier_shrink and e.frontier_end is None:
        return (
            f"frontier_shrink is the examples at which the frontier step reaches exploration.frontier_end: set "
            f"exploration.frontier_end (got frontier_shrink={e.frontier_shrink}, frontier_end=null)"
        )
    return None


def _noise_end(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.noise_end is not None and (s.lessons != "movement" or e.policy != "prediction" or e.noise_shrink == 0):
        return (
            f"noise_end is where a movement's shrinking noise ends: it needs lessons=movement, "
            f"exploration.policy=prediction and exploration.noise_shrink > 0 (got lessons={s.lessons}, "
            f"policy={e.policy}, noise_shrink={e.noise_shrink})"
        )
    return None


def _noise_shrink(s: ExperimentSettings, _task: Any) -> str | None:
    e = s.exploration
    if e.noise_shrink and e.noise_end is None:
        return (
            f"noise_shrink is the examples at which a movement's noise reaches exploration.noise_end: set "
            f"exploration.noise_end (got noise_shrink={e.noise_shrink}, noise_end=null)"
        )
    return None


def _weighting(s: ExperimentSettings, _task: Any) -> str | None:
    if s.exploration.weighting != "none" and s.adaptation.optimizer not in CONVERGED_OPTIMIZERS:
        return (
            f"'{s.exploration.weighting}' weighs examples in adaptation, which L-BFGS and LM do: set "
            f"adaptation.optimizer=lbfgs or lm (got {s.adaptation.optimizer})"
        )
    if s.exploration.weighting != "none" and s.network.bootstrap:
        return "movement weights and an ensemble's bootstrap weights are two weightings: use one"
    return None


def _no_grid(s: ExperimentSettings, _task: Any) -> str | None:
    # Without a grid a pool is random samples of the box (creation.pool_samples): random or greedy picks
    # ask only what they pick, but eq. 10 and passive training would label the whole pool up front, and
    # there is no whole to label.
    up_front = s.creation.source == "pool" and s.selection.strategy == "criticality"
    if s.task.grid is False and (up_front or s.method == "passive"):
        what = "passive training labels" if s.method == "passive" else "selection by eq. 10 from a pool labels"
        return (
            f"without a grid {what} every input before its first step, and a box that cannot be listed has no "
            f"'every': set task.grid: true, or selection.strategy: random or igs (a pool of random samples of "
            f"the box), or creation.source: genetic with method: incremental"
        )
    return None


CROSS_RULES: tuple[CrossRule, ...] = (
    CrossRule(
        "workspace low <= high", "task.workspace_low/high", ("task.workspace_low", "task.workspace_high"), _workspace
    ),
    CrossRule(
        "one orientation rule",
        "task.teacher.end_yaw",
        ("task.teacher.end_yaw", "task.teacher.hand_down"),
        _teacher_orientation,
    ),
    CrossRule("max_hidden >= hidden", "network.max_hidden", ("network.max_hidden", "network.hidden"), _max_hidden),
    CrossRule(
        "target scaling needs identity outputs",
        "network.target_scaling",
        ("network.target_scaling", "network.output_activation"),
        _target_scaling,
    ),
    CrossRule(
        "lbfgs and lm are full batch",
        "adaptation.batch_size",
        ("adaptation.optimizer", "adaptation.batch_size"),
        _full_batch,
    ),
    CrossRule(
        "an ensemble needs lbfgs or lm", "network.members", ("network.members", "adaptation.optimizer"), _ensemble
    ),
    CrossRule(
        "bootstrap needs members >= 2", "network.bootstrap", ("network.bootstrap", "network.members"), _bootstrap
    ),
    CrossRule(
        "weight decay only with lbfgs or lm",
        "adaptation.weight_decay",
        ("adaptation.weight_decay", "adaptation.optimizer"),
        _weight_decay,
    ),
    CrossRule(
        "full fits need capped phases and lbfgs or lm",
        "adaptation.full_fit_every",
        ("adaptation.full_fit_every", "adaptation.step_iterations", "adaptation.optimizer"),
        _full_fits,
    ),
    CrossRule("layer indexes a hidden layer", "development.layer", ("development.layer", "network.hidden"), _layer),
    CrossRule(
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
        "class_balanced needs categories",
        "creation.reproductivity",
        ("creation.reproductivity", "task.kind"),
        _class_balanced,
    ),
    CrossRule(
        "a committee needs brood > offspring",
        "creation.committee.size",
        ("creation.committee.size", "creation.brood", "creation.offspring"),
        _committee_brood,
    ),
    CrossRule(
        "labelling every input up front needs a grid",
        "task.grid",
        ("task.grid", "creation.source", "selection.strategy", "method"),
        _no_grid,
    ),
    CrossRule(
        "real genes need a thermometer or real input code",
        "creation.genes",
        ("creation.genes", "task.input_code.kind"),
        _real_genes,
    ),
    CrossRule(
        "a start region needs real genes and a widening",
        "creation.start",
        ("creation.start", "creation.genes", "creation.widen"),
        _start_region,
    ),
    CrossRule(
        "movements need an arm and the genetic loop",
        "lessons",
        (
            "lessons",
            "task.kind",
            "method",
            "creation.source",
            "creation.reachability",
            "creation.genes",
            "task.input_code",
            "exploration.give_up",
        ),
        _movements,
    ),
    CrossRule(
        "exploration needs movements",
        "exploration",
        ("lessons", "exploration"),
        _exploration,
    ),
    CrossRule(
        "located hands need the directed critic",
        "exploration.estimates",
        ("exploration.estimates", "lessons", "exploration.search"),
        _estimates,
    ),
    CrossRule(
        "an estimate tolerance needs located hands",
        "exploration.estimate_tolerance",
        ("exploration.estimate_tolerance", "exploration.estimates"),
        _estimate_tolerance,
    ),
    CrossRule(
        "a frontier step needs frontier goals",
        "exploration.frontier_step",
        ("exploration.frontier_step", "exploration.goals"),
        _frontier_step,
    ),
    CrossRule(
        "a frontier end needs frontier goals and a shrinking",
        "exploration.frontier_end",
        ("exploration.frontier_end", "exploration.goals", "exploration.frontier_shrink"),
        _frontier_end,
    ),
    CrossRule(
        "a frontier shrinking needs its end",
        "exploration.frontier_shrink",
        ("exploration.frontier_shrink", "exploration.frontier_end"),
        _frontier_shrink,
    ),
    CrossRule(
        "a noise end needs movements and a shrinking",
        "exploration.noise_end",
        ("exploration.noise_end", "lessons", "exploration.policy", "exploration.noise_shrink"),
        _noise_end,
    ),
    CrossRule(
        "a noise shrinking needs its end",
        "exploration.noise_shrink",
        ("exploration.noise_shrink", "exploration.noise_end"),
        _noise_shrink,
    ),
    CrossRule(
        "movement weights need lbfgs or lm",
        "exploration.weighting",
        ("exploration.weighting", "adaptation.optimizer", "network.bootstrap"),
        _weighting,
    ),
)
