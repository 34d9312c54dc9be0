"""The task protocol: every task provides it, and the loop uses nothing else of a task."""

from __future__ import annotations

import pytest

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.cli import compose_settings
from selfteach.tasks.capabilities import CAPABILITIES
from selfteach.tasks.interface import Task, Teacher, missing_members


def _protocol_members(proto: type) -> set[str]:
    return set(getattr(proto, "__annotations__", {})) | {n for n in vars(proto) if not n.startswith("_")}


class _Only:
    """``obj`` seen through ``proto``: any member the protocol does not list raises, naming it."""

    def __init__(self, obj, proto: type, wrap: dict | None = None, more: set[str] | None = None) -> None:
        self._obj, self._members, self._wrap = obj, _protocol_members(proto) | (more or set()), wrap or {}
        self.used: set[str] = set()

    def __getattr__(self, name: str):
        if name not in self._members:
            raise AttributeError(f"the loop used {name!r}, which {type(self._obj).__name__}'s protocol does not list")
        self.used.add(name)
        return self._wrap.get(name) or getattr(self._obj, name)


def _only_task(task, wrap: dict) -> _Only:
    """``task`` seen through the Task protocol and the capabilities it has (and nothing else): the view is
    registered as each capability's type, and lists its members too."""
    capabilities = [c for c in CAPABILITIES if isinstance(task, c)]
    view = type("OnlyTask", (_Only,), {})
    more: set[str] = set()
    for capability in capabilities:
        capability.register(view)
        more |= set().union(*(_protocol_members(c) for c in capability.__mro__ if c in CAPABILITIES))
    return view(task, Task, wrap=wrap, more=more)


# Creation's aids on, so that every part of the loop that touches the task runs: a brood, immigrants, the
# reachability rule in sub-batches with its P(reachable) weight, real genes, class-balanced reproductivity
# where the task has classes.
AIDS = [
    "creation.brood=60",
    "creation.immigrants=10",
    "creation.reachability.enabled=true",
    "creation.reachability.method=logistic",
    "creation.reachability.batch=5",
    "creation.reachability.weight=1.0",
    "adaptation.max_iterations=50",
]


@pytest.mark.parametrize(
    "experiment,extra",
    [
        ("smoke", ["creation.genes=real"]),
        ("planar3", []),  # a fixed axis: positions_of fills it in
        ("spirals", ["task.params.reference_levels=5", "creation.reproductivity=class_balanced"]),
    ],
)
def test_the_loop_uses_only_what_the_task_protocol_lists(experiment, extra):
    """README: "the loop asks of a task only what selfteach.tasks.interface.Task lists". Three selection steps
    and the summary on a task (and teacher) that has nothing else; a member the protocol lacks fails here."""
    settings = compose_settings(
        [f"+experiment={experiment}", "task.input_code.units=4", "task.offgrid_targets=5", *AIDS, *extra]
    )
    settings.stopping.max_steps = 3
    task = build_task(settings)
    assert missing_members(task) == []
    assert isinstance(task, Task) and isinstance(task.teacher, Teacher)
    teacher = _Only(task.teacher, Teacher)
    seen = _only_task(task, {"teacher": teacher})
    learner = build_learner(settings, seen, seed_everything(settings.seed, 1))
    learner.run()
    assert learner.step == 3 and learner.counts.queries > 0
    assert {"label", "space", "offgrid", "metrics", "low", "high", "genomes_to_positions"} <= seen.used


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
