"""Checks of a run's settings before anything runs: every problem at once, each naming its key.

``validate_settings`` looks at every field that the parts of a run would reject later (often after
minutes of labelling), and a few they would silently misuse, and raises one ``ConfigError`` listing
them all with their allowed ranges. It also opens the URDF: the file must exist and parse, the end
link must be in it, the joints must be the chain's and the home must fit them.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ..config import ranges
from ..config.errors import ConfigError
from ..config.ranges import RULES, is_int, is_real, problem
from ..config.settings import ExperimentSettings, LoggingSettings
from ..nets.adaptation import CONVERGED_OPTIMIZERS
from ..tasks.codes import CODE_KINDS, make_code
from ..tasks.task import IKTask, resolve_path, task_class
from .files import CHECKPOINT_FILE

__all__ = ["ConfigError", "validate_settings", "settings_problems", "MAX_GRID_POINTS", "MAX_UNITS"]

# The teacher labels every grid point before the first step (about 1 ms each): a million is minutes.
MAX_GRID_POINTS = 1_000_000
# Units per coded dimension; integer codes are further capped by the int64 they are read into (62).
MAX_UNITS = 1024
# torch.manual_seed accepts seeds in this range.
_SEED_RANGE = (-(2**63), 2**64 - 1)


# ------------------------------------------------------------------------------- field checks
class _Checker:
    def __init__(self) -> None:
        self.problems: list[str] = []

    def add(self, key: str, text: str) -> None:
        self.problems.append(f"{key}: {text}")

    # The message text comes from selfteach.config.ranges, which the constructors use too.
    def _put(self, key: str, text: str | None) -> bool:
        if text is not None:
            self.add(key, text)
        return text is None

    def integer(self, key: str, value: Any, low: int | None = None, high: int | None = None) -> bool:
        return self._put(key, ranges.integer(value, low, high))

    def real(
        self,
        key: str,
        value: Any,
        low: float | None = None,
        high: float | None = None,
        low_open: bool = False,
        high_open: bool = False,
    ) -> bool:
        """A finite real in the interval; ``low_open``/``high_open`` exclude the end points."""
        return self._put(key, ranges.real(value, low, high, low_open, high_open))

    def choice(self, key: str, value: Any, options: Iterable[str]) -> bool:
        return self._put(key, ranges.choice(value, tuple(options)))

    def boolean(self, key: str, value: Any) -> None:
        self._put(key, ranges.boolean(value))

    def sizes(self, key: str, value: Any, low: int = 1) -> bool:
        return self._put(key, ranges.sizes(value, low))

    def vector(self, key: str, value: Any, length: int | None = None) -> list[float] | None:
        """A list of finite reals (of ``length`` items when given)."""
        if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
            self.add(key, f"must be a list of {length or ''} numbers, got {value!r}".replace("of  ", "of "))
            return None
        bad = [v for v in value if not (is_real(v) and math.isfinite(v))]
        if bad:
            self.add(key, f"must hold finite numbers only, got {list(value)!r}")
            return None
        if length is not None and len(value) != length:
            self.add(key, f"must have {length} values, got {len(value)}: {list(value)!r}")
            return None
        return [float(v) for v in value]


# ----------------------------------------------------------------------------------- sections
def _check_code(c: _Checker, key: str, code: Any) -> int | None:
    """Check one CodeSettings; return its grid levels per dimension (None when unusable)."""
    kind, units, levels = getattr(code, "kind", None), getattr(code, "units", None), getattr(code, "levels", None)
    if not c.choice(f"{key}.kind", kind, CODE_KINDS):
        return None
    if not c.integer(f"{key}.units", units, 1, MAX_UNITS):
        return None
    if levels is not None and not c.integer(f"{key}.levels", levels, 2):
        return None
    try:
        scalar = make_code(kind, units, levels)
    except ValueError as err:  # the code's own limits: 62 bits, levels <= 2**units, real needs levels, ...
        field = str(err).split(" ")[0]
        c.add(
            f"{key}.{field}" if field in ("units", "levels") else key,
            f"{kind} code with units={units}, levels={levels}: {err}",
        )
        return None
    return scalar.levels


def _check_teacher(c: _Checker, t: Any) -> None:
    """Check the teacher's settings and open its URDF: link, joints and home must fit the chain."""
    for name in ("tolerance", "rotation_tolerance", "step_size"):
        c.real(f"task.teacher.{name}", getattr(t, name, None), 0, low_open=True)
    c.integer("task.teacher.max_iterations", getattr(t, "max_iterations", None), 1)
    c.integer("task.teacher.patience", getattr(t, "patience", None), 1)
    c.boolean("task.teacher.hand_down", getattr(t, "hand_down", None))
    end_yaw = getattr(t, "end_yaw", None)
    if end_yaw is not None and c.real("task.teacher.end_yaw", end_yaw) and getattr(t, "hand_down", None) is True:
        c.add(
            "task.teacher.end_yaw",
            f"hand_down and end_yaw are two orientation rules, set one: got hand_down=true "
            f"and end_yaw={end_yaw} (a planar arm: hand_down: false)",
        )
    joints = getattr(t, "joints", None)
    joints_ok = (
        isinstance(joints, Sequence)
        and not isinstance(joints, str)
        and len(joints) > 0
        and all(isinstance(j, str) for j in joints)
    )
    if not joints_ok:
        c.add("task.teacher.joints", f"must be a non-empty list of joint names, got {joints!r}")
    elif len(set(joints)) != len(joints):
        c.add("task.teacher.joints", f"names a joint twice: {list(joints)!r}")
        joints_ok = False
    home = c.vector("task.teacher.home", getattr(t, "home", None))

    urdf, end_link, root_link = getattr(t, "urdf", None), getattr(t, "end_link", None), getattr(t, "root_link", "")
    if not isinstance(end_link, str) or not end_link:
        c.add("task.teacher.end_link", f"must name a link of the URDF, got {end_link!r}")
        return
    if not isinstance(root_link, str):
        c.add("task.teacher.root_link", f"must be a link name or '' (the URDF's root), got {root_link!r}")
        return
    if not isinstance(urdf, (str, Path)) or not str(urdf):
        c.add("task.teacher.urdf", f"must be a path to a URDF file, got {urdf!r}")
        return
    path = resolve_path(urdf)
    if not path.is_file():
        c.add("task.teacher.urdf", f"file not found: '{urdf}' (tried the working directory and the project root)")
        return
    from ..tasks.teacher import TeacherError, load_serial_chain  # pytorch_kinematics: only when there is a file

    try:
        chain = load_serial_chain(path, end_link, root_link)
    except (TeacherError, OSError, UnicodeDecodeError) as err:
        text = str(err)
        key = (
            "task.teacher.end_link"
            if text.startswith("end link")
            else "task.teacher.root_link"
            if text.startswith("root link")
            else "task.teacher.urdf"
        )
        c.add(key, text)
        return
    names = list(chain.get_joint_parameter_names(exclude_fixed=True))
    if joints_ok:
        unknown = [j for j in joints if j not in names]
        if unknown:
            c.add(
                "task.teacher.joints",
                f"{unknown} are not joints of the chain '{path.name}' to '{end_link}'; its joints are {names}",
            )
    if home is not None:
        if len(home) != len(names):
            c.add(
                "task.teacher.home",
                f"must have one angle per joint of the chain ({len(names)}: {names}), got {len(home)}",
            )
        else:
            low, high = (list(map(float, v)) for v in chain.get_joint_limits())
            beyond = [
                f"{n}={h:g} not in [{lo:g}, {hi:g}]"
                for n, h, lo, hi in zip(names, home, low, high)
                if not lo <= h <= hi
            ]
            if beyond:
                c.add("task.teacher.home", f"puts joints beyond their limits (radians): {', '.join(beyond)}")


