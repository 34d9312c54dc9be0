"""A movement's noise that shrinks as D grows (exploration.noise_end, exploration.noise_shrink)."""

from __future__ import annotations

import torch
from test_lessons import tiny_movement

from selfteach.build import build_task
from selfteach.search.counts import CreationCounts
from selfteach.search.lessons import MovementLessons
from selfteach.tasks.task import Examples


def test_the_noise_goes_linearly_from_its_start_to_its_end_and_stays_there():
    s = tiny_movement(1, exploration__noise=0.3, exploration__noise_end=0.1, exploration__noise_shrink=10)
    lessons = MovementLessons(build_task(s), s.exploration.motion())
    assert [round(lessons.motion.noise_at(n), 12) for n in (0, 5, 10, 40)] == [0.3, 0.2, 0.1, 0.1]
    s.exploration.noise_end, s.exploration.noise_shrink = None, 0
    assert MovementLessons(build_task(s), s.exploration.motion()).motion.noise_at(40) == 0.3


def test_a_movement_spreads_the_answer_by_the_noise_of_ds_size(monkeypatch):
    s = tiny_movement(1, exploration__noise=0.3, exploration__noise_end=0.05, exploration__noise_shrink=100)
    task = build_task(s)
    lessons = MovementLessons(task, s.exploration.motion())
    sent = []
    monkeypatch.setattr(
        lessons.motion,
        "move",
        lambda angles, counts: (
            sent.append(angles),
            (task.space.examples.empty(), torch.zeros(len(angles), dtype=torch.bool)),
        )[1],
    )
    centre = ((task.joint_low + task.joint_high) / 2).to(torch.float64)
    # the net's answer for every goal: the middle of the joint ranges, so that the spread is the noise's
    monkeypatch.setattr(lessons.motion, "answers", lambda goals, model: centre.expand(goals.shape[0], -1).clone())
    goals = torch.zeros(4000, len(task.axes), dtype=torch.float64)
    for size in (0, 50, 100, 300):
        known = Examples(
            torch.zeros(size, len(task.axes)),
            torch.zeros(size, 5),
            torch.zeros(size, len(task.axes)),
            torch.zeros(size, 5),
        )
        lessons.ask(goals, CreationCounts(), generator=torch.Generator().manual_seed(0), known=known)
    spread = [float((angles - centre).std()) for angles in sent]
    for measured, expected in zip(spread, (0.3, 0.175, 0.05, 0.05)):
        assert abs(measured - expected) < 0.05 * expected
