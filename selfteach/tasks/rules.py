"""The rules between settings that ask what the task offers: its capabilities (:mod:`selfteach.tasks.capabilities`).

Rows of the same table as :data:`selfteach.config.rules.CROSS_RULES`, read by the same function
(``cross_problems``); validation reads :data:`RULES`, these rows first. Each asks the task class's type
(``issubclass``), never an attribute: a part the task lacks is refused before anything runs, by its setting."""

from __future__ import annotations

from ..config.rules import CROSS_RULES, CrossRule
from .capabilities import Categorized, Covering, Differentiable, Movable, Searchable, capabilities_of

__all__ = ["CAPABILITY_RULES", "RULES"]

CAPABILITY_RULES: tuple[CrossRule, ...] = (
    CrossRule(
        "class_balanced needs categories",
        "creation.reproductivity",
        ("creation.reproductivity", "task.kind"),
        lambda s, t: s.creation.reproductivity == "class_balanced" and t is not None and not issubclass(t, Categorized),
        "'class_balanced' (eq. 11) needs a task with categories; the task '{task.kind}' ({task_class.__name__}) "
        "defines none: use 'general' (eq. 15)",
    ),
    CrossRule(
        "movements need an arm",
        "lessons",
        ("lessons", "task.kind"),
        lambda s, t: s.lessons != "teacher" and t is not None and not issubclass(t, Movable),
        "'{lessons}' moves the arm: the task must offer movements (selfteach.tasks.capabilities.Movable: an arm, "
        "task.kind=ik or pose); the task '{task.kind}' ({task_class.__name__}) cannot move",
    ),
    CrossRule(
        "a critic needs a task it can search",
        "lessons",
        ("lessons", "task.kind"),
        lambda s, t: (
            s.lessons == "critic" and t is not None and issubclass(t, Movable) and not issubclass(t, Searchable)
        ),
        "'critic' searches by the distance from the hand's position to the goal: the task '{task.kind}' "
        "({task_class.__name__}) moves, but its coordinates are no position alone (a pose: a distance would mix "
        "metres and radians); use lessons=movement or teacher",
    ),
    CrossRule(
        "the task's own word on its movements",
        "lessons",
        ("lessons", "task"),
        lambda s, t: (
            s.lessons != "teacher"
            and t is not None
            and issubclass(t, Movable)
            and t.movement_problem(s.task) is not None
        ),
        lambda s, t: f"'{s.lessons}' moves the arm, and the task '{s.task.kind}' refuses: {t.movement_problem(s.task)}",
    ),
    CrossRule(
        "a posture rule needs the task's Jacobian",
        "exploration.posture",
        ("exploration.posture", "task.kind"),
        lambda s, t: s.exploration.posture != "free" and t is not None and not issubclass(t, Differentiable),
        lambda s, t: (
            f"posture={s.exploration.posture} moves the arm in the null space of the task's Jacobian; the task "
            f"'{s.task.kind}' ({t.__name__}) offers {', '.join(capabilities_of(t)) or 'no capability'}, not "
            f"Differentiable (selfteach.tasks.capabilities): use posture=free"
        ),
    ),
    CrossRule(
        "coverage needs a task that measures it",
        "logging.coverage_mm",
        ("logging.coverage_mm", "task.kind"),
        lambda s, t: s.logging.coverage_mm is not None and t is not None and not issubclass(t, Covering),
        lambda s, t: (
            f"the share of targets reached within coverage_mm needs a task that measures how far a model's answer "
            f"puts the hand (selfteach.tasks.capabilities.Covering); the task '{s.task.kind}' ({t.__name__}) offers "
            f"{', '.join(capabilities_of(t)) or 'no capability'}: unset logging.coverage_mm"
        ),
    ),
)

# The whole table validation reads: the capabilities first, so a part the task lacks is what a key's problem names.
RULES: tuple[CrossRule, ...] = (*CAPABILITY_RULES, *CROSS_RULES)
