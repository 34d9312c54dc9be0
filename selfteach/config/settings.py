"""Typed settings of every part of a run: plain dataclasses, the schemas of the Hydra configs.

The library takes these objects (never a DictConfig); ``selfteach.cli`` registers them with
Hydra's ConfigStore so that a misspelled key or a wrong type fails when the config is composed.
Greek names follow the paper: λ is ``selection.lam``, ν is ``development.nu``, μ is ``creation.mu``,
ε is ``adaptation.learning_rate`` and η is ``adaptation.momentum``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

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
    "ExperimentSettings",
]

RVM1_HOME = [0.0, 0.6, -1.2, -math.pi / 2 + 0.6, 0.0]


@dataclass
class CodeSettings:
    """How one kind of value (a coordinate, an angle) maps onto units."""

    kind: str = "thermometer"  # binary | gray | thermometer | real
    units: int = 10  # units per dimension
    levels: Optional[int] = None  # grid levels per dimension; None: what the code's units allow


@dataclass
class TeacherSettings:
    """The simulated teacher: a URDF whose inverse kinematics labels positions with joint angles."""

    urdf: str = "urdf/rvm1.urdf"  # relative paths are tried against the working dir, then the project
    end_link: str = "tool0"
    root_link: str = ""
    joints: List[str] = field(default_factory=lambda: ["waist", "shoulder", "elbow", "wrist_pitch"])
    home: List[float] = field(default_factory=lambda: list(RVM1_HOME))
    tolerance: float = 1e-3  # metres: a target missed by more is unreachable
    rotation_tolerance: float = 1e-2  # radians: how far the hand may tilt from straight down
    hand_down: bool = True  # the RV-M1's rule: the tool axis points straight down
    # A planar arm's rule: the end link's x axis at this angle (radians from +x) in the x-y plane; null: none.
    end_yaw: Optional[float] = None
    max_iterations: int = 60
    step_size: float = 1.0
    patience: int = 3


@dataclass
class TaskSettings:
    """The task: a workspace box, its codes and its teacher.

    An axis whose low equals its high is fixed and no input (a planar arm's z): the input code covers
    the other axes."""

    name: str = "rvm1"
    # Which task class: a built-in kind (ik: an arm from a URDF; spirals: the two-spirals classifier) or
    # the import path of your own class, "package.module:Class" (README "Add your own task").
    kind: str = "ik"
    # The task class's own settings (``make_teacher(params)``); the arm reads ``teacher`` instead.
    params: Dict[str, Any] = field(default_factory=dict)
    teacher: TeacherSettings = field(default_factory=TeacherSettings)
    workspace_low: List[float] = field(default_factory=lambda: [0.12, -0.24, 0.0])
    workspace_high: List[float] = field(default_factory=lambda: [0.36, 0.24, 0.36])
    input_code: CodeSettings = field(default_factory=lambda: CodeSettings("thermometer", 10))
    output_code: CodeSettings = field(default_factory=lambda: CodeSettings("thermometer", 6))
    offgrid_targets: int = 500  # random reachable off-grid targets for the off-grid errors
    offgrid_seed: int = 20231


@dataclass
class NetworkSettings:
    """The growing sigmoid MLP."""

    hidden: List[int] = field(default_factory=lambda: [1])  # h0, one entry per hidden layer
    max_hidden: int = 200
    init_scale: float = 0.5
    new_unit_scale: float = 0.1
    function_preserving: bool = True  # new units start with zero outgoing weights
    # auto: float64 with adaptation.optimizer=lbfgs or lm (in float32 its line search stalls), else float32
    dtype: str = "auto"  # auto | float32 | float64
    output_activation: str = "sigmoid"  # sigmoid (eq. 4) | identity (linear output units)
    # What the net reads (issue 19, nets/scaling.py), whatever creation breeds: code: the input units (the
    # paper); coordinates: the input code decoded to its position, one input per coded axis over the box.
    inputs: str = "code"
    input_scaling: str = "none"  # none: inputs in [0, 1] | centred: mapped to [-1, 1]
    # none: the coded targets | standard: each output unit z-scored on D | pooled: centred per unit on D,
    # divided by one common spread. Refitted on D every phase, predictions mapped back (linear outputs only).
    target_scaling: str = "none"
    # The ensemble as the network (issue 19, nets/ensemble.py): K nets of one shape trained as one batched
    # model (lbfgs or lm only), predicting their mean; growth widens every member. 1: the single net.
    members: int = 1
    bootstrap: bool = False  # members > 1: each member weighs D's examples by its own Poisson(1) counts


@dataclass
class AdaptationSettings:
    """Training on D: backpropagation with momentum (eq. 6, 8), Adam, or L-BFGS run to convergence."""

    optimizer: str = "sgd"  # sgd: eq. 8 | adam: beyond the paper, β1 = η | lbfgs, lm: full batch, to convergence
    learning_rate: float = 0.1  # ε
    momentum: float = 0.9  # η
    batch_size: int = 0  # 1: per pattern as in the paper; 0: full batch; else mini-batches
    precision: float = 0.1  # done when every output unit of every training example is this close
    max_epochs: int = 2000  # per selection step (lbfgs, lm: their iterations)
    weight_decay: float = 0.0  # α: adds α·Σ‖W‖² to eq. 6 summed over D (lbfgs, lm)
    rtol: float = 1.0e-4  # lbfgs, lm: converged when the objective fell by less than this of itself ...
    check_every: int = 25  # ... over this many iterations (also how often precision is tested)
    atol: float = 1.0e-4  # lbfgs, lm: also converged once the root mean square unit error is this small
    history_size: int = 20  # lbfgs: curvature pairs kept
    stop_at_precision: bool = True  # end the phase once every unit is within `precision` (the paper)


@dataclass
class DevelopmentSettings:
    """Growth of the hidden layer when training stalls (eq. 9)."""

    enabled: bool = True
    nu: int = 5  # ν: units added per development stage
    interval: int = 100  # Δt: epochs between development tests
    tolerance: float = 1e-6  # grow when ΔE_avg falls below this
    layer: int = 0  # which hidden layer grows
    max_stages_per_step: Optional[int] = None  # cap on growths in one adaptation phase; None: no cap
    criterion: str = "absolute"  # eq. 9 for SGD: absolute (ΔE_avg < tolerance) | relative (ΔE_avg < tolerance·E_avg)
    min_gain: float = 0.0  # lbfgs: stop growing when the last ν units lowered the converged error by less


@dataclass
class SelectionSettings:
    """Moves the λ most critical candidates into the training set (eq. 10)."""

    lam: int = 5  # λ
    strategy: str = "criticality"  # criticality (eq. 10) | random | igs (greedy sampling, Wu et al. 2019)


@dataclass
class CommitteeSettings:
    """Label-free criticality (issue 11): K networks on bootstraps of D estimate eq. 10 before the teacher."""

    size: int = 0  # K networks in the committee; 0: off (every child queried before eq. 10 judges it)
    bootstrap: bool = True  # each member fits a bootstrap resample of D (False: all of D, only the weights differ)
    hidden: int = 0  # hidden units per member; 0: the learner's current first hidden layer
    weight_decay: float = 1.0e-4  # α of the members' L2 penalty
    max_iter: int = 200  # L-BFGS iterations per creation phase (all members at once)
    init_scale: float = 0.5  # members' initial weights uniform in [-init_scale, init_scale]
    score: str = "deviation"  # deviation: members' mean squared distance from the learner's net | variance
    # Children are picked by farthest-first on (distance to known inputs) x (estimate / max)^power:
    # 0 is novelty alone (rvm1_plus); large values follow the estimate alone.
    power: float = 1.0
    novelty: bool = True  # False: the `offspring` children of highest estimate, no distances


@dataclass
class ReachabilitySettings:
    """Reachability-aware creation (issue 11): skip children that are probably unreachable before asking."""

    enabled: bool = False
    # knn: nearest labelled neighbours | logistic: regression on quadratic features of the position |
    # shadow: knn, and skip what lies behind a rejected position seen from the reachable centroid
    method: str = "knn"
    l2: float = 1.0e-3  # logistic: L2 penalty on the weights
    k: int = 3  # nearest labelled neighbours (reachable: D and C; unreachable: the rejected queries)
    radius: float = 1.0  # only neighbours this close count (workspace box scaled to the unit cube)
    threshold: float = 0.3  # skip a child whose neighbours (knn) or probability (logistic) say more unreachable
    shadow_angle: float = 20.0  # shadow: degrees around the ray from the reachable centroid through a rejected position
    # > 0: a round asks its `offspring` children in sub-batches of this many, each chosen after the
    # teacher's answers to the last; 0: all at once. The rule never leaves fewer children than a
    # (sub-)batch asks for: when it would, the least risky flagged ones are asked after all.
    batch: int = 0
    # > 0 (knn, shadow): once something was rejected, a child farther than this from every reachable
    # position (unit cube) is flagged as probably unreachable too; 0: off
    trust: float = 0.0
    # > 0 (knn, shadow): once something was rejected, a child whose nearest rejected position is nearer
    # than margin x its nearest reachable one is flagged too; 0: off
    margin: float = 0.0
    # > 0: the children asked are picked farthest-first on distance x P(reachable)^weight, P from the
    # logistic rule fitted to the labelled and rejected positions; 0: distance alone
    weight: float = 0.0


@dataclass
class CreationSettings:
    """Breeds new candidate inputs from the training set (eq. 11-13, 15)."""

    source: str = "genetic"  # genetic: bred from D; pool: the candidates are a fixed pool, the grid
    # Which grid a pool-based method (source: pool) picks from (issue 20): reachable, the oracle's pool
    # (it is told which targets the arm can reach, so it never wastes a query); box, every point of the
    # box's grid, where an unreachable pick costs a query and returns no label, as for self-teaching.
    pool: str = "reachable"
    mu: float = 0.05  # μ: mutation rate per gene
    offspring: int = 20  # children bred per creation round
    schedule: str = "when_needed"  # when_needed (the paper: |C| < λ) | every_step
    reproductivity: str = "general"  # general (eq. 15) | class_balanced (eq. 11/23)
    max_rounds: int = 20  # rounds per creation phase before giving up on refilling C
    # Beyond the paper (docs/REPRODUCTION.md): breed this many children per round and send only the
    # `offspring` of them farthest from every known input to the teacher; 0: send every child.
    brood: int = 0
    # Beyond the paper (issue 11): this many more children per round are random immigrants, the codes
    # of positions drawn uniformly in the box, so the brood is not confined to D's neighbourhood.
    immigrants: int = 0
    # What creation breeds (issue 12): code: the input units themselves (bit strings for a thermometer,
    # binary or Gray input code: crossover and bit flips; real genes for a real input code); real: one
    # real gene per coded coordinate (the position scaled to the box), whole-coordinate crossover and
    # breeder mutation whatever the input code, each child labelled where it lies and fed to the net
    # in the input code (a thermometer codes a position between levels by a fractional unit).
    genes: str = "code"
    committee: CommitteeSettings = field(default_factory=CommitteeSettings)
    reachability: ReachabilitySettings = field(default_factory=ReachabilitySettings)


@dataclass
class StoppingSettings:
    """When a run ends: whichever rule is met first."""

    target_g: float = 0.9  # generalization G on the reachable grid
    max_queries: int = 800  # examples sent to the teacher
    max_labels: int = 1_000_000_000  # examples the teacher labelled (queries less the unreachable ones)
    max_steps: int = 300  # selection steps
    max_seconds: float = 285.0  # wall clock
    # Budgets are hard: creation asks only for what max_queries and max_labels have left. With
    # final_fit, a run of bred examples (source: genetic) that a budget stops moves the labelled
    # candidates still in C into D and adapts once more (one more step, at the same labels), so every
    # label paid for is trained on (issue 20).
    final_fit: bool = False


@dataclass
class LoggingSettings:
    """What a run writes."""

    tensorboard: bool = True
    console: bool = True
    save_model: bool = True
    checkpoint: bool = True  # a checkpoint after every selection step, for resume
    figures: bool = True  # the paper's figures 8-10 as PNG in the run dir and in TensorBoard
    # Grid and off-grid metrics every k selection steps (and always at the step a run stops on);
    # the steps between record NaN for them, and stopping.target_g is tested on evaluated steps only.
    eval_every: int = 1


@dataclass
class ExperimentSettings:
    """One run: every part's settings plus seed, device and threads."""

    name: str = "selfteach"
    method: str = "incremental"  # incremental (the self-teaching loop) | passive (all grid examples at once)
    seed: int = 0
    device: str = "cpu"
    threads: int = 1  # torch intra-op threads; tiny nets run faster on one
    seed_examples: int = 1
    resume: Optional[str] = None  # a run directory to continue from its last checkpoint
    task: TaskSettings = field(default_factory=TaskSettings)
    network: NetworkSettings = field(default_factory=NetworkSettings)
    adaptation: AdaptationSettings = field(default_factory=AdaptationSettings)
    development: DevelopmentSettings = field(default_factory=DevelopmentSettings)
    selection: SelectionSettings = field(default_factory=SelectionSettings)
    creation: CreationSettings = field(default_factory=CreationSettings)
    stopping: StoppingSettings = field(default_factory=StoppingSettings)
    logging: LoggingSettings = field(default_factory=LoggingSettings)
