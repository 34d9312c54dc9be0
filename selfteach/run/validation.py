"""Checks of a run's settings before anything runs: every problem at once, each naming its key.

``validate_settings`` asks every field's rule (``selfteach.config.ranges``: the rules on the fields of
``selfteach.config.settings``), then the checks that need more than the settings (the task class
``task.kind`` names, the codes it builds, the run directory to resume, the URDF: the file must exist
and parse, the end link must be in it, the joints must be the chain's and the home must fit them),
then every rule between settings (``selfteach.config.rules``), and raises one ``ConfigError`` listing
every problem with its allowed range. The parts of a run check none of this again; those that guard a
caller without settings (``KinematicTeacher``, ``GridTask``) ask the same functions (the field rules by
``ranges.argument_problems``, ``teacher.chain_problems``, the rows' ``workspace_problem`` and
``orientation_problem``).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ..config.errors import ConfigError
from ..config.ranges import FieldCheck, field_problems, params_problems
from ..config.rules import cross_problems, reads_unchecked
from ..config.settings import MAX_UNITS, CodeSettings, ExperimentSettings, TaskSettings, TeacherSettings
from ..tasks.codes import make_code
from ..tasks.rules import RULES
from ..tasks.task import ArmTask, resolve_path, task_class
from .files import CHECKPOINT_FILE

__all__ = ["ConfigError", "validate_settings", "settings_problems", "MAX_GRID_POINTS", "MAX_UNITS"]

# The teacher labels every grid point before the first step (about 1 ms each): a million is minutes.
MAX_GRID_POINTS = 1_000_000

Problems = Iterator[tuple[str, str]]  # (key, what is wrong)


# ------------------------------------------------------------------ checks beyond the settings
def _resume(resume: Any) -> Problems:
    if resume is None:
        return
    if not Path(resume).exists():
        yield "resume", f"no run directory '{resume}'"
    elif Path(resume).is_dir() and not (Path(resume) / CHECKPOINT_FILE).is_file():
        yield "resume", f"'{resume}' holds no {CHECKPOINT_FILE} (was it run with logging.checkpoint=false?)"


def _code(key: str, code: CodeSettings) -> tuple[int | None, list[tuple[str, str]]]:
    """The grid levels per dimension of a code the field rules passed, and what its own limits refuse."""
    try:
        scalar = make_code(code.kind, code.units, code.levels)
    except ValueError as err:  # the code's own limits: 62 bits, levels <= 2**units, real needs levels, ...
        name = str(err).split(" ")[0]
        where = f"{key}.{name}" if name in ("units", "levels") else key
        return None, [(where, f"{code.kind} code with units={code.units}, levels={code.levels}: {err}")]
    return scalar.levels, []


def _codes(s: ExperimentSettings, unchecked: set[str]) -> Problems:
    t = s.task
    for key, code in (("task.input_code", t.input_code), ("task.output_code", t.output_code)):
        if reads_unchecked((key,), unchecked):
            continue
        levels, problems = _code(key, code)
        yield from problems
        if key == "task.input_code" and levels is not None and t.grid is not False:
            box = ("task.workspace_low", "task.workspace_high")
            dims = (
                3
                if reads_unchecked(box, unchecked)
                else max(1, sum(lo < hi for lo, hi in zip(t.workspace_low, t.workspace_high)))
            )
            if levels**dims > MAX_GRID_POINTS:
                yield (
                    key,
                    f"{levels}^{dims} = {levels**dims:,} grid points; at most {MAX_GRID_POINTS:,} "
                    f"(the teacher labels every one before the first step)",
                )


def _teacher(t: TeacherSettings, unchecked: set[str]) -> Problems:
    """Open the teacher's URDF: link, joints and home must fit the chain."""
    if reads_unchecked(("task.teacher.urdf", "task.teacher.end_link", "task.teacher.root_link"), unchecked):
        return
    path = resolve_path(t.urdf)
    if not path.is_file():
        yield "task.teacher.urdf", f"file not found: '{t.urdf}' (tried the working directory and the project root)"
        return
    from ..tasks.teacher import TeacherError, chain_problems, load_serial_chain  # pytorch_kinematics: only then

    try:
        chain = load_serial_chain(path, t.end_link, t.root_link)
    except (TeacherError, OSError, UnicodeDecodeError) as err:
        text = str(err)
        key = (
            "task.teacher.end_link"
            if text.startswith("end link")
            else "task.teacher.root_link"
            if text.startswith("root link")
            else "task.teacher.urdf"
        )
        yield key, text
        return
    joints = None if reads_unchecked(("task.teacher.joints",), unchecked) else list(t.joints)
    home = None if reads_unchecked(("task.teacher.home",), unchecked) else list(t.home)
    for name, text in chain_problems(chain, joints, home, f"the chain '{path.name}' to '{t.end_link}'"):
        yield f"task.teacher.{name}", text


def settings_problems(s: ExperimentSettings) -> list[str]:
    """Every problem of ``s`` as a list of ``key: what is wrong`` lines (empty when it can run)."""
    task_cls, kind_problem = None, None
    if isinstance(s.task, TaskSettings):
        try:
            task_cls = task_class(s.task.kind)
        except ValueError as err:
            kind = s.task.kind
            kind_problem = str(err).removeprefix("task.kind ").removeprefix(f"'{kind}': ")
    is_arm = task_cls is not None and issubclass(task_cls, ArmTask)
    # Only an arm has a teacher of its own (a task class reads task.params instead).
    check: FieldCheck = field_problems(s, skip=() if is_arm else ("task.teacher",))
    problems, unchecked = list(check.problems), set(check.unchecked)
    if kind_problem is not None:
        problems.append(f"task.kind: {kind_problem}")
        unchecked.add("task.kind")
    more: list[tuple[str, str]] = []
    if "resume" not in unchecked:
        more += _resume(s.resume)
    if "task" not in unchecked:
        more += _codes(s, unchecked)
        if is_arm:
            more += _teacher(s.task.teacher, unchecked)
    problems += [f"{key}: {text}" for key, text in more]
    unchecked |= {key for key, _ in more}
    schema = getattr(task_cls, "Params", None)  # the task class's own settings: its task.params
    if schema is not None and not reads_unchecked(("task.params",), unchecked):
        params = params_problems(schema, s.task.params, "task.params.", f"{s.task.kind} task")
        problems += params.problems
        unchecked |= params.unchecked
    return problems + cross_problems(s, task_cls, unchecked, RULES)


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
