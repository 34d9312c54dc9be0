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

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import torch
from torch import Tensor

from ..config.settings import CriticSettings, ExplorationSettings, MotionSettings
from ..tasks.capabilities import Differentiable, Movable, Searchable
from ..tasks.interface import Task
from ..tasks.task import Examples
from .counts import CreationCounts
from .schedule import shrinking

__all__ = [
    "Lessons",
    "LessonSource",
    "TeacherLessons",
    "MovementLessons",
    "CriticLessons",
    "Motion",
    "PostureRule",
    "FreePosture",
    "HomePosture",
    "posture_rule",
    "GoalPaths",
    "make_lessons",
    "direction_efficiency_weights",
]


@dataclass
class Lessons:
    """What one ``ask`` gave: the examples (each with its weight) and the (N,) mask of the goals that gave one.

    A critic's search may add examples that answer no goal of its own (its located trials), so
    ``len(examples)`` can exceed ``answered.sum()``."""

    examples: Examples
    answered: Tensor


@runtime_checkable
class LessonSource(Protocol):
    """Who answers the learner's goals: one lesson source per run (``lessons`` in the settings).

    - ``ask`` answers a batch of goals (N, D) in order, counts what it spent in ``counts`` and returns
      :class:`Lessons`; ``limit`` caps the lessons it may spend, ``model`` is the net as the loop sees it
      (codes in and out), ``known`` is D (whose nearest examples a search may start from).
    - ``seed`` makes D's first ``count`` examples (drawn from ``generator``): the teacher's are random
      answered grid examples, a movement source's the home posture and movements from it.
    - ``rejects_goals``: a goal that gave nothing is never bred again (the teacher's unreachable targets).
    - ``moves``: each lesson is a movement of the arm, counted by ``stopping.max_movements``.
    - ``weighs``: its examples carry weights that adaptation reads (``Examples.weight``).
    - ``state``/``load_state``: what it carries between steps, for a checkpoint.
    """

    @property
    def name(self) -> str: ...

    @property
    def rejects_goals(self) -> bool: ...

    @property
    def moves(self) -> bool: ...

    @property
    def weighs(self) -> bool: ...  # its examples carry weights that adaptation reads (goal babbling's)

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        *,
        model=None,
        generator: torch.Generator | None = None,
        limit: int | None = None,
        known: Examples | None = None,
    ) -> Lessons: ...

    def seed(self, count: int, counts: CreationCounts, generator: torch.Generator) -> Examples: ...

    def state(self) -> dict: ...

    def load_state(self, state: dict) -> None: ...


class TeacherLessons:
    """Type 4: the task's teacher labels each goal; a goal it cannot reach is rejected and never asked again."""

    name = "teacher"
    rejects_goals = True
    moves = False
    weighs = False

    def __init__(self, task: Task) -> None:
        self.task = task

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        *,
        model=None,
        generator: torch.Generator | None = None,
        limit: int | None = None,
        known: Examples | None = None,
    ) -> Lessons:
        """The labelled goals and the (N,) mask of those the teacher answered; counts the queries."""
        examples, reached = self.task.label(goals)
        counts.queries += goals.shape[0]
        counts.unreachable += int((~reached).sum())
        counts.labelled += len(examples)
        return Lessons(examples, reached)

    def seed(self, count: int, counts: CreationCounts, generator: torch.Generator) -> Examples:
        """``count`` answered grid examples drawn at random (the reference set's, without a grid), each a query."""
        space = self.task.space.examples
        order = torch.randperm(len(space), generator=generator)
        counts.queries += count
        counts.labelled += count
        return space.take(order[:count])

    def state(self) -> dict:
        return {}

    def load_state(self, state: dict) -> None:
        pass


class PostureRule(Protocol):
    """Which posture a movement takes (``exploration.posture``, METHOD.md §14): the angles (N, joints) sent for the
    answers (N, joints) and their exploration noise (N, joints; None: no noise), all float64."""

    name: str

    def shape(self, answers: Tensor, noise: Tensor | None) -> Tensor: ...


class FreePosture:
    """``free``: the answer plus the noise, in every joint; a redundant arm's postures drift where nothing holds them."""

    name = "free"

    def shape(self, answers: Tensor, noise: Tensor | None) -> Tensor:
        return answers if noise is None else answers + noise


