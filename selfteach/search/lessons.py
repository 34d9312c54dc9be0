"""Where a creation round's lessons come from: the IK teacher's labels, or the arm's own movements (METHOD.md §12).

Zhang (1993, §5) places self-teaching as type 4 of six learning types: the learner picks the input x
and the environment answers y. :class:`TeacherLessons` is that type, the pytorch-kinematics IK
teacher labelling each goal. :class:`MovementLessons` is type 6, where nothing answers: the arm
moves by the learner's own answer for the goal (plus exploration noise), and the example is the
movement's own, the position the hand reached and the angles that reached it, by forward kinematics
alone. The task says how a movement is completed and bounded (``IKTask.move``).

A lesson is one teacher query or one movement; both count in ``CreationCounts.queries`` (and
movements also in ``CreationCounts.movements``), so the query budget and ``stopping.max_movements``
bound them alike.
"""

from __future__ import annotations

import torch
from torch import Tensor

from ..config.settings import ExplorationSettings
from ..tasks.task import Examples
from .counts import CreationCounts

__all__ = ["TeacherLessons", "MovementLessons", "CriticLessons", "make_lessons", "direction_efficiency_weights"]


class TeacherLessons:
    """Type 4: the task's teacher labels each goal; a goal it cannot reach is rejected and never asked again."""

    rejects_goals = True

    def __init__(self, task) -> None:
        self.task = task

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        model=None,
        generator: torch.Generator | None = None,
        limit: int | None = None,
    ) -> tuple[Examples, Tensor]:
        """The labelled goals and the (N,) mask of those the teacher answered; counts the queries."""
        examples, reached = self.task.label(goals)
        counts.queries += goals.shape[0]
        counts.unreachable += int((~reached).sum())
        counts.labelled += len(examples)
        return examples, reached


class MovementLessons:
    """Type 6: the arm moves towards each goal by the learner's answer and learns where the hand went.

    ``exploration.policy``: ``prediction`` moves by the decoded output of ``model`` for the goal plus
    Gaussian noise of ``exploration.noise`` radians per joint; ``random`` draws the joint angles
    uniformly within their limits (motor babbling: the goal is ignored). A movement whose hand lands
    outside the box, or whose closing joint would pass its limit, is wasted: counted as a lesson
    (``queries``, ``movements``) and as ``unreachable``, no example. Goals are never rejected: a
    wasted movement says the learner's answer was poor, not that the goal is out of reach.
    """

    rejects_goals = False

    def __init__(self, task, settings: ExplorationSettings) -> None:
        self.task = task
        self.noise = float(settings.noise)
        self.policy = settings.policy
        self.weighting = settings.weighting
        # goal babbling: (goal, reached position, angles) of the last kept movement, which the next one's
        # weight compares with; the home posture's movement before the first
        self.last: tuple[Tensor, Tensor, Tensor] | None = None
        self.last_weights: Tensor | None = None  # the weights of the kept movements of the last ask; None: unweighted
        self.paths = GoalPaths(task.low, task.high, settings.path_steps, settings.home_return)

    def start(self, home: Examples) -> None:
        """The sequence of movements begins at ``home`` (one example: the home posture's movement)."""
        position = home.positions[0].to(torch.float64)
        self.last = (position, position, home.angles[0].to(torch.float64))
        self.paths.start(position)

    def state(self) -> dict:
        return {"last": self.last, "paths": self.paths.state()}

    def load_state(self, state: dict) -> None:
        self.last = state["last"]
        if "paths" in state:  # a run whose goals were never on paths saved none
            self.paths.load_state(state["paths"])

    def path_goals(self, count: int, generator: torch.Generator) -> Tensor:
        """The next ``count`` goals (count, D) along goal babbling's paths (``exploration.goals: paths``)."""
        return self.paths.next(count, generator)

    def angles_for(self, goals: Tensor, model, generator: torch.Generator, around: Tensor | None = None) -> Tensor:
        """The joint angles (N, joints), float64, the arm is sent to for ``goals`` (N, 3); ``around`` (joints,)
        replaces the learner's answer (the seed movements from the home posture, before any training)."""
        low = self.task.joint_low.to(torch.float64)
        high = self.task.joint_high.to(torch.float64)
        n = goals.shape[0]
        if self.policy == "random":
            return low + torch.rand(n, low.shape[0], generator=generator, dtype=torch.float64) * (high - low)
        if around is not None:
            angles = around.to(torch.float64).expand(n, -1).clone()
        else:
            with torch.no_grad():
                angles = self.task.decode_angles(model(self.task.encode_positions(goals))).to(torch.float64)
        if self.noise:
            angles = angles + self.noise * torch.randn(n, low.shape[0], generator=generator, dtype=torch.float64)
        return angles

    def move(self, angles: Tensor, counts: CreationCounts) -> tuple[Examples, Tensor]:
        """Execute movements to ``angles`` (N, joints): the kept ones as Examples and the (N,) kept mask; counts them."""
        examples, kept = self.task.move(angles)
        n = angles.shape[0]
        counts.queries += n
        counts.movements += n
        counts.unreachable += int((~kept).sum())
        counts.labelled += len(examples)
        return examples, kept

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        model=None,
        generator: torch.Generator | None = None,
        around: Tensor | None = None,
        limit: int | None = None,
    ) -> tuple[Examples, Tensor]:
        """One movement per goal (N, 3), in order: the kept movements' examples and the (N,) kept mask. With
        goal babbling's weighting, ``last_weights`` then holds the kept movements' w_dir · w_eff."""
        examples, kept = self.move(self.angles_for(goals, model, generator, around), counts)
        self.last_weights = None
        if self.weighting != "none":
            aimed = goals[kept].to(torch.float64)
            self.last_weights = direction_efficiency_weights(aimed, examples.positions, examples.angles, self.last)
            if len(examples):
                self.last = (aimed[-1], examples.positions[-1].to(torch.float64), examples.angles[-1].to(torch.float64))
        return examples, kept


