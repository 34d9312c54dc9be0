"""A critic's search for one goal's angles on the closed-form planar arm (METHOD.md §12): the directed search
reaches the tolerance in a few movements where the genetic search does not, and the net's Jacobian is right."""

from __future__ import annotations

import math

import pytest
import torch
from test_lessons import run_steps, tiny_critic

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.config.settings import ExplorationSettings
from selfteach.search.lessons import CriticLessons

L1, L2 = 0.30, 0.25  # planar3's first two links; the third is held at yaw -π/2 by θ3, 0.10 m straight down


@pytest.fixture(scope="module")
def planar():
    return build_task(compose_settings(["task=planar3", "task.offgrid_targets=5"]))


def critic_of(task, exploration: ExplorationSettings) -> CriticLessons:
    """The critic of ``exploration``'s motion and search settings on ``task``."""
    return CriticLessons(task, exploration.motion(), exploration.critic())


def inverse_jacobian(angles: torch.Tensor, error: float = 0.0) -> torch.Tensor:
    """d(θ1, θ2, θ3)/d(x, y) of planar3 at ``angles`` (3,), closed form; ``error`` rotates and stretches it, as
    a net's imperfect Jacobian would be."""
    t1, t12 = angles[0], angles[0] + angles[1]
    fk = torch.tensor(
        [
            [-L1 * math.sin(t1) - L2 * math.sin(t12), -L2 * math.sin(t12)],
            [L1 * math.cos(t1) + L2 * math.cos(t12), L2 * math.cos(t12)],
        ],
        dtype=torch.float64,
    )
    n = torch.linalg.inv(fk)
    turn = torch.tensor([[math.cos(error), -math.sin(error)], [math.sin(error), math.cos(error)]], dtype=torch.float64)
    n = (1.0 + error) * n @ turn
    return torch.cat([n, -(n[0] + n[1]).unsqueeze(0)])  # θ3 closes the yaw (the arm overwrites it anyway)


def critic_search(task, search: str, trials: int) -> CriticLessons:
    return critic_of(task, ExplorationSettings(search=search, noise=0.1, population=4, trials=trials, tolerance=1e-3))


@pytest.mark.parametrize("error", [0.0, 0.2])
def test_the_directed_search_reaches_a_goal_20_mm_off_within_ten_movements(planar, error):
    target = torch.tensor([0.9, -1.6, 0.0], dtype=torch.float64)
    completed, reached, _ = planar.reach(target.unsqueeze(0))
    goal = reached[0]
    start = completed[0] + torch.tensor([0.05, -0.04, 0.0], dtype=torch.float64)
    lessons = critic_search(planar, "directed", 10)
    off, _ = lessons.critic(goal, start.unsqueeze(0))
    assert 0.015 < float(off[0]) < 0.03  # the start is about 20 mm off
    angles, distance, spent = lessons.search(
        goal, start.unsqueeze(0), torch.Generator().manual_seed(0), 10, inverse_jacobian(completed[0], error)
    )
    assert distance <= 1e-3 and spent <= 10  # two rounds of 3 movements (2 probes, a step) and the start
    assert float((planar.reach(angles.unsqueeze(0))[1][0] - goal).norm()) == pytest.approx(distance, abs=1e-12)
    # the genetic search from the same start, with the same ten movements, does not get there
    genetic = critic_search(planar, "genetic", 10)
    for seed in range(5):
        _, far, used = genetic.search(goal, start.unsqueeze(0), torch.Generator().manual_seed(seed), 10)
        assert far > 1e-3 and used == 10


def test_without_a_jacobian_the_directed_search_falls_back_to_newton_steps(planar):
    """A net that knows nothing yet (a Jacobian of zeros): the quadratic model of the squared distance over the
    joints still finds the goal, in rounds of 2n + n(n-1)/2 + 1 = 6 movements for planar3's two free joints."""
    target = torch.tensor([0.9, -1.6, 0.0], dtype=torch.float64)
    completed, reached, _ = planar.reach(target.unsqueeze(0))
    start = completed[0] + torch.tensor([0.05, -0.04, 0.0], dtype=torch.float64)
    lessons = critic_search(planar, "directed", 40)
    _, distance, spent = lessons.search(
        reached[0], start.unsqueeze(0), torch.Generator().manual_seed(0), 40, torch.zeros(3, 2, dtype=torch.float64)
    )
    assert distance <= 1e-3 and spent <= 1 + 2 * 2 + 4 * 6  # the start, the failed rounds, at most 4 Newton rounds