class HomePosture:
    """``home``: one posture per pose, the one nearest the home posture along the pose's self-motion (METHOD.md §14).

    With J the task's Jacobian at the answer a and R = J⁺J the projector onto the joint movements that move the
    hand (I − R: those that leave it where it is, to first order), the arm is sent to

        a + R·ε + β·(I − R)·(q_home − a)

    The noise ε explores only where it moves the hand, and the answer's offset from home along the self-motion
    is taken back by the share β (``exploration.posture_pull``). The fixed point, (I − R)(q_home − a) = 0, is the
    posture of the pose nearest home (locally): what the net learns as D grows, one smooth posture per pose. On an
    arm with as many joints as coordinates R is the identity away from singularities and nothing changes."""

    name = "home"

    def __init__(self, task: Differentiable, pull: float) -> None:
        self.task = task
        self.pull = float(pull)
        self.home_angles = task.home_angles.to(torch.float64)

    def shape(self, answers: Tensor, noise: Tensor | None) -> Tensor:
        angles = answers.clone() if noise is None else answers + noise
        finite = torch.isfinite(answers).all(dim=1)  # a diverged answer moves as the free rule's (and is wasted)
        if not bool(finite.any()):
            return angles
        a = answers[finite]
        jacobian = self.task.coordinate_jacobian(a)
        moves = torch.linalg.pinv(jacobian) @ jacobian  # R: (N, joints, joints), the projector onto J's row space
        still = torch.eye(a.shape[1], dtype=torch.float64) - moves
        shaped = a + self.pull * (still @ (self.home_angles - a).unsqueeze(-1)).squeeze(-1)
        if noise is not None:
            shaped = shaped + (moves @ noise[finite].unsqueeze(-1)).squeeze(-1)
        angles[finite] = shaped
        return angles


def posture_rule(task: Movable, settings: MotionSettings) -> PostureRule:
    """The posture rule of ``exploration.posture`` on ``task``; ``home`` needs the task's Jacobian (validation
    refuses the others by name)."""
    if settings.posture == "free":
        return FreePosture()
    if not isinstance(task, Differentiable):
        raise TypeError(
            f"exploration.posture={settings.posture} moves in the null space of the task's Jacobian; the task "
            f"{type(task).__name__} has none (selfteach.tasks.capabilities.Differentiable)"
        )
    return HomePosture(task, settings.posture_pull)


class Motion:
    """How a movement source moves the arm (METHOD.md §12): the angles it sends for a goal, and the movement.

    ``exploration.policy``: ``prediction`` moves by the decoded output of the model for the goal plus
    Gaussian noise of ``exploration.noise`` radians per joint (``noise_end``/``noise_shrink``: a noise that
    shrinks linearly as D grows), shaped by the posture rule (``exploration.posture``: :class:`PostureRule`);
    ``random`` draws the joint angles uniformly within their limits (motor babbling: the goal is ignored). A movement whose hand lands outside the task's domain, or whose
    closing joint would pass its limit, is wasted: counted as a lesson (``queries``, ``movements``) and
    as ``unreachable``, no example.
    """

    def __init__(self, task: Movable, settings: MotionSettings) -> None:
        self.task = task
        self.noise = float(settings.noise)
        self.noise_end = None if settings.noise_end is None else float(settings.noise_end)
        self.noise_shrink = int(settings.noise_shrink)
        self.policy = settings.policy
        self.posture = posture_rule(task, settings)

    def noise_at(self, examples: int) -> float:
        """The movement's noise (radians) with ``examples`` in D: ``exploration.noise``, or the shrinking noise's."""
        return shrinking(self.noise, self.noise_end, self.noise_shrink, examples)

    def answers(self, goals: Tensor, model) -> Tensor:
        """The model's decoded answers (N, joints), float64, for ``goals`` (N, D), without exploration noise."""
        with torch.no_grad():
            return self.task.decode_angles(model(self.task.encode_positions(goals))).to(torch.float64)

    def angles_for(
        self,
        goals: Tensor,
        model,
        generator: torch.Generator | None,
        around: Tensor | None = None,
        noise: float | None = None,
    ) -> Tensor:
        """The joint angles (N, joints), float64, the arm is sent to for ``goals`` (N, D); ``around`` (joints,)
        replaces the learner's answer (the seed movements from the home posture, before any training);
        ``noise`` replaces ``exploration.noise``."""
        low = self.task.joint_low.to(torch.float64)
        high = self.task.joint_high.to(torch.float64)
        n = goals.shape[0]
        if self.policy == "random":
            return low + torch.rand(n, low.shape[0], generator=generator, dtype=torch.float64) * (high - low)
        if around is not None:
            angles = around.to(torch.float64).expand(n, -1).clone()
        else:
            angles = self.answers(goals, model)
        noise = self.noise if noise is None else noise
        drawn = noise * torch.randn(n, low.shape[0], generator=generator, dtype=torch.float64) if noise else None
        return self.posture.shape(angles, drawn)

    def move(self, angles: Tensor, counts: CreationCounts) -> tuple[Examples, Tensor]:
        """Execute movements to ``angles`` (N, joints): the kept ones as Examples and the (N,) kept mask; counts them."""
        examples, kept = self.task.move(angles)
        n = angles.shape[0]
        counts.queries += n
        counts.movements += n
        counts.unreachable += int((~kept).sum())
        counts.labelled += len(examples)
        return examples, kept

    def home(self, counts: CreationCounts) -> Examples:
        """The home posture's movement (one example); ValueError where its hand lies outside the task's domain."""
        examples, _ = self.move(self.task.home_angles.to(torch.float64).unsqueeze(0), counts)
        if not len(examples):
            raise ValueError(
                "task.teacher.home: the home posture puts the hand outside the workspace box; movements start from it"
            )
        return examples


