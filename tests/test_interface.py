"""The task protocol: IKTask provides every member the loop uses, for both arms."""

from __future__ import annotations

import pytest

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.tasks.interface import Task, Teacher, missing_members


@pytest.mark.parametrize("experiment", ["smoke", "planar3", "spirals"])
def test_every_task_implements_the_task_protocol(experiment):
    task = build_task(
        compose_settings(
            [
                f"+experiment={experiment}",
                "task.input_code.units=4",
                "task.offgrid_targets=5",
                "task.params.reference_levels=5",
            ][: 4 if experiment == "spirals" else 3]
        )
    )
    assert missing_members(task) == []
    assert isinstance(task, Task) and isinstance(task.teacher, Teacher)


def test_a_task_lacking_a_member_is_named():
    task = build_task(compose_settings(["+experiment=smoke", "task.offgrid_targets=5"]))

    members = {n for cls in type(task).__mro__ for n in vars(cls)} | set(vars(task))

    class Partial:  # every member but two, and a teacher that cannot label
        def __init__(self):
            for name in members:
                if name not in ("offgrid", "genomes_to_positions", "teacher") and not name.startswith("_"):
                    setattr(self, name, getattr(task, name))
            self.teacher = type("T", (), {"joints": [], "angle_low": None, "angle_high": None})()

    partial = Partial()
    assert missing_members(partial) == ["genomes_to_positions", "offgrid", "teacher.label"]
    assert not isinstance(partial, Task)
