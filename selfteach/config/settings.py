"""Typed settings of every part of a run: plain dataclasses, the schemas of the Hydra configs.

The library takes these objects (never a DictConfig); ``selfteach.cli`` registers them with
Hydra's ConfigStore so that a misspelled key or a wrong type fails when the config is composed.
Every field carries the rule its values must keep (``selfteach.config.constraints``), which
``selfteach.run.validation`` asks once before a run starts; the rules between fields are in
``selfteach.config.rules``. These dataclasses hold the only defaults: the parts of a run are built
from them and do not check them again.
Greek names follow the paper: λ is ``selection.lam``, ν is ``development.nu``, μ is ``creation.mu``,
ε is ``adaptation.learning_rate`` and η is ``adaptation.momentum``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from numbers import Integral, Real
from typing import Any, Dict, List, Optional

from .constraints import (
    NONE_IS_OFF,
    Boolean,
    Device,
    Interval,
    Mapping,
    Names,
    Options,
    OrNone,
    Sizes,
    Text,
    Vector,
    setting,
)

__all__ = [
    "CodeSettings",
    "TeacherSettings",
    "TaskSettings",
    "NetworkSettings",
    "AdaptationSettings",
    "DevelopmentSettings",
    "SelectionSettings",
    "CommitteeSettings",
    "ReachabilitySettings",
    "CreationSettings",
    "StoppingSettings",
    "LoggingSettings",
    "ExplorationSettings",
    "ExperimentSettings",
    "CODE_KINDS",
    "MAX_UNITS",
    "DTYPE_NAMES",
    "OUTPUT_ACTIVATIONS",
    "INPUTS",
    "INPUT_SCALINGS",
    "TARGET_SCALINGS",
    "SGD_OPTIMIZERS",
    "CONVERGED_OPTIMIZERS",
    "OPTIMIZERS",
    "HISTORY_SIZE",
    "CRITERIA",
    "STRATEGIES",
    "SCORES",
    "REACHABILITY_METHODS",
    "SOURCES",
    "POOLS",
    "SCHEDULES",
    "REPRODUCTIVITIES",
    "GENES",
    "METHODS",
    "LESSONS",
    "POLICIES",
    "GOALS",
    "WEIGHTINGS",
    "WASTED",
    "POSTURES",
    "SEARCHES",
    "GIVE_UPS",
    "NEWTONS",
    "STOP_ATS",
    "ESTIMATES",
]

RVM1_HOME = [0.0, 0.6, -1.2, -math.pi / 2 + 0.6, 0.0]

# The options of every choice: the code that implements them reads them from here.
CODE_KINDS = ("binary", "gray", "thermometer", "real")
DTYPE_NAMES = ("auto", "float32", "float64")
OUTPUT_ACTIVATIONS = ("sigmoid", "identity")
INPUTS = ("code", "coordinates")
INPUT_SCALINGS = ("none", "centred")
TARGET_SCALINGS = ("none", "standard", "pooled")
SGD_OPTIMIZERS = ("sgd", "adam")  # epochs of eq. 8 on autograd
CONVERGED_OPTIMIZERS = ("lbfgs", "lm")  # full batch, run to convergence on the hand-written pass
OPTIMIZERS = SGD_OPTIMIZERS + CONVERGED_OPTIMIZERS
CRITERIA = ("absolute", "relative")
STRATEGIES = ("criticality", "random", "igs")
SCORES = ("deviation", "variance")
REACHABILITY_METHODS = ("knn", "logistic", "shadow")
MAX_REACHABILITY_DEGREE = 4  # the logistic rule's monomials: 210 features in 6 inputs at degree 4
SOURCES = ("genetic", "pool")
POOLS = ("reachable", "box")
SCHEDULES = ("when_needed", "every_step")
REPRODUCTIVITIES = ("general", "class_balanced")
GENES = ("code", "real")
METHODS = ("incremental", "passive")
# Where lessons come from (METHOD.md §12; Zhang 1993 §5's learning types): teacher: the IK teacher labels a
# goal (type 4) | movement: the arm moves by the learner's own answer and the example is where the hand went
# (type 6, no IK) | critic: only the distance from goal to hand is told, and the learner searches the angles
# (type 5, no IK)
LESSONS = ("teacher", "movement", "critic")
# How a movement picks its angles: prediction: the learner's answer for the goal plus exploration noise |
# random: uniform within the joint limits, whatever the goal (motor babbling)
POLICIES = ("prediction", "random")
# Where the goals come from: bred by creation (eq. 11-13) | uniform: drawn at random in the box | paths:
# along straight paths from the home posture's position to targets drawn in the box, at times back home
# (goal babbling's paths, Rolf, Steil & Gienger 2010) | frontier: at most exploration.frontier_step from the
# nearest example of D towards a point drawn in the box (an RRT's extension, LaValle 1998)
GOALS = ("bred", "uniform", "paths", "frontier")
# How adaptation weighs a movement: none | direction_efficiency: goal babbling's w_dir x w_eff (Rolf et al. 2010)
WEIGHTINGS = ("none", "direction_efficiency")
# What a wasted movement (its hand outside the task's domain) says of its goal: keep: nothing (the learner's answer
# was poor; the goal may be bred again) | reject: the goal is rejected as a teacher's unreachable target is (never
# bred again, and creation.reachability learns where movements are wasted)
WASTED = ("keep", "reject")
# Which posture a movement of a redundant arm takes for its pose (METHOD.md §14): free: the net's answer plus
# noise in every joint | home: the noise only where it moves the hand, and the answer pulled towards the home
# posture along the joint movements that leave the hand where it is (the null space of the task's Jacobian)
POSTURES = ("free", "home")
# How a critic's search (lessons=critic) picks its trials: genetic: generations bred in joint space from the
# better half | directed: task-space probes shaped by the net's Jacobian d(angles)/d(goal), whose distances
# locate the hand (trilateration), then a step by the Jacobian to the goal (METHOD.md §12)
SEARCHES = ("genetic", "directed")
# What a goal a critic gave up becomes: reject: never bred again (and creation.reachability's rejection) |
# retry: it may be bred and searched again
GIVE_UPS = ("reject", "retry")
# When the directed search turns to its Newton rounds: stalled: after `patience` trilateration rounds in a row
# without a tenth's progress | unmoved: also at once after a round none of whose probes changed the distance by
# a tenth of the probe (the net has no Jacobian there yet, as early in a run: its probes move nothing)
NEWTONS = ("stalled", "unmoved")
# When the directed search checks the tolerance: round: after a round's trials (its probes, then its step; a
# Newton round's differences, then its step) | trial: after every trial, ending at the first within it
STOP_ATS = ("round", "trial")
# What the directed search learns besides its goals: none | checked: also its trials' hands where its
# trilateration located them (the estimate by the distances and the net's Jacobian), when the round's
# spare equation and the step's miss bound the estimate's error within exploration.estimate_tolerance
ESTIMATES = ("none", "checked")

# Units per coded dimension; integer codes are further capped by the int64 they are read into (62).
MAX_UNITS = 1024
# L-BFGS curvature pairs: adaptation.history_size's default and the committee's fixed history.
HISTORY_SIZE = 20
# torch.manual_seed accepts seeds in this range.
SEED = Interval(Integral, -(2**63), 2**64 - 1)

# The rules that recur.
COUNT = Interval(Integral, 1, None, closed="left")  # at least one
NATURAL = Interval(Integral, 0, None, closed="left")  # 0 or more
POSITIVE = Interval(Real, 0, None, closed="neither")  # > 0
NONNEGATIVE = Interval(Real, 0, None, closed="left")  # >= 0
FRACTION = Interval(Real, 0, 1, closed="left")  # [0, 1)
SWITCH = Boolean()


@dataclass
class CodeSettings:
    """How one kind of value (a coordinate, an angle) maps onto units."""

    kind: str = setting("thermometer", Options(CODE_KINDS))
    units: int = setting(10, Interval(Integral, 1, MAX_UNITS))  # units per dimension
    # grid levels per dimension; None: what the code's units allow
    levels: Optional[int] = setting(None, OrNone(Interval(Integral, 2, None, closed="left")))


@dataclass
class TeacherSettings:
    """The simulated teacher: a URDF whose inverse kinematics labels positions with joint angles."""

    # relative paths are tried against the working dir, then the project
    urdf: str = setting("urdf/rvm1.urdf", Text("a path to a URDF file", path=True))
    end_link: str = setting("tool0", Text("the name of a link of the URDF"))
    root_link: str = setting("", Text("a link name or '' (the URDF's root)", empty=True))
    joints: List[str] = setting(rule=Names("joint"), factory=lambda: ["waist", "shoulder", "elbow", "wrist_pitch"])
    home: List[float] = setting(rule=Vector(), factory=lambda: list(RVM1_HOME))
    tolerance: float = setting(1e-3, POSITIVE)  # metres: a target missed by more is unreachable
    rotation_tolerance: float = setting(1e-2, POSITIVE)  # radians: how far the hand may tilt from straight down
    hand_down: bool = setting(True, SWITCH)  # the RV-M1's rule: the tool axis points straight down
    # A planar arm's rule: the end link's x axis at this angle (radians from +x) in the x-y plane; null: none.
    end_yaw: Optional[float] = setting(None, OrNone(Interval(Real)))
    max_iterations: int = setting(60, COUNT)
    step_size: float = setting(1.0, POSITIVE)
    patience: int = setting(3, COUNT)


@dataclass
class TaskSettings:
    """The task: a workspace box, its codes and its teacher.

    The box has any number of coordinates. An axis whose low equals its high is fixed and no input (a
    planar arm's z): the input code covers the other axes."""

    name: str = "rvm1"
    # Which task class: a built-in kind (ik: an arm from a URDF; spirals: the two-spirals classifier;
    # ball: a smooth function on a ball of any dimension; pose: an arm's flange pose, six joints or
    # more) or the import path of your own class, "package.module:Class" (README "Add your own task");
    # the validator checks it by loading the class.
    kind: str = "ik"
    # The task class's own settings (``make_teacher(params)``); the arm reads ``teacher`` instead.
    params: Dict[str, Any] = setting(rule=Mapping("a mapping of the task's own settings"), factory=dict)
    teacher: TeacherSettings = field(default_factory=TeacherSettings)
    # one low and one high per coordinate of a position (an arm's x, y, z; any number of them)
    workspace_low: List[float] = setting(rule=Vector(), factory=lambda: [0.12, -0.24, 0.0])
    workspace_high: List[float] = setting(rule=Vector(), factory=lambda: [0.36, 0.24, 0.36])
    # false: no grid of all inputs (a box of many coordinates); G and the grid/ metrics are read on the
    # reference set of offgrid_targets examples, which the seed examples are drawn from too
    grid: bool = setting(True, SWITCH)
    input_code: CodeSettings = field(default_factory=lambda: CodeSettings("thermometer", 10))
    output_code: CodeSettings = field(default_factory=lambda: CodeSettings("thermometer", 6))
    offgrid_targets: int = setting(500, NATURAL)  # random reachable off-grid targets for the off-grid errors
    offgrid_seed: int = setting(20231, SEED)


@dataclass
class NetworkSettings:
    """The growing sigmoid MLP."""

    hidden: List[int] = setting(rule=Sizes(), factory=lambda: [1])  # h0, one entry per hidden layer
    max_hidden: int = setting(200, OrNone(COUNT))
    init_scale: float = setting(0.5, NONNEGATIVE)
    new_unit_scale: float = setting(0.1, NONNEGATIVE)
    function_preserving: bool = setting(True, SWITCH)  # new units start with zero outgoing weights
    # auto: float64 with adaptation.optimizer=lbfgs or lm (in float32 its line search stalls), else float32
    dtype: str = setting("auto", Options(DTYPE_NAMES))
    # sigmoid (eq. 4) | identity (linear output units)
    output_activation: str = setting("sigmoid", Options(OUTPUT_ACTIVATIONS))
    # What the net reads (METHOD.md §9, nets/scaling.py), whatever creation breeds: code: the input units
    # (the paper); coordinates: the input code decoded to its position, one input per coded axis over the box.
    inputs: str = setting("code", Options(INPUTS))
    # none: inputs in [0, 1] | centred: mapped to [-1, 1]
    input_scaling: str = setting("none", Options(INPUT_SCALINGS))
    # none: the coded targets | standard: each output unit z-scored on D | pooled: centred per unit on D,
    # divided by one common spread. Refitted on D every phase, predictions mapped back (linear outputs only).
    target_scaling: str = setting("none", Options(TARGET_SCALINGS))
    # The ensemble as the network (METHOD.md §11, nets/ensemble.py): K nets of one shape trained as one
    # batched model (lbfgs or lm only), predicting their mean; growth widens every member. 1: the single net.
    members: int = setting(1, COUNT)
    # members > 1: each member weighs D's examples by its own Poisson(1) counts
    bootstrap: bool = setting(False, SWITCH)


@dataclass
class AdaptationSettings:
    """Training on D: backpropagation with momentum (eq. 6, 8), Adam, or L-BFGS run to convergence."""

    # sgd: eq. 8 | adam: beyond the paper, β1 = η | lbfgs, lm: full batch, to convergence
    optimizer: str = setting("sgd", Options(OPTIMIZERS))
    learning_rate: float = setting(0.1, POSITIVE)  # ε
    momentum: float = setting(0.9, FRACTION)  # η
    batch_size: int = setting(0, NATURAL)  # 1: per pattern as in the paper; 0: full batch; else mini-batches
    # done when every output unit of every training example is this close
    precision: float = setting(0.1, Interval(Real, 0, 1, closed="neither"))
    max_iterations: int = setting(2000, COUNT)  # per adaptation phase: SGD and Adam epochs, L-BFGS and LM iterations
    # the cap of a phase whose net only serves the next creation and selection; the step a run stops on (whose
    # net is read) trains on for max_iterations more. None: every phase may spend max_iterations
    step_iterations: Optional[int] = setting(None, OrNone(COUNT))
    # lbfgs, lm: the fit of the step a run stops on (whose net is read) goes on, L-BFGS or LM started afresh each
    # round, while a round of max_iterations ends short of convergence, for at most this many rounds in all
    final_rounds: int = setting(1, COUNT)
    # with step_iterations: the step whose examples labelled (search/labelled) first reach each multiple of this
    # runs its phase to max_iterations and asks the growth rule for every step since the last such step; only these
    # steps (and the one a run stops on) are evaluated, so every metric reads a converged net. None: off
    full_fit_every: Optional[int] = setting(None, OrNone(COUNT))
    weight_decay: float = setting(0.0, NONNEGATIVE)  # α: adds α·Σ‖W‖² to eq. 6 summed over D (lbfgs, lm)
    rtol: float = setting(
        1.0e-4, POSITIVE
    )  # lbfgs, lm: converged when the objective fell by less than this of itself ...
    check_every: int = setting(25, COUNT)  # ... over this many iterations (also how often precision is tested)
    atol: float = setting(
        1.0e-4, NONNEGATIVE
    )  # lbfgs, lm: also converged once the root mean square unit error is this small
    history_size: int = setting(HISTORY_SIZE, COUNT)  # lbfgs: curvature pairs kept
    # lbfgs, an ensemble: every member its own history, line search and stop over one batched pass
    # (false: one driver over all members' weights, one shared line search; faster, docs/BENCHMARKS.md)
    member_histories: bool = setting(False, SWITCH)
    stop_at_precision: bool = setting(True, SWITCH)  # end the phase once every unit is within `precision` (the paper)


@dataclass
class DevelopmentSettings:
    """Growth of the hidden layer when training stalls (eq. 9)."""

    enabled: bool = setting(True, SWITCH)
    nu: int = setting(5, COUNT)  # ν: units added per development stage
    interval: int = setting(100, COUNT)  # Δt: epochs between development tests
    tolerance: float = setting(1e-6, POSITIVE)  # grow when ΔE_avg falls below this
    layer: int = setting(0, NATURAL)  # which hidden layer grows
    # cap on growths in one adaptation phase; None: no cap. New units start with zero outgoing weights and a
    # slow learner needs many epochs to use them, so a stalled phase can grow again and again before they help.
    max_stages_per_step: Optional[int] = setting(None, OrNone(COUNT))
    # eq. 9 for SGD: absolute (ΔE_avg < tolerance) | relative (ΔE_avg < tolerance·E_avg)
    criterion: str = setting("absolute", Options(CRITERIA))
    # lbfgs: stop growing when the last ν units lowered the converged error by less than this share of it
    min_gain: float = setting(0.0, FRACTION)
    # lbfgs, lm: a phase that spent its iterations (adaptation.max_iterations) with a unit still above the
    # precision grows by ν too, as a converged one does (a slow tail is a stalled net); false: only convergence grows
    after_budget: bool = setting(False, SWITCH)
    # Growth in depth (nets/development.py, METHOD.md §13): a stage widens the top hidden layer by ν until it holds
    # deepen_at units, then inserts a new top layer of new_layer units (function preserving) while the net has
    # fewer than max_layers hidden layers; at max_layers the top widens on to network.max_hidden. None: no depth.
    max_layers: Optional[int] = setting(None, OrNone(COUNT))
    deepen_at: Optional[int] = setting(None, OrNone(COUNT))  # None: network.max_hidden
    new_layer: Optional[int] = setting(None, OrNone(COUNT))  # units of an inserted layer; None: ν


@dataclass
class SelectionSettings:
    """Moves the λ most critical candidates into the training set (eq. 10)."""

    lam: int = setting(5, COUNT)  # λ
    # criticality (eq. 10) | random | igs (greedy sampling, Wu et al. 2019)
    strategy: str = setting("criticality", Options(STRATEGIES))


@dataclass
class CommitteeSettings:
    """Label-free criticality (METHOD.md §5.8): K networks on bootstraps of D estimate eq. 10 before the teacher."""

    # K networks in the committee; 0: off (every child queried before eq. 10 judges it)
    size: int = setting(
        0,
        Interval(
            Integral, 0, None, closed="left", excluded=(1,), why=" (0: off, else >= 2: one network cannot disagree)"
        ),
    )
    # each member fits a bootstrap resample of D (False: all of D, only the weights differ)
    bootstrap: bool = setting(True, SWITCH)
    hidden: int = setting(0, NATURAL)  # hidden units per member; 0: the learner's current first hidden layer
    weight_decay: float = setting(1.0e-4, NONNEGATIVE)  # α of the members' L2 penalty
    max_iter: int = setting(200, COUNT)  # L-BFGS iterations per creation phase (all members at once)
    init_scale: float = setting(0.5, POSITIVE)  # members' initial weights uniform in [-init_scale, init_scale]
    # deviation: members' mean squared distance from the learner's net | variance
    score: str = setting("deviation", Options(SCORES))
    # Children are picked by farthest-first on (distance to known inputs) x (estimate / max)^power:
    # 0 is novelty alone (rvm1_plus); large values follow the estimate alone.
    power: float = setting(1.0, NONNEGATIVE)
    novelty: bool = setting(True, SWITCH)  # False: the `offspring` children of highest estimate, no distances


@dataclass
class ReachabilitySettings:
    """Reachability-aware creation (METHOD.md §5.8): skip children that are probably unreachable before asking."""

    enabled: bool = setting(False, SWITCH)
    # knn: nearest labelled neighbours | logistic: regression on the position's monomials up to `degree` |
    # shadow: knn, and skip what lies behind a rejected position seen from the reachable centroid
    method: str = setting("knn", Options(REACHABILITY_METHODS))
    l2: float = setting(1.0e-3, NONNEGATIVE)  # logistic: L2 penalty on the weights
    # logistic: the features are the position's monomials up to this degree (2: a quadric boundary)
    degree: int = setting(2, Interval(Integral, 1, MAX_REACHABILITY_DEGREE))
    # logistic: True weighs the two classes to equal mass; False weighs every answer the same, so that
    # P(unreachable) is the share of such queries the teacher rejected (threshold and weight mean what they say)
    balanced: bool = setting(True, SWITCH)
    k: int = setting(3, COUNT)  # nearest labelled neighbours (reachable: D and C; unreachable: the rejected queries)
    radius: float = setting(1.0, POSITIVE)  # only neighbours this close count (workspace box scaled to the unit cube)
    # skip a child whose neighbours (knn) or probability (logistic) say more unreachable
    threshold: float = setting(0.3, FRACTION)
    # shadow: degrees around the ray from the reachable centroid through a rejected position
    shadow_angle: float = setting(20.0, Interval(Real, 0, 90, closed="neither"))
    # > 0: a round asks its `offspring` children in sub-batches of this many, each chosen after the
    # teacher's answers to the last; 0: all at once. The rule never leaves fewer children than a
    # (sub-)batch asks for: when it would, the least risky flagged ones are asked after all.
    batch: int = setting(0, NATURAL)
    # > 0: once something was rejected, a child farther than this from every reachable
    # position (unit cube) is flagged as probably unreachable too; 0: off
    trust: float = setting(0.0, NONNEGATIVE)
    # > 0: once something was rejected, a child whose nearest rejected position is nearer
    # than margin x its nearest reachable one is flagged too; 0: off
    margin: float = setting(0.0, NONNEGATIVE)
    # > 0: the children asked are picked farthest-first on distance x P(reachable)^weight, P from the
    # logistic rule fitted to the labelled and rejected positions; 0: distance alone
    weight: float = setting(0.0, NONNEGATIVE)


@dataclass
class CreationSettings:
    """Breeds new candidate inputs from the training set (eq. 11-13, 15)."""

    # genetic: bred from D; pool: the candidates are a fixed pool, the grid
    source: str = setting("genetic", Options(SOURCES))
    # Which grid a pool-based method (source: pool) picks from (METHOD.md §10): reachable, the oracle's pool
    # (it is told which targets the arm can reach, so it never wastes a query); box, every point of the
    # box's grid, where an unreachable pick costs a query and returns no label, as for self-teaching.
    pool: str = setting("reachable", Options(POOLS))
    # A task without a grid (task.grid: false) has no grid to list: its pool is random samples of the box
    # drawn from the run's generator, this many at a time, topped up when fewer than λ are left. box: each
    # sample is asked when picked (a query; wasted where unreachable); reachable, the oracle: the samples
    # are asked as they are drawn, free, and only the answered ones join the pool.
    pool_samples: int = setting(1000, COUNT)
    mu: float = setting(0.05, Interval(Real, 0, 1))  # μ: mutation rate per gene
    offspring: int = setting(
        20, Interval(Integral, 2, None, closed="left")
    )  # children per round (crossover breeds pairs)
    # when_needed (the paper: |C| < λ) | every_step
    schedule: str = setting("when_needed", Options(SCHEDULES))
    # general (eq. 15) | class_balanced (eq. 11/23)
    reproductivity: str = setting("general", Options(REPRODUCTIVITIES))
    max_rounds: int = setting(20, COUNT)  # rounds per creation phase before giving up on refilling C
    # Beyond the paper (docs/REPRODUCTION.md): breed this many children per round and send only the
    # `offspring` of them farthest from every known input to the teacher; 0: send every child.
    brood: int = setting(0, NATURAL)
    # Beyond the paper (METHOD.md §5.8): this many more children per round are random immigrants, the codes
    # of positions drawn uniformly in the box, so the brood is not confined to D's neighbourhood.
    immigrants: int = setting(0, NATURAL)
    # What creation breeds (METHOD.md §5.3): code: the input units themselves (bit strings for a thermometer,
    # binary or Gray input code: crossover and bit flips; real genes for a real input code); real: one
    # real gene per coded coordinate (the position scaled to the box), whole-coordinate crossover and
    # breeder mutation whatever the input code, each child labelled where it lies and fed to the net
    # in the input code (a thermometer codes a position between levels by a fractional unit).
    genes: str = setting("code", Options(GENES))
    # Beyond the paper (METHOD.md §5.8): the brood (children and immigrants) starts in the box shrunk to this
    # share of each coordinate's range about the centroid of the labelled inputs, and widens linearly with
    # the inputs known (labelled and rejected) to the whole box at `widen` of them; 1: the whole box always.
    # Real genes only: the most novel candidates of the whole box are its corners, asked before the
    # reachability rule has seen a rejection.
    start: float = setting(1.0, Interval(Real, 0, 1, closed="right"))
    widen: int = setting(0, NATURAL)  # known inputs at which the start region is the whole box
    # The creation aids: None (programmatic settings only) leaves them unchecked, as off.
    committee: CommitteeSettings = field(default_factory=CommitteeSettings, metadata={NONE_IS_OFF: True})
    reachability: ReachabilitySettings = field(default_factory=ReachabilitySettings, metadata={NONE_IS_OFF: True})


@dataclass
class StoppingSettings:
    """When a run ends: whichever rule is met first."""

    # generalization G on the reachable grid
    target_g: float = setting(0.9, Interval(Real, finite=False, note="G in [0, 1]; above 1 never stops"))
    max_queries: int = setting(800, COUNT)  # examples sent to the teacher
    max_labels: int = setting(1_000_000_000, COUNT)  # examples the teacher labelled (queries less the unreachable ones)
    max_steps: int = setting(300, COUNT)  # selection steps
    # wall clock
    max_seconds: float = setting(285.0, Interval(Real, 0, None, closed="neither", finite=False, note=".inf: no limit"))
    # lessons: a teacher query or a movement of the arm, each one (lessons=teacher: the queries)
    max_movements: int = setting(1_000_000_000, COUNT)
    # Budgets are hard: creation asks only for what max_queries and max_labels have left. With
    # final_fit, a run of bred examples (source: genetic) that a budget stops moves the labelled
    # candidates still in C into D and adapts once more (one more step, at the same labels), so every
    # label paid for is trained on (METHOD.md §10).
    final_fit: bool = setting(False, SWITCH)


@dataclass
class LoggingSettings:
    """What a run writes."""

    tensorboard: bool = setting(True, SWITCH)
    console: bool = setting(True, SWITCH)
    save_model: bool = setting(True, SWITCH)
    checkpoint: bool = setting(True, SWITCH)  # a checkpoint after every selection step, for resume
    figures: bool = setting(True, SWITCH)  # the paper's figures 8-10 as PNG in the run dir and in TensorBoard
    # Grid and off-grid metrics every k selection steps (and always at the step a run stops on);
    # the steps between record NaN for them, and stopping.target_g is tested on evaluated steps only.
    eval_every: int = setting(1, COUNT)
    # mm: evaluated records also hold offgrid/coverage, the share of reference targets the net's answer puts
    # the hand within this distance of (an arm); null: not measured
    coverage_mm: Optional[float] = setting(None, OrNone(POSITIVE))


@dataclass
class ExplorationSettings:
    """How the arm moves when it teaches itself (``lessons: movement`` or ``critic``, METHOD.md §12).

    One section of the config for three consumers, each of which receives only its own fields: how a
    movement is made (:meth:`motion`: the lesson sources' ``Motion``), where goals come from
    (:meth:`goal_settings`: creation) and how a critic searches (:meth:`critic`: ``CriticLessons``)."""

    # radians: the standard deviation of the Gaussian noise added to each predicted joint angle
    noise: float = setting(0.3, NONNEGATIVE)
    # lessons=movement: a noise that shrinks as D grows, linearly from noise with D empty to noise_end radians at
    # noise_shrink examples (and noise_end beyond); null: the noise stays exploration.noise
    noise_end: Optional[float] = setting(None, OrNone(NONNEGATIVE))
    noise_shrink: int = setting(0, NATURAL)
    policy: str = setting("prediction", Options(POLICIES))
    goals: str = setting("bred", Options(GOALS))
    weighting: str = setting("none", Options(WEIGHTINGS))
    wasted: str = setting("keep", Options(WASTED))
    posture: str = setting("free", Options(POSTURES))
    # posture=home: the share (0, 1] of the answer's null-space offset from the home posture that a movement takes back
    posture_pull: float = setting(1.0, Interval(Real, 0, 1, closed="right"))
    # goals=paths: the goals a path takes from one target to the next, and the chance that a path's next
    # target is the home posture's position instead of a new one drawn in the box
    path_steps: int = setting(10, COUNT)
    home_return: float = setting(0.1, FRACTION)
    # goals=frontier: the longest step (metres in task space) from D's nearest example to a goal, so that
    # every goal lies where the net's answer is still close (its first movement misses by a few mm)
    frontier_step: float = setting(0.03, POSITIVE)
    # goals=frontier: a step that shrinks as D grows, linearly from frontier_step with D empty to frontier_end
    # metres at frontier_shrink examples (and frontier_end beyond): far goals spread D over the box early,
    # near ones waste fewer movements once it is covered; null: the step stays frontier_step
    frontier_end: Optional[float] = setting(None, OrNone(POSITIVE))
    frontier_shrink: int = setting(0, NATURAL)
    # lessons=critic: the search for one goal's angles, each trial one movement; the most trials before the goal
    # is given up, and how close (metres) the hand must come
    search: str = setting("directed", Options(SEARCHES))
    trials: int = setting(200, Interval(Integral, 2, None, closed="left"))
    tolerance: float = setting(1e-3, POSITIVE)
    give_up: str = setting("reject", Options(GIVE_UPS))
    # search=genetic: the trials of a generation
    population: int = setting(4, Interval(Integral, 2, None, closed="left"))
    # search=directed: the largest probe (metres in task space, by the net's Jacobian), and the rounds in a row
    # that may fail to shrink the best distance by a tenth before the rest of the trials go to the genetic search
    probe: float = setting(0.02, POSITIVE)
    patience: int = setting(2, COUNT)
    newton: str = setting("stalled", Options(NEWTONS))
    stop_at: str = setting("round", Options(STOP_ATS))
    # search=directed: also learn the trials' located hands (METHOD.md §12), those whose bound is within
    # estimate_tolerance metres: the larger of the round's spare-equation residual and its step's miss, over
    # the round's best distance, times the trial's distance from the located hand plus that distance (RV-M1,
    # docs/REPRODUCTION.md §9)
    estimates: str = setting("none", Options(ESTIMATES))
    estimate_tolerance: float = setting(2e-3, POSITIVE)
    # the examples of D nearest the goal whose angles also start the search (directed: each shifted by the
    # net's Jacobian times the goal's offset from its position); 0: the net's answer alone
    neighbours: int = setting(0, NATURAL)

    def motion(self) -> MotionSettings:
        """The fields of how a movement is made."""
        return MotionSettings(**_fields_of(self, MotionSettings))

    def goal_settings(self) -> GoalSettings:
        """The fields of where creation's goals come from."""
        return GoalSettings(**_fields_of(self, GoalSettings))

    def critic(self) -> CriticSettings:
        """The fields of a critic's search."""
        return CriticSettings(**_fields_of(self, CriticSettings))


def _fields_of(section: Any, view: type) -> dict[str, Any]:
    return {f.name: getattr(section, f.name) for f in fields(view)}


@dataclass(frozen=True)
class MotionSettings:
    """How a movement is made (``exploration.*``): the lesson sources' ``Motion``."""

    noise: float
    noise_end: Optional[float]
    noise_shrink: int
    policy: str
    weighting: str
    wasted: str
    posture: str
    posture_pull: float


@dataclass(frozen=True)
class GoalSettings:
    """Where creation's goals come from (``exploration.*``)."""

    goals: str
    path_steps: int
    home_return: float
    frontier_step: float
    frontier_end: Optional[float]
    frontier_shrink: int


@dataclass(frozen=True)
class CriticSettings:
    """How a critic searches a goal's angles (``exploration.*``)."""

    search: str
    trials: int
    tolerance: float
    give_up: str
    population: int
    probe: float
    patience: int
    newton: str
    stop_at: str
    estimates: str
    estimate_tolerance: float
    neighbours: int


@dataclass
class ExperimentSettings:
    """One run: every part's settings plus seed, device and threads."""

    name: str = "selfteach"
    # incremental (the self-teaching loop) | passive (all grid examples at once)
    method: str = setting("incremental", Options(METHODS))
    seed: int = setting(0, SEED)
    device: str = setting("cpu", Device())
    threads: int = setting(1, NATURAL)  # torch intra-op threads; tiny nets run faster on one
    seed_examples: int = setting(1, COUNT)
    # where lessons come from: teacher (the IK teacher, type 4) | movement (the arm's own movements, type 6)
    lessons: str = setting("teacher", Options(LESSONS))
    exploration: ExplorationSettings = field(default_factory=ExplorationSettings)
    # a run directory to continue from its last checkpoint (the validator checks that it holds one)
    resume: Optional[str] = setting(None, OrNone(Text("a run directory or null", path=True)))
    task: TaskSettings = field(default_factory=TaskSettings)
    network: NetworkSettings = field(default_factory=NetworkSettings)
    adaptation: AdaptationSettings = field(default_factory=AdaptationSettings)
    development: DevelopmentSettings = field(default_factory=DevelopmentSettings)
    selection: SelectionSettings = field(default_factory=SelectionSettings)
    creation: CreationSettings = field(default_factory=CreationSettings)
    stopping: StoppingSettings = field(default_factory=StoppingSettings)
    logging: LoggingSettings = field(default_factory=LoggingSettings)