class MovementLessons:
    """Type 6: the arm moves towards each goal by the learner's answer and learns where the hand went.

    The example is the movement's own, the position the hand reached and the angles that reached it, by
    forward kinematics alone (:class:`Motion`). A wasted movement's goal is kept (``exploration.wasted: keep``:
    the learner's answer was poor, the goal may be in reach) or rejected as a teacher's unreachable target is
    (``reject``: never bred again, and creation.reachability learns where movements are wasted). With ``exploration.weighting:
    direction_efficiency`` each kept movement's example carries goal babbling's weight w_dir · w_eff
    (:func:`direction_efficiency_weights`), against the movement kept before it.
    """

    name = "movement"
    moves = True

    def __init__(self, task: Movable, settings: MotionSettings) -> None:
        self.task = task
        self.rejects_goals = settings.wasted == "reject"
        self.motion = Motion(task, settings)
        self.weighting = settings.weighting
        self.weighs = settings.weighting != "none"
        # goal babbling: (goal, reached position, angles) of the last kept movement, which the next one's
        # weight compares with; the home posture's movement before the first
        self.last: tuple[Tensor, Tensor, Tensor] | None = None

    def state(self) -> dict:
        return {"last": self.last}

    def load_state(self, state: dict) -> None:
        self.last = state.get("last")

    def seed(self, count: int, counts: CreationCounts, generator: torch.Generator) -> Examples:
        """The home posture's movement, then ``count - 1`` movements from it by the exploration noise (the
        untrained net answers nothing): D's seed examples; those that land outside the box are wasted."""
        home = self.motion.home(counts)
        position = home.positions[0].to(torch.float64)
        self.last = (position, position, home.angles[0].to(torch.float64))
        if count <= 1:
            return home
        goals = home.positions.expand(count - 1, home.positions.shape[1])
        noise = self.motion.noise_at(0)
        more = self._moved(
            goals, self.motion.angles_for(goals, None, generator, around=home.angles[0], noise=noise), counts
        )
        return Examples.cat([home, more.examples])

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        *,
        model=None,
        generator: torch.Generator | None = None,
        limit: int | None = None,
        known: Examples | None = None,
    ) -> Lessons:
        """One movement per goal (N, D), in order: the kept movements' examples and the (N,) kept mask."""
        noise = self.motion.noise_at(len(known) if known is not None else 0)
        return self._moved(goals, self.motion.angles_for(goals, model, generator, noise=noise), counts)

    def _moved(self, goals: Tensor, angles: Tensor, counts: CreationCounts) -> Lessons:
        examples, kept = self.motion.move(angles, counts)
        if self.weighting != "none" and self.last is not None:
            aimed = goals[kept].to(torch.float64)
            weights = direction_efficiency_weights(aimed, examples.positions, examples.angles, self.last)
            examples = examples.weighted(weights)
            if len(examples):
                self.last = (aimed[-1], examples.positions[-1].to(torch.float64), examples.angles[-1].to(torch.float64))
        return Lessons(examples, kept)