class CriticLessons(MovementLessons):
    """Type 5: for a goal the environment tells only how far the hand ended from it; the learner searches the angles.

    A genetic search in joint space per goal (METHOD.md §12), each trial one movement: the first
    generation is the net's answer for the goal and ``population - 1`` copies of it with Gaussian
    noise of ``exploration.noise`` radians; each next generation breeds from the better half by
    uniform crossover of joints and Gaussian mutation, whose spread grows by 1.5 after a generation
    that improved on the best distance and shrinks by 0.6 after one that did not. The goal is kept with the best angles once the critic's
    distance is within ``exploration.tolerance`` (its example: the goal, those angles), or given up
    after ``exploration.trials`` movements (counted as ``unreachable``). Only the distance is read:
    the hand's position never reaches the learner. A posture the arm cannot hold (the closing joint
    past its limit) is a trial that moved nothing and is told infinitely far.
    """

    def __init__(self, task, settings: ExplorationSettings) -> None:
        super().__init__(task, settings)
        self.population = int(settings.population)
        self.trials = int(settings.trials)
        self.tolerance = float(settings.tolerance)

    def critic(self, goal: Tensor, angles: Tensor) -> tuple[Tensor, Tensor]:
        """The critic's distances (P,), metres, from ``goal`` (3,) to the hand for trials ``angles`` (P, joints),
        and the completed angles (P, joints): the only answer of the environment."""
        completed, reached, holds = self.task.reach(angles)
        distance = (reached - goal.to(torch.float64)).norm(dim=1)
        return torch.where(holds, distance, torch.full_like(distance, float("inf"))), completed

    def search(self, goal: Tensor, start: Tensor, generator: torch.Generator, limit: int) -> tuple[Tensor, float, int]:
        """The best angles for ``goal`` from the net's answer ``start`` (joints,): (angles, distance, trials spent),
        at most ``min(trials, limit)`` trials; it stops at the first generation within the tolerance."""
        budget = min(self.trials, int(limit))
        joints = start.shape[0]
        sigma = self.noise
        size = min(self.population, budget)
        pop = start.expand(size, joints).clone()
        pop[1:] += sigma * torch.randn(size - 1, joints, generator=generator, dtype=torch.float64)
        dist, pop = self.critic(goal, pop)
        spent = size
        while spent < budget and float(dist.min()) > self.tolerance:
            order = torch.argsort(dist, stable=True)
            parents = pop[order[: max(2, pop.shape[0] // 2)]]
            size = min(self.population, budget - spent)
            a = torch.randint(parents.shape[0], (size,), generator=generator)
            b = torch.randint(parents.shape[0], (size,), generator=generator)
            mask = torch.rand(size, joints, generator=generator, dtype=torch.float64) < 0.5
            children = torch.where(mask, parents[a], parents[b])
            children += sigma * torch.randn(size, joints, generator=generator, dtype=torch.float64)
            child_dist, children = self.critic(goal, children)
            spent += size
            # the spread follows success (Rechenberg's rule): wider after a better posture, narrower after none
            sigma *= 1.5 if float(child_dist.min()) < float(dist.min()) else 0.6
            keep = torch.argsort(torch.cat([dist, child_dist]), stable=True)[: self.population]
            both = torch.cat([pop, children])
            pop, dist = both[keep], torch.cat([dist, child_dist])[keep]
        best = int(torch.argmin(dist))
        return pop[best], float(dist[best]), spent

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        model=None,
        generator: torch.Generator | None = None,
        around: Tensor | None = None,
        limit: int | None = None,
    ) -> tuple[Examples, Tensor]:
        """A search per goal (N, 3), in order, while ``limit`` movements are left: the kept goals with their best
        angles and the (N,) kept mask. Counts a query per goal searched and a movement per trial."""
        starts = self.angles_for(goals, model, generator, around) if self.policy == "prediction" else None
        left = int(1 << 62) if limit is None else int(limit)
        kept = torch.zeros(goals.shape[0], dtype=torch.bool)
        angles = []
        for i in range(goals.shape[0]):
            if left <= 0:
                break
            start = starts[i] if starts is not None else self.angles_for(goals[i : i + 1], model, generator)[0]
            best, distance, spent = self.search(goals[i].to(torch.float64), start, generator, left)
            left -= spent
            counts.queries += 1
            counts.movements += spent
            if distance <= self.tolerance:
                kept[i] = True
                angles.append(best)
            else:
                counts.unreachable += 1
        counts.labelled += int(kept.sum())
        self.last_weights = None
        pos = goals[kept].to(self.task.dtype)
        ang = (
            torch.stack(angles).to(self.task.dtype)
            if angles
            else torch.zeros(0, self.task.joint_low.shape[0], dtype=self.task.dtype)
        )
        return Examples(pos, ang, self.task.encode_positions(pos), self.task.encode_angles(ang)), kept


class GoalPaths:
    """Goals along straight paths, as goal babbling moves (Rolf, Steil & Gienger 2010): from the home
    posture's position to a target drawn uniformly in the box, in ``steps`` equal steps, then on to the
    next target; a path's next target is the home position again with probability ``home_return``.

    Consecutive goals are close, so a movement's direction can be compared with its goals' (w_dir) and
    the learner's answers change smoothly along a path; the returns home keep the sequence near the one
    posture every path started from. The state (where the current path is) is part of the checkpoint.
    """

    def __init__(self, low: Tensor, high: Tensor, steps: int, home_return: float) -> None:
        self.low, self.high = low.to(torch.float64), high.to(torch.float64)
        self.steps, self.home_return = int(steps), float(home_return)
        self.home: Tensor | None = None
        self.point: Tensor | None = None  # the last goal given
        self.target: Tensor | None = None
        self.left = 0  # steps left to the target

    def start(self, home: Tensor) -> None:
        self.home = home.to(torch.float64).clone()
        self.point, self.target, self.left = self.home.clone(), None, 0

    def state(self) -> dict:
        return {"home": self.home, "point": self.point, "target": self.target, "left": self.left}

    def load_state(self, state: dict) -> None:
        self.home, self.point, self.target, self.left = state["home"], state["point"], state["target"], state["left"]

    def next(self, count: int, generator: torch.Generator) -> Tensor:
        """The next ``count`` goals (count, D), each one step along the current path."""
        if self.point is None:
            raise RuntimeError("goal paths start from the home posture: call start() first")
        out = torch.empty(int(count), self.low.shape[0], dtype=torch.float64)
        for i in range(int(count)):
            if self.left == 0:
                back = float(torch.rand((), generator=generator, dtype=torch.float64)) < self.home_return
                if back and not torch.equal(self.point, self.home):
                    self.target = self.home.clone()
                else:
                    draw = torch.rand(self.low.shape[0], generator=generator, dtype=torch.float64)
                    self.target = self.low + draw * (self.high - self.low)
                self.left = self.steps
            self.point = self.point + (self.target - self.point) / self.left
            self.left -= 1
            out[i] = self.point
        return out


def make_lessons(lessons: str, task, exploration: ExplorationSettings):
    """The lessons of ``lessons`` (``teacher``, ``movement`` or ``critic``) on ``task``."""
    if lessons == "movement":
        return MovementLessons(task, exploration)
    if lessons == "critic":
        return CriticLessons(task, exploration)
    return TeacherLessons(task)


def direction_efficiency_weights(
    goals: Tensor, reached: Tensor, angles: Tensor, start: tuple[Tensor, Tensor, Tensor], eps: float = 1e-12
) -> Tensor:
    """Goal babbling's weight w_dir · w_eff of each movement in a sequence (Rolf, Steil & Gienger 2010).

    Movement t went for goal x*_t, reached x_t with angles q_t; the one before it is t-1, and the first
    follows ``start`` = (goal, reached position, angles) of the movement before the sequence (the home
    posture). w_dir = (1 + cos∠(x*_t - x*_{t-1}, x_t - x_{t-1})) / 2: whether the hand moved the way the
    goals did; w_eff = ‖x_t - x_{t-1}‖ / ‖q_t - q_{t-1}‖: how far the hand moved per radian, so the
    redundant, wasteful ways of reaching a position weigh less. A movement that moved neither goal
    nor hand has cos 0 (w_dir 1/2); one that did not turn a joint has w_eff 0.
    """
    if goals.shape[0] == 0:
        return torch.zeros(0, dtype=torch.float64)
    goals, reached, angles = (t.to(torch.float64) for t in (goals, reached, angles))
    prev_goals = torch.cat([start[0].to(torch.float64).reshape(1, -1), goals[:-1]])
    prev_reached = torch.cat([start[1].to(torch.float64).reshape(1, -1), reached[:-1]])
    prev_angles = torch.cat([start[2].to(torch.float64).reshape(1, -1), angles[:-1]])
    dg, dx, dq = goals - prev_goals, reached - prev_reached, angles - prev_angles
    ng, nx, nq = dg.norm(dim=1), dx.norm(dim=1), dq.norm(dim=1)
    cos = (dg * dx).sum(dim=1) / (ng * nx).clamp_min(eps)
    w_dir = 0.5 * (1.0 + cos)
    w_eff = torch.where(nq > eps, nx / nq.clamp_min(eps), torch.zeros_like(nq))
    return w_dir * w_eff