def test_the_nets_jacobian_is_its_answers_derivative_through_the_codes_and_scaling():
    s = tiny_critic(3)
    task = build_task(s)
    learner = run_steps(s, task)
    lessons, model = learner.creation.lessons, learner.model  # the net as the loop sees it: codes in and out
    low, high = task.low.to(torch.float64), task.high.to(torch.float64)
    # goals the net has learned (its answers lie within the joints' ranges, which the output code clamps), off the walls
    known = learner.training_set.positions.to(torch.float64)
    goals = known[((known > low + 2e-3) & (known < high - 2e-3)).all(dim=1)][:3]
    # off the grid's levels, where the input code snaps a value to its level (autograd would see a step there;
    # the differences are 1 mm wide and do not)
    goals = goals + 3.7e-4
    assert goals.shape[0] == 3
    jacobians = lessons.jacobians(goals, model)
    for goal, jacobian in zip(goals, jacobians):
        g = goal.clone().requires_grad_(True)
        angles = task.decode_angles(model(task.encode_positions(g.unsqueeze(0))))[0]
        rows = [torch.autograd.grad(angles[j], g, retain_graph=True)[0] for j in range(angles.shape[0])]
        exact = torch.stack(rows).to(torch.float64)[:, lessons.axes]
        assert float(exact.abs().max()) > 0.1  # a net that has learned something: its answer moves with the goal
        assert torch.allclose(jacobian, exact, rtol=1e-2, atol=1e-3 * float(exact.abs().max()))
    # at the box's wall the code clamps the goal: the difference is one-sided, into the box
    wall = goals[:1].clone()
    wall[0, 1] = high[1]
    inside = wall.clone()
    inside[0, 1] -= 1e-3
    step = lessons.motion.answers(wall, model) - lessons.motion.answers(inside, model)
    assert torch.allclose(lessons.jacobians(wall, model)[0][:, 1], step[0] / 1e-3, rtol=1e-9)


def test_a_round_whose_probes_move_nothing_turns_to_newton_at_once(planar):
    """newton=unmoved: a Jacobian of zeros moves nothing, so after one round (2 probes, a step) Newton's rounds
    begin, one round (3 movements) sooner than after patience=2 stalled rounds, and from the same posture."""
    target = torch.tensor([0.9, -1.6, 0.0], dtype=torch.float64)
    completed, reached, _ = planar.reach(target.unsqueeze(0))
    start = completed[0] + torch.tensor([0.05, -0.04, 0.0], dtype=torch.float64)
    found = {}
    for newton in ("stalled", "unmoved"):
        lessons = critic_of(planar, ExplorationSettings(trials=40, tolerance=1e-3, newton=newton))
        for name, jacobian in (("none", torch.zeros(3, 2, dtype=torch.float64)), ("exact", inverse_jacobian(start))):
            found[newton, name] = lessons.search(
                reached[0], start.unsqueeze(0), torch.Generator().manual_seed(0), 40, jacobian
            )
    (q_stalled, d_stalled, n_stalled), (q_unmoved, d_unmoved, n_unmoved) = (
        found["stalled", "none"],
        found["unmoved", "none"],
    )
    assert d_unmoved <= 1e-3 and n_unmoved == n_stalled - 3
    assert torch.equal(q_unmoved, q_stalled) and d_unmoved == d_stalled
    # where the Jacobian moves the hand, nothing changes
    assert found["unmoved", "exact"][2] == found["stalled", "exact"][2]
    assert torch.equal(found["unmoved", "exact"][0], found["stalled", "exact"][0])


def test_stopping_at_the_first_trial_within_the_tolerance_makes_no_trial_after_it(planar, monkeypatch):
    """stop_at=trial: the search ends at the first movement within the tolerance, a probe included (moved in
    order), where stop_at=round moves the rest of the round first; otherwise the two are the same search."""
    moved = []  # the distances of every trial simulated, in order
    critic = CriticLessons.critic

    def recording(self, goal, angles):
        dist, done = critic(self, goal, angles)
        moved.extend(dist.tolist())
        return dist, done

    monkeypatch.setattr(CriticLessons, "critic", recording)
    spent = {"round": [], "trial": []}
    draw = torch.Generator().manual_seed(1)
    targets = torch.tensor([0.9, -1.6, 0.0], dtype=torch.float64) + 0.1 * torch.randn(12, 3, generator=draw)
    completed, reached, _ = planar.reach(targets)
    starts = completed + 0.01 * torch.randn(12, 3, generator=draw, dtype=torch.float64)
    for stop_at in spent:
        lessons = critic_of(planar, ExplorationSettings(trials=40, tolerance=3e-3, stop_at=stop_at))
        for i, start in enumerate(starts):
            moved.clear()
            _, distance, n = lessons.search(
                reached[i], start.unsqueeze(0), torch.Generator().manual_seed(i), 40, inverse_jacobian(start, 0.3)
            )
            assert distance <= 3e-3
            if stop_at == "round":
                assert n == len(moved)
            else:  # a batch of probes is simulated at once; what follows the first within the tolerance is not counted
                assert all(d > 3e-3 for d in moved[: n - 1]) and moved[n - 1] == distance
            spent[stop_at].append(n)
    assert all(t <= r for t, r in zip(spent["trial"], spent["round"])), spent
    assert sum(spent["trial"]) < sum(spent["round"])


