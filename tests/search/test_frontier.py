"""Frontier goals (exploration.goals=frontier): a bounded step from D's nearest example towards a point in the box."""

from __future__ import annotations

import torch
from test_lessons import forbid_ik, run_steps, tiny_critic

from selfteach.build import build_task
from selfteach.config.settings import CreationSettings, ExplorationSettings
from selfteach.search.creation import Creation, frontier_goals
from selfteach.search.lessons import CriticLessons


def record_searches(monkeypatch) -> list:
    """A list that fills with (goals, D's positions) of every creation round's critic search."""
    asked = []
    ask = CriticLessons.ask

    def recording(self, goals, counts, *, model=None, generator=None, limit=None, known=None):
        if known is not None:
            asked.append((goals.to(torch.float64), known.positions.to(torch.float64)))
        return ask(self, goals, counts, model=model, generator=generator, limit=limit, known=known)

    monkeypatch.setattr(CriticLessons, "ask", recording)
    return asked


def test_a_frontier_goal_is_one_bounded_step_from_the_nearest_known_position():
    known = torch.tensor([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    targets = torch.tensor([[0.1, 0.0, 0.0], [0.0, 0.5, 0.0], [1.0, 0.3, 0.4], [0.7, 0.0, 0.0]])
    goals = frontier_goals(targets, known, 0.2)
    expected = torch.tensor(
        [
            [0.1, 0.0, 0.0],  # within the step of the origin: the target itself
            [0.0, 0.2, 0.0],  # from the origin, its nearest
            [1.0, 0.12, 0.16],  # from (1, 0, 0), 0.2 along (0, 0.3, 0.4) / 0.5
            [0.8, 0.0, 0.0],  # nearer (1, 0, 0) than the origin: from there
        ],
        dtype=torch.float64,
    )
    assert torch.allclose(goals, expected, atol=1e-12)


def test_a_critic_searches_only_goals_within_the_step_of_d_and_never_asks_the_ik(monkeypatch):
    step = 0.02
    s = tiny_critic(6, exploration__goals="frontier", exploration__frontier_step=step, creation__brood=0)
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    asked = record_searches(monkeypatch)
    learner = run_steps(s, task)
    assert len(asked) >= 5 and learner.counts.labelled > 5
    to_d = torch.cat([torch.cdist(goals, d).min(dim=1).values for goals, d in asked])
    assert float(to_d.max()) <= step + 1e-9
    assert float(to_d.median()) > 0.9 * step  # the box is far larger than the step: most goals go the whole step
    # D grows out of the home posture's corner: later goals lie farther from home
    home = asked[0][1][0]
    first, last = (float((asked[i][0] - home).norm(dim=1).max()) for i in (0, -1))
    assert last > first + step


def test_a_shrinking_step_goes_linearly_from_the_first_step_to_its_end_and_stays_there():
    task = build_task(tiny_critic(1))
    creation = Creation(
        task,
        CreationSettings(),
        goals=ExplorationSettings(
            goals="frontier", frontier_step=0.2, frontier_end=0.02, frontier_shrink=10
        ).goal_settings(),
    )
    assert [round(creation.step_at(n), 12) for n in (0, 5, 10, 40)] == [0.2, 0.11, 0.02, 0.02]
    goals = ExplorationSettings(goals="frontier", frontier_step=0.2).goal_settings()
    assert Creation(task, CreationSettings(), goals=goals).step_at(40) == 0.2


def test_with_a_shrinking_step_every_goal_lies_within_the_step_of_its_round(monkeypatch):
    start, end, shrink = 0.06, 0.01, 4
    s = tiny_critic(
        8,
        exploration__goals="frontier",
        exploration__frontier_step=start,
        exploration__frontier_end=end,
        exploration__frontier_shrink=shrink,
        creation__brood=0,
    )
    task = build_task(s)
    forbid_ik(monkeypatch, task)
    asked = record_searches(monkeypatch)
    run_steps(s, task)
    late = [(goals, d) for goals, d in asked if d.shape[0] >= shrink]
    assert len(late) >= 2 and len(asked) > len(late)  # rounds both while the step shrinks and after
    for goals, d in asked:
        step = start + (end - start) * min(1.0, d.shape[0] / shrink)
        assert float(torch.cdist(goals, d).min(dim=1).values.max()) <= step + 1e-9
    early = torch.cat([torch.cdist(goals, d).min(dim=1).values for goals, d in asked if d.shape[0] < shrink / 2])
    assert float(early.max()) > 2 * end  # the early goals went farther than the end's step allows