class CriticLessons:
    """Type 5: for a goal the environment tells only how far the hand ended from it; the learner searches the angles.

    Each trial is one movement, of which only the distance from the goal is read: the hand's position never
    reaches the learner. A posture the arm cannot hold (the closing joint past its limit) is a trial that
    moved nothing and is told infinitely far. The goal is kept with the best angles once the distance is
    within ``exploration.tolerance`` (its example: the goal, those angles), or given up after
    ``exploration.trials`` movements (counted as ``unreachable``). ``exploration.search`` (METHOD.md §12):

    - ``directed``: the net's Jacobian N = d(angles)/d(goal) at the goal (central differences of its
      answer, 1 mm) maps task-space steps to joint space, so a trial q + N·u moves the hand by about u.
      A round probes q_best + N·(s e_k) along a random orthonormal basis e_k of the task space, with s the
      best distance d (at most ``exploration.probe``); since d_k² = |r - s e_k|² for the hand's offset r
      from the goal, r·e_k = (d² + s² - d_k²) / 2s (trilateration), and the round's last trial is
      q_best + N·r. A round costs (task dimensions + 1) movements. After ``exploration.patience``
      rounds in a row that did not shrink the best distance by a tenth (a Jacobian the net has not yet
      learned), Newton rounds follow, which need no Jacobian: a quadratic model of the squared distance
      over the joints by central differences, and its minimum (:meth:`newton`); the goal is given up
      when a Newton round too fails to shrink the distance by a tenth. With ``exploration.newton: unmoved``
      a round none of whose probes changed the distance by a tenth of the probe (a net with no Jacobian
      there yet, as at the start of a run) turns to the Newton rounds at once. With
      ``exploration.stop_at: trial`` the search ends at the first trial within the tolerance, a probe's
      included (a round's trials are moved in order), instead of after the round. With
      ``exploration.estimates: checked`` the trials whose hands a round located (:meth:`locate`: its base
      at goal - r, its probes s e_k from there by the net's Jacobian) also become examples, (estimated
      position, completed angles), where a bound from the distances alone is within
      ``exploration.estimate_tolerance``; the search itself is unchanged.
    - ``genetic``: the first generation is the net's answer for the goal (plus ``exploration.noise``)
      and ``population - 1`` copies of it with Gaussian noise of ``exploration.noise`` radians; each next
      generation breeds from the better half by uniform crossover of joints and Gaussian mutation,
      whose spread grows by 1.5 after a generation that improved on the best distance and shrinks by
      0.6 after one that did not.

    A goal given up is rejected (``exploration.give_up: reject``): creation never breeds it again, as it
    never asks the IK teacher again for a goal the teacher could not reach; with ``retry`` it may be.

    ``exploration.neighbours`` > 0 also starts from the angles of the examples of D nearest the goal
    (their positions are goals the critic accepted): the genetic search puts them in its first
    generation; the directed search moves to each shifted by N·(goal - its position) and starts from
    the best of those and the net's answer.
    """

    name = "critic"
    moves = True
    weighs = False

    def __init__(self, task: Searchable, motion: MotionSettings, settings: CriticSettings) -> None:
        self.task = task
        self.motion = Motion(task, motion)  # how a trial moves the arm, and the net's answers with noise
        # exploration.give_up=reject: a goal given up is never bred again, and creation.reachability learns from it
        self.rejects_goals = settings.give_up == "reject"
        self.kind = settings.search
        self.population = int(settings.population)
        self.trials = int(settings.trials)
        self.tolerance = float(settings.tolerance)
        self.probe = float(settings.probe)
        self.patience = int(settings.patience)
        self.newton_after = settings.newton  # stalled | unmoved: see NEWTONS
        self.stop_at = settings.stop_at  # round | trial: when the tolerance is checked (directed search)
        self.neighbours = int(settings.neighbours)
        self.axes = torch.nonzero(task.high > task.low).flatten()  # the coded axes: a planar arm's z is fixed
        self.estimates = settings.estimates  # none | checked: also learn the trials' located hands (see located)
        self.estimate_tolerance = float(settings.estimate_tolerance)
        # the last directed search's located trials: trial index -> (position, angles, error bound), the last
        # round's location of a trial replacing an earlier one
        self.located: dict[int, tuple[Tensor, Tensor, float]] = {}

    def critic(self, goal: Tensor, angles: Tensor) -> tuple[Tensor, Tensor]:
        """The critic's distances (P,), metres, from ``goal`` (3,) to the hand for trials ``angles`` (P, joints),
        and the completed angles (P, joints): the only answer of the environment."""
        completed, reached, holds = self.task.reach(angles)
        distance = (reached - goal.to(torch.float64)).norm(dim=1)
        return torch.where(holds, distance, torch.full_like(distance, float("inf"))), completed

    def jacobians(self, goals: Tensor, model, step: float = 1e-3) -> Tensor:
        """The net's d(angles)/d(goal) (N, joints, coded axes) at ``goals`` (N, 3): central differences of its
        answer ``step`` metres either side along each coded axis, one-sided at the box's walls."""
        low, high = self.task.low.to(torch.float64), self.task.high.to(torch.float64)
        g = goals.to(torch.float64)
        n, a, dims = g.shape[0], self.axes.numel(), g.shape[1]
        shift = torch.zeros(a, dims, dtype=torch.float64)
        shift[torch.arange(a), self.axes] = step
        plus = torch.minimum(g[:, None, :] + shift, high)
        minus = torch.maximum(g[:, None, :] - shift, low)
        answers = self.motion.answers(torch.cat([plus, minus], dim=1).reshape(-1, dims).to(goals.dtype), model)
        answers = answers.reshape(n, 2 * a, -1)
        width = (plus - minus)[:, torch.arange(a), self.axes]  # (N, a)
        return ((answers[:, :a] - answers[:, a:]) / width[:, :, None]).transpose(1, 2)

    def search(
        self,
        goal: Tensor,
        starts: Tensor,
        generator: torch.Generator | None,
        limit: int,
        jacobian: Tensor | None = None,
    ) -> tuple[Tensor, float, int]:
        """The best angles for ``goal`` from ``starts`` (S, joints; the first the net's answer): (angles, distance,
        trials spent), at most ``min(trials, limit)`` trials. With a ``jacobian`` (joints, coded axes) the
        directed search, else the genetic one; either stops as soon as a trial is within the tolerance, and the
        directed one also once its rounds stop making progress (a goal out of reach, or a Jacobian too wrong)."""
        budget = min(self.trials, int(limit))
        if jacobian is None:
            return self.genetic(goal, starts, generator, budget)
        return self.directed(goal, starts, jacobian, generator, budget)

    def directed(
        self, goal: Tensor, starts: Tensor, jacobian: Tensor, generator: torch.Generator | None, budget: int
    ) -> tuple[Tensor, float, int]:
        """The directed search (see the class): (best angles, distance, trials spent), at most ``budget`` trials;
        it ends early within the tolerance, or once neither its trilateration nor its Newton rounds shrink
        the best distance by a tenth."""
        dist, done = self.critic(goal, starts[:budget])
        spent = dist.shape[0]
        first = int(torch.argmin(dist))
        origin = starts[first]  # trials are origin + N·u, u in task-space coordinates
        a = jacobian.shape[1]
        best_u, best_d, best_q = torch.zeros(a, dtype=torch.float64), float(dist[first]), done[first]
        best_i = first  # the best trial's index in the order the trials were made
        self.located = {}
        failures = 0
        while spent < budget and best_d > self.tolerance and failures < self.patience and math.isfinite(best_d):
            before, from_u, from_q, from_i = best_d, best_u, best_q, best_i
            s = min(max(best_d, self.tolerance), self.probe)
            basis = torch.linalg.qr(torch.randn(a, a, generator=generator, dtype=torch.float64))[0]
            k = min(a, budget - spent)
            probes = from_u + s * basis.T[:k]
            dist, done = self.critic(goal, origin + probes @ jacobian.T)
            hit = self.first_within(dist)
            if hit is not None:  # the trials after it are never made
                return done[hit], float(dist[hit]), spent + hit + 1
            probe_q, probe_i = done, spent  # the probes: their completed angles and the first one's index
            spent += k
            # no probe changed the distance by a tenth of the probe: the net's Jacobian moves nothing here yet
            unmoved = not bool(((dist - before).abs() > 0.1 * s).any())
            i = int(torch.argmin(dist))
            if float(dist[i]) < best_d:
                best_u, best_d, best_q, best_i = probes[i], float(dist[i]), done[i], probe_i + i
            if k == a and spent < budget and bool(torch.isfinite(dist).all()):
                located = basis @ ((before**2 + s**2 - dist**2) / (2 * s))  # the hand's offset from the goal, r
                # |r| is the best distance itself: a longer estimate is the Jacobian's error, not the hand's
                offset = located * min(1.0, 2.0 * before / max(float(located.norm()), 1e-300))
                step = from_u + offset
                dist, done = self.critic(goal, (origin + step @ jacobian.T).unsqueeze(0))
                if self.estimates != "none":
                    self.locate(goal, located, before, s, basis, float(dist[0]), (from_i, from_q), probe_i, probe_q)
                spent += 1
                if float(dist[0]) < best_d:
                    best_u, best_d, best_q, best_i = step, float(dist[0]), done[0], spent - 1
            failures = failures + 1 if best_d > 0.9 * before else 0
            if unmoved and self.newton_after == "unmoved":
                break
        self.located.pop(best_i, None)  # the trilateration's best trial: the goal's own example if it is kept
        while spent < budget and best_d > self.tolerance and math.isfinite(best_d):
            before = best_d
            best_q, best_d, spent = self.newton(goal, best_q, best_d, spent, budget)
            if best_d > 0.9 * before:
                break
        return best_q, best_d, spent

    def locate(
        self,
        goal: Tensor,
        located: Tensor,
        distance: float,
        s: float,
        basis: Tensor,
        miss: float,
        base: tuple[int, Tensor],
        first_probe: int,
        probe_angles: Tensor,
    ) -> None:
        """Record where a trilateration round located its trials' hands (``exploration.estimates``), with a bound.

        The round's base trial (index and angles ``base``, at ``distance`` from the goal) has its hand at
        goal - r̂, r̂ = ``located`` in the coded axes; probe k, moved by the net's Jacobian N·(s e_k) from it,
        at goal - r̂ + s e_k (e_k the columns of ``basis``). Both rest on the net's Jacobian: if the real hand
        moves by A·u for a task-space step u (A = I for an exact Jacobian), r̂ ≈ Aᵀr and probe k's hand is
        at goal - r + s A e_k, so the estimates are off by about |A - I| times (distance + s). Two numbers
        measure |A - I| without the hand: the spare equation, | |r̂| - distance | (D + 1 distances for D
        unknowns, so |r̂| should equal the distance), and the step's ``miss``, the distance after the step
        by r̂ (|r - A r̂|). Each over the distance is a relative error of the Jacobian; the bound of a
        trial's estimate is the larger of the two times its distance from the base's located hand plus the
        distance (the base's own: the distance). A trial is recorded when the bound is within
        ``exploration.estimate_tolerance`` and it lies in the box; a later round's record of the same trial
        replaces it. Neither number sees an A that only turns steps about the goal (the distances do not
        change), so that part of the net's Jacobian error stays in the estimates."""
        check = abs(float(located.norm()) - distance)
        relative = max(check, miss) / max(distance, 1e-300)
        hand = goal.to(torch.float64).clone()
        hand[self.axes] -= located
        # the base, then each probe: (trial index, angles, estimated hand, how far it lies from the base's hand)
        trials = [(base[0], base[1], hand, 0.0)]
        for k in range(probe_angles.shape[0]):
            position = hand.clone()
            position[self.axes] += s * basis[:, k]
            trials.append((first_probe + k, probe_angles[k], position, s))
        low, high = self.task.low.to(torch.float64), self.task.high.to(torch.float64)
        for index, angles, position, apart in trials:
            bound = relative * (distance + apart)
            inside = bool(((position >= low) & (position <= high)).all())
            if bound <= self.estimate_tolerance and inside:
                self.located[index] = (position, angles, bound)
            else:
                self.located.pop(index, None)  # a later, untrusted location voids an earlier one

    def first_within(self, dist: Tensor) -> int | None:
        """With ``exploration.stop_at: trial``, the first of a batch of trials (moved in order) within the tolerance."""
        if self.stop_at != "trial":
            return None
        within = torch.nonzero(dist <= self.tolerance).flatten()
        return int(within[0]) if within.numel() else None

    def newton(
        self, goal: Tensor, centre: Tensor, distance: float, spent: int, budget: int
    ) -> tuple[Tensor, float, int]:
        """One round of the net-free fallback: a quadratic model of the squared distance over the joints a
        movement sets (the closing joint follows the orientation rule), by central differences around
        ``centre`` (2n + n(n-1)/2 trials for n joints), and its Newton step (one more). Newton's step does not
        depend on the coordinates, so it needs no Jacobian; its differences are as wide as the step a lever
        of 0.25 m per radian would take. Returns (best angles, distance, trials spent so far)."""
        completed, _ = self.task.complete(centre.unsqueeze(0))
        eye = torch.eye(centre.shape[0], dtype=torch.float64)
        moved = self.task.complete(completed + 1e-3 * eye)[0]
        free = torch.nonzero((moved - completed).abs().amax(dim=1) > 1e-9).flatten()  # joints that move the arm
        n = free.numel()
        h = min(0.2, max(4.0 * distance, 0.25 * self.tolerance))
        units = eye[free] * h  # (n, joints)
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
        need = 2 * n + len(pairs)
        if n == 0 or budget - spent < need + 1:
            return centre, distance, spent
        trials = torch.cat([units, -units] + ([torch.stack([units[i] + units[j] for i, j in pairs])] if pairs else []))
        dist, done = self.critic(goal, completed + trials)
        hit = self.first_within(dist)
        if hit is not None:
            return done[hit], float(dist[hit]), spent + hit + 1
        spent += need
        best = int(torch.argmin(dist))
        best_q, best_d = (done[best], float(dist[best])) if float(dist[best]) < distance else (centre, distance)
        if not bool(torch.isfinite(dist).all()):
            return best_q, best_d, spent
        f0, f = distance**2, dist**2
        grad = (f[:n] - f[n : 2 * n]) / (2 * h)
        hess = torch.diag((f[:n] + f[n : 2 * n] - 2 * f0) / h**2)
        for k, (i, j) in enumerate(pairs):
            hess[i, j] = hess[j, i] = (f[2 * n + k] - f[i] - f[j] + f0) / h**2
        values, vectors = torch.linalg.eigh(hess)
        values = values.clamp_min(1e-3 * max(float(values.max()), 1e-12))
        step = -vectors @ ((vectors.T @ grad) / values)
        if float(step.norm()) > 4 * h:  # a trust region: the model was fitted within h
            step = step * (4 * h / float(step.norm()))
        dist, done = self.critic(goal, completed + step @ eye[free])
        spent += 1
        if float(dist[0]) < best_d:
            best_q, best_d = done[0], float(dist[0])
        return best_q, best_d, spent

    def genetic(
        self, goal: Tensor, starts: Tensor, generator: torch.Generator | None, budget: int
    ) -> tuple[Tensor, float, int]:
        """The genetic search (see the class) from ``starts`` (S, joints): (best angles, distance, trials spent),
        at most ``budget`` trials; it stops at the first generation within the tolerance."""
        joints = starts.shape[1]
        sigma = self.motion.noise
        size = min(self.population, budget)
        seeded = min(starts.shape[0], size)
        pop = starts[0].expand(size, joints).clone()
        pop[1:] += sigma * torch.randn(size - 1, joints, generator=generator, dtype=torch.float64)
        pop[1:seeded] = starts[1:seeded]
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

    def nearest(self, goal: Tensor, examples: Examples | None) -> tuple[Tensor, Tensor]:
        """The positions (k, 3) and angles (k, joints), float64, of the ``neighbours`` examples of D nearest ``goal``."""
        if examples is None or not self.neighbours or not len(examples):
            empty = torch.zeros(0, self.task.joint_low.shape[0], dtype=torch.float64)
            return torch.zeros(0, goal.shape[0], dtype=torch.float64), empty
        positions = examples.positions.to(torch.float64)
        k = min(self.neighbours, positions.shape[0])
        order = torch.argsort((positions - goal.to(torch.float64)).norm(dim=1), stable=True)[:k]
        return positions[order], examples.angles[order].to(torch.float64)

    def state(self) -> dict:
        return {}

    def load_state(self, state: dict) -> None:
        pass

    def seed(self, count: int, counts: CreationCounts, generator: torch.Generator) -> Examples:
        """The home posture's movement, then ``count - 1`` searches for its position started from the home
        posture with the exploration noise (the untrained net answers nothing)."""
        home = self.motion.home(counts)
        if count <= 1:
            return home
        goals = home.positions.expand(count - 1, home.positions.shape[1])
        more = self._search_all(goals, counts, None, generator, None, None, around=home.angles[0])
        return Examples.cat([home, more.examples])

    def ask(
        self,
        goals: Tensor,
        counts: CreationCounts,
        *,
        model=None,
        generator: torch.Generator | None = None,
        limit: int | None = None,
        known: Examples | None = None,
    ) -> Lessons:
        """A search per goal (N, 3), in order, while ``limit`` movements are left: the kept goals with their best
        angles and the (N,) kept mask. Counts a query per goal searched and a movement per trial. ``examples``
        (D) lends its nearest examples' angles as starts (``exploration.neighbours``). With
        ``exploration.estimates: checked`` each search's located trials follow its goal's example, in the
        order they were made, given up or not (they count as labelled, not as queries)."""
        return self._search_all(goals, counts, model, generator, limit, known)

    def _search_all(
        self,
        goals: Tensor,
        counts: CreationCounts,
        model,
        generator: torch.Generator | None,
        limit: int | None,
        examples: Examples | None,
        around: Tensor | None = None,
    ) -> Lessons:
        directed = self.kind == "directed" and model is not None and self.motion.policy == "prediction"
        starts: Tensor | None
        if directed:
            starts, jacobians = self.motion.answers(goals, model), self.jacobians(goals, model)
        else:
            starts = (
                self.motion.angles_for(goals, model, generator, around) if self.motion.policy == "prediction" else None
            )
        left = int(1 << 62) if limit is None else int(limit)
        kept = torch.zeros(goals.shape[0], dtype=torch.bool)
        positions, angles = [], []
        for i in range(goals.shape[0]):
            if left <= 0:
                break
            goal = goals[i].to(torch.float64)
            start = starts[i] if starts is not None else self.motion.angles_for(goals[i : i + 1], model, generator)[0]
            near_positions, near_angles = self.nearest(goal, examples)
            if directed:
                near_angles = near_angles + (goal - near_positions)[:, self.axes] @ jacobians[i].T
            candidates = torch.cat([start.unsqueeze(0), near_angles])
            best, distance, spent = self.search(goal, candidates, generator, left, jacobians[i] if directed else None)
            left -= spent
            counts.queries += 1
            counts.movements += spent
            if distance <= self.tolerance:
                kept[i] = True
                positions.append(goal)
                angles.append(best)
            else:
                counts.unreachable += 1
            if directed and self.estimates != "none":  # the searched trials' located hands, in the order made
                for index in sorted(self.located):
                    positions.append(self.located[index][0])
                    angles.append(self.located[index][1])
        counts.labelled += len(positions)
        dims, joints = goals.shape[1], self.task.joint_low.shape[0]
        pos = torch.stack(positions).to(self.task.dtype) if positions else torch.zeros(0, dims, dtype=self.task.dtype)
        ang = torch.stack(angles).to(self.task.dtype) if angles else torch.zeros(0, joints, dtype=self.task.dtype)
        return Lessons(Examples(pos, ang, self.task.encode_positions(pos), self.task.encode_angles(ang)), kept)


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
        home, point, target = self.home, self.point, self.target
        if home is None or point is None:
            raise RuntimeError("goal paths start from the home posture: call start() first")
        out = torch.empty(int(count), self.low.shape[0], dtype=torch.float64)
        for i in range(int(count)):
            if self.left == 0 or target is None:
                back = float(torch.rand((), generator=generator, dtype=torch.float64)) < self.home_return
                if back and not torch.equal(point, home):
                    target = home.clone()
                else:
                    draw = torch.rand(self.low.shape[0], generator=generator, dtype=torch.float64)
                    target = self.low + draw * (self.high - self.low)
                self.left = self.steps
            point = point + (target - point) / self.left
            self.left -= 1
            out[i] = point
        self.point, self.target = point, target
        return out


def make_lessons(lessons: str, task: Task, exploration: ExplorationSettings) -> LessonSource:
    """The lessons of ``lessons`` (``teacher``, ``movement`` or ``critic``) on ``task``; a movement source needs a
    task that moves (:class:`~selfteach.tasks.interface.Movable`: validation refuses the others by name)."""
    if lessons == "teacher":
        return TeacherLessons(task)
    if not isinstance(task, Movable):
        raise TypeError(f"lessons={lessons} moves the arm; the task {type(task).__name__} cannot move")
    if lessons == "movement":
        return MovementLessons(task, exploration.motion())
    if not isinstance(task, Searchable):
        raise TypeError(
            f"lessons=critic searches by the hand's position; the task {type(task).__name__} cannot be searched"
        )
    return CriticLessons(task, exploration.motion(), exploration.critic())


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