def settings_problems(s: ExperimentSettings) -> list[str]:
    """Every problem of ``s`` as a list of ``key: what is wrong`` lines (empty when it can run)."""
    c = _Checker()
    c.integer("seed", s.seed, *_SEED_RANGE)
    c.integer("threads", s.threads, 0)
    if s.resume is not None:
        if not isinstance(s.resume, (str, Path)) or not str(s.resume):
            c.add("resume", f"must be a run directory or null, got {s.resume!r}")
        elif not Path(s.resume).exists():
            c.add("resume", f"no run directory '{s.resume}'")
        elif Path(s.resume).is_dir() and not (Path(s.resume) / CHECKPOINT_FILE).is_file():
            c.add("resume", f"'{s.resume}' holds no {CHECKPOINT_FILE} (was it run with logging.checkpoint=false?)")

    # task
    t = s.task
    low = c.vector("task.workspace_low", t.workspace_low, 3)
    high = c.vector("task.workspace_high", t.workspace_high, 3)
    if low is not None and high is not None:
        bad = [f"{axis}: {lo:g} > {hi:g}" for axis, lo, hi in zip("xyz", low, high) if lo > hi]
        if bad:
            c.add(
                "task.workspace_low/high",
                f"low must be <= high on every axis (equal: a fixed axis, no input), got {', '.join(bad)}",
            )
        elif not any(lo < hi for lo, hi in zip(low, high)):
            c.add("task.workspace_low/high", f"at least one axis must have low < high (an input), got {low}..{high}")
    dims = 3 if low is None or high is None else max(1, sum(lo < hi for lo, hi in zip(low, high)))
    levels = _check_code(c, "task.input_code", t.input_code)
    if levels is not None and levels**dims > MAX_GRID_POINTS:
        c.add(
            "task.input_code",
            f"{levels}^{dims} = {levels**dims:,} grid points; at most {MAX_GRID_POINTS:,} "
            f"(the teacher labels every one before the first step)",
        )
    _check_code(c, "task.output_code", t.output_code)
    c.integer("task.offgrid_targets", t.offgrid_targets, 0)
    c.integer("task.offgrid_seed", t.offgrid_seed, *_SEED_RANGE)
    task_cls = None
    try:
        task_cls = task_class(getattr(t, "kind", "ik"))
    except ValueError as err:
        c.add("task.kind", str(err).removeprefix("task.kind ").removeprefix(f"'{getattr(t, 'kind', '')}': "))
    if not isinstance(getattr(t, "params", {}), Mapping):
        c.add("task.params", f"must be a mapping of the task's own settings, got {t.params!r}")
    if task_cls is not None and issubclass(task_cls, IKTask):  # an arm: its URDF and chain
        _check_teacher(c, t.teacher)
    elif (
        task_cls is not None and hasattr(task_cls, "params_problems") and isinstance(getattr(t, "params", {}), Mapping)
    ):
        for key, text in task_cls.params_problems(dict(t.params)):
            c.add(f"task.params.{key}", text)

    # network
    n = s.network
    hidden = n.hidden
    hidden_ok = c.sizes("network.hidden", hidden)
    if (
        n.max_hidden is not None
        and c.integer("network.max_hidden", n.max_hidden, 1)
        and hidden_ok
        and n.max_hidden < max(hidden)
    ):
        c.add("network.max_hidden", f"must be >= every hidden size {list(hidden)}, got {n.max_hidden}")
    c.boolean("network.function_preserving", n.function_preserving)
    c.choice("network.dtype", getattr(n, "dtype", "float32"), ("auto", "float32", "float64"))
    if getattr(n, "target_scaling", "none") != "none" and n.output_activation != "identity":
        c.add(
            "network.target_scaling",
            f"standardised targets need linear output units (network.output_activation=identity), "
            f"got {n.target_scaling!r} with {n.output_activation!r}",
        )

    # every setting with a range of its own: the table the constructors check too (selfteach.config.ranges)
    for key in RULES:
        if (
            key.startswith(("creation.committee.", "creation.reachability."))
            and ranges.value_of(s, key.rsplit(".", 1)[0]) is None
        ):
            continue  # an aid that is off has no settings to check
        text = problem(key, ranges.value_of(s, key))
        if text is not None:
            c.problems.append(text)

    # adaptation (eq. 8): what depends on more than one setting
    a = s.adaptation
    if a.optimizer in CONVERGED_OPTIMIZERS and a.batch_size != 0:
        c.add(
            "adaptation.batch_size", f"adaptation.optimizer={a.optimizer} is full batch: must be 0, got {a.batch_size}"
        )
    members = s.network.members if is_int(s.network.members) else 1
    if members > 1 and a.optimizer not in CONVERGED_OPTIMIZERS:
        c.add(
            "network.members",
            f"an ensemble ({members} members) trains as one batched model on the hand-written pass: "
            f"set adaptation.optimizer=lbfgs or lm (got {a.optimizer})",
        )
    if s.network.bootstrap is True and members < 2:
        c.add("network.bootstrap", "bootstrap weights differ between ensemble members: needs network.members >= 2")
    if a.weight_decay and a.optimizer not in CONVERGED_OPTIMIZERS:
        c.add(
            "adaptation.weight_decay",
            f"is used by adaptation.optimizer=lbfgs or lm only; got {a.weight_decay} with {a.optimizer}",
        )

    # development (eq. 9)
    d = s.development
    if c.integer("development.layer", d.layer, 0) and hidden_ok and d.layer >= len(hidden):
        c.add("development.layer", f"must index a hidden layer in [0, {len(hidden) - 1}], got {d.layer}")

    # selection (eq. 10) and creation (eq. 11-13, 15)
    cr = s.creation
    if (
        cr.reproductivity == "class_balanced"
        and task_cls is not None
        and not getattr(task_cls, "has_categories", False)
    ):
        c.add(
            "creation.reproductivity",
            f"'class_balanced' (eq. 11) needs a task with categories; the task "
            f"'{t.kind}' ({task_cls.__name__}) defines none: use 'general' (eq. 15)",
        )
    cm = getattr(cr, "committee", None)
    if cm is not None:
        c.boolean("creation.committee.bootstrap", cm.bootstrap)
        c.boolean("creation.committee.novelty", cm.novelty)
        if (
            is_int(cm.size)
            and cm.size >= 2
            and is_int(cr.brood)
            and is_int(cr.offspring)
            and not cr.brood > cr.offspring
        ):
            c.add(
                "creation.committee.size",
                f"a committee scores a brood: set creation.brood > creation.offspring "
                f"(got brood={cr.brood}, offspring={cr.offspring})",
            )
    if getattr(cr, "genes", "code") == "real" and getattr(t.input_code, "kind", None) not in ("thermometer", "real"):
        c.add(
            "creation.genes",
            f"'real' labels children where they lie, between grid levels, which a "
            f"{t.input_code.kind} input code cannot code (it rounds to a level): use a "
            f"thermometer or real task.input_code, or genes 'code'",
        )
    re = getattr(cr, "reachability", None)
    if re is not None:
        c.boolean("creation.reachability.enabled", re.enabled)

    # stopping and logging
    st = s.stopping
    if not (is_real(st.target_g) and not math.isnan(st.target_g)):
        c.add("stopping.target_g", f"must be a number (G in [0, 1]; above 1 never stops), got {st.target_g!r}")
    c.integer("stopping.max_queries", st.max_queries, 1)
    c.integer("stopping.max_labels", st.max_labels, 1)
    c.integer("stopping.max_steps", st.max_steps, 1)
    if not (is_real(st.max_seconds) and st.max_seconds > 0):  # .inf: no wall-clock limit
        c.add("stopping.max_seconds", f"must be a number > 0 (.inf: no limit), got {st.max_seconds!r}")
    for f in dataclasses.fields(LoggingSettings):  # switches, all of them
        if isinstance(f.default, bool):
            c.boolean(f"logging.{f.name}", getattr(s.logging, f.name, None))
    return c.problems


def validate_settings(settings: ExperimentSettings) -> None:
    """Raise ``ConfigError`` listing every problem of ``settings``; return None when the run can start."""
    if not isinstance(settings, ExperimentSettings):
        raise ConfigError([f"settings: expected ExperimentSettings, got {type(settings).__name__}"])
    try:
        problems = settings_problems(settings)
    except AttributeError as err:  # a section replaced by something that is not its dataclass
        raise ConfigError([f"settings: a section is not its settings dataclass ({err})"]) from None
    if problems:
        raise ConfigError(problems)