# a linear "arm" on planar3's box: the hand at CENTRE + P·(θ1, θ2, θ3), so a Jacobian N moves it by exactly P·N·u
P = torch.tensor([[0.3, 0.1, 0.0], [-0.05, 0.25, 0.0]], dtype=torch.float64)  # metres per radian; θ3 moves nothing
CENTRE = torch.tensor([0.25, 0.0, 0.0], dtype=torch.float64)


def linear_hands(angles: torch.Tensor) -> torch.Tensor:
    hands = CENTRE.expand(angles.shape[0], 3).clone()
    hands[:, :2] += angles @ P.T
    return hands


def linear_critic(goal: torch.Tensor, angles: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    return (linear_hands(angles) - goal).norm(dim=1), angles


def jacobian_moving_by(a: torch.Tensor) -> torch.Tensor:
    """The N (3 joints, 2 axes) with P·N = ``a``: a task-space step u moves the linear arm's hand by a·u."""
    return torch.cat([torch.linalg.solve(P[:, :2], a.to(torch.float64)), torch.zeros(1, 2, dtype=torch.float64)])


def located_errors(planar, a: torch.Tensor, tolerance: float, goals: int = 10) -> list[tuple[float, float]]:
    """(true error, bound) of every hand the directed search located on the linear arm, for ``goals`` goals
    12-30 mm off the start, with the arm moved by a·u for a task-space step u."""
    lessons = critic_of(
        planar, ExplorationSettings(trials=40, tolerance=1e-3, estimates="checked", estimate_tolerance=tolerance)
    )
    lessons.critic = linear_critic
    found = []
    for i in range(goals):
        draw = torch.Generator().manual_seed(i)
        start = 0.1 * torch.randn(3, generator=draw, dtype=torch.float64)
        goal = linear_hands(start.unsqueeze(0))[0] + torch.tensor([0.012, -0.009, 0.0], dtype=torch.float64) * (
            1 + i / 5
        )
        lessons.search(goal, start.unsqueeze(0), draw, 40, jacobian_moving_by(a))
        for position, angles, bound in lessons.located.values():
            found.append((float((position - linear_hands(angles.unsqueeze(0))[0]).norm()), bound))
    return found


def test_with_an_exact_jacobian_the_located_hands_are_the_true_ones(planar):
    """A hand moved exactly by the Jacobian (a = I): trilateration locates the start and both probes exactly, the
    spare equation and the step's miss are zero, and the step lands on the goal (kept: not a located trial)."""
    found = located_errors(planar, torch.eye(2), tolerance=2e-3)
    assert len(found) == 10 * 3  # per goal: the start and 2 probes
    assert max(error for error, _ in found) < 1e-12 and max(bound for _, bound in found) < 1e-12


def test_a_stretched_jacobian_shows_in_the_bound_and_only_trusted_hands_are_kept(planar):
    """A Jacobian 20 % too long (the hand moves 1.2 u): the spare equation and the step's miss see it, so each
    located hand's bound is its error's scale (within 1.5×) and a trial whose bound exceeds the tolerance is
    not kept."""
    stretch = 1.2 * torch.eye(2)
    every = located_errors(planar, stretch, tolerance=1.0)
    assert max(error for error, _ in every) > 5e-3  # the far trials are off by several mm
    assert all(error <= 1.5 * bound for error, bound in every)
    kept = located_errors(planar, stretch, tolerance=2e-3)
    assert 0 < len(kept) < len(every)
    assert all(bound <= 2e-3 and error <= 3e-3 for error, bound in kept)


def test_the_check_cannot_see_a_jacobian_rotated_about_the_goal(planar):
    """The critic's distances do not change if the hand and its steps turn about the goal, so a Jacobian that
    only rotates (the hand moves R·u) passes the check (bound 0) while its located hands are off by about
    the angle times their distance from the goal: the limit of any estimate from one goal's distances."""
    angle = 0.1
    turn = torch.tensor([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]], dtype=torch.float64)
    found = located_errors(planar, turn, tolerance=2e-3)
    assert len(found) == 10 * 3 and max(bound for _, bound in found) < 1e-12
    assert max(error for error, _ in found) > 1e-3
