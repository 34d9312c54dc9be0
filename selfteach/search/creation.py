"""Creation: breeding new candidate inputs from the training set and having the teacher label them."""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor

from ..config.settings import REPRODUCTIVITIES, SCHEDULES, CreationSettings, ExplorationSettings, GoalSettings
from ..tasks.task import Examples, GridTask, redraw_outside
from .counts import CreationCounts
from .estimate import Estimate
from .genetics import (
    breeder_mutation,
    class_balanced_reproductivity,
    flip_bits,
    reproductivity,
    rows_in,
    sample_parents,
    two_point_crossover,
    unique_rows,
)
from .lessons import GoalPaths, LessonSource, TeacherLessons
from .reachability import Reachability, unit_cube
from .schedule import shrinking
from .selection import farthest_first

__all__ = [
    "Creation",
    "CreationCounts",
    "CreationRound",
    "SCHEDULES",
    "REPRODUCTIVITIES",
    "most_novel",
    "most_critical_novel",
    "frontier_goals",
]

# most_critical_novel's distance of a child when nothing is known yet: farther than any two points of the unit
# cube (at most sqrt(D) apart) and finite, so that its weight still ranks the children (inf x 0 is NaN).
NO_KNOWN_DISTANCE = 1e12
# A child this far (a gene's range is 1) outside the start region still counts as inside: rounding.
REGION_SLACK = 1e-12


@dataclass
class CreationRound:
    """What one creation round gives back: the labelled children (they join C), the inputs the teacher could
    not answer, the round's counts, and the estimator's scores of the labelled children (None: no estimator)."""

    examples: Examples
    rejected: Tensor  # input codes of the unanswered queries
    counts: CreationCounts
    estimates: Tensor | None = None  # (len(examples),) the label-free estimate of each labelled child


def most_novel(candidates: Tensor, known: Tensor, k: int, low: Tensor, high: Tensor) -> Tensor:
    """Indices of ``k`` candidate positions far from the known ones and from each other (farthest-point).

    Distances are Euclidean in the workspace box scaled to the unit cube, so no coordinate dominates.
    Greedy: each pick maximises the distance to its nearest known or already picked position; ties go
    to the earlier candidate. Beyond the paper: genetic creation alone spreads from the seed example
    one mutation step at a time, which leaves most of the work space untaught for many steps.
    """
    k = min(int(k), candidates.shape[0])
    cand = unit_cube(candidates, low, high)
    nearest = torch.full((cand.shape[0],), float("inf"), dtype=torch.float64)
    if known.shape[0]:
        nearest = torch.cdist(cand, unit_cube(known, low, high)).min(dim=1).values
    return farthest_first(nearest, lambda i: (cand - cand[i]).norm(dim=1), k)


def most_critical_novel(
    candidates: Tensor, known: Tensor, estimate: Tensor, k: int, low: Tensor, high: Tensor, power: float = 1.0
) -> Tensor:
    """Indices of ``k`` candidates by farthest-first on distance × (estimate / max estimate)^power.

    Each pick maximises its weighted distance to the nearest known or already picked position, the
    weight being the candidate's estimated criticality relative to the brood's largest: power 0 is
    :func:`most_novel`, a large power follows the estimate alone.
    """
    k = min(int(k), candidates.shape[0])
    cand = unit_cube(candidates, low, high)
    top = float(estimate.max()) if estimate.numel() else 0.0
    weight = (
        (estimate.to(torch.float64) / top).clamp_min(0.0) ** float(power)
        if top > 0
        else torch.ones(cand.shape[0], dtype=torch.float64)
    )
    nearest = torch.full((cand.shape[0],), float("inf"), dtype=torch.float64)
    if known.shape[0]:
        nearest = torch.cdist(cand, unit_cube(known, low, high)).min(dim=1).values
    # inf * 0 would be NaN: without known positions the first pick is the most critical one
    score = torch.where(torch.isinf(nearest), weight * NO_KNOWN_DISTANCE, nearest * weight)
    return farthest_first(score, lambda i: (cand - cand[i]).norm(dim=1) * weight, k)


def frontier_goals(targets: Tensor, known: Tensor, step: float) -> Tensor:
    """Goals (N, D) each at most ``step`` metres from its nearest ``known`` position (K, D) towards ``targets`` (N, D).

    An RRT's extension (LaValle 1998): a target drawn uniformly in the box pulls the known position nearest
    to it by one bounded step, so the known set grows into the box's emptiest regions (their Voronoi cells
    are the largest) at a rate the step sets. A target within ``step`` of a known position is its own goal.
    """
    targets = targets.to(torch.float64)
    known = known.to(torch.float64)
    nearest = known[torch.cdist(targets, known).argmin(dim=1)]
    offset = targets - nearest
    length = offset.norm(dim=1, keepdim=True)
    return nearest + offset * (float(step) / length.clamp_min(1e-300)).clamp(max=1.0)


class Creation:
    """Breeds offspring from D (eq. 11-13, 15): parents by reproductivity, two-point crossover, mutation.

    Offspring are turned into canonical codes (decoded and encoded again, so a thermometer string
    with scattered ones becomes the grid point it decodes to), then those already known (in D, in C,
    or rejected before) and invalid codes are dropped, and the rest go to the teacher in one batch.
    Unreachable targets are remembered so that they are never asked again.
    """

    def __init__(
        self,
        task: GridTask,
        settings: CreationSettings,
        *,
        categories=None,
        committee=None,
        reachability: Reachability | None = None,
        lessons: LessonSource | None = None,
        goals: GoalSettings | None = None,
    ) -> None:
        self.task = task
        # Who answers a goal (selfteach.search.lessons): the teacher by default, or the arm's own movement
        self.lessons: LessonSource = TeacherLessons(task) if lessons is None else lessons
        # bred (eq. 11-13) | uniform: drawn at random in the box | paths: goal babbling's | frontier: a bounded
        # step beyond D (frontier_goals), frontier_step metres at most
        g = ExplorationSettings().goal_settings() if goals is None else goals
        self.goals = g.goals
        # goals=paths: goal babbling's paths, from D's first example (the home posture's movement)
        self.paths = GoalPaths(task.low, task.high, g.path_steps, g.home_return) if g.goals == "paths" else None
        self.frontier_step = float(g.frontier_step)
        # a shrinking step: linearly from frontier_step with D empty to frontier_end at frontier_shrink examples
        self.frontier_end = None if g.frontier_end is None else float(g.frontier_end)
        self.frontier_shrink = int(g.frontier_shrink)
        self.mu = float(settings.mu)
        self.offspring = int(settings.offspring)
        self.reproductivity = settings.reproductivity
        self.max_rounds = int(settings.max_rounds)
        self.categories = categories  # callable: Examples -> (N,) long category per example (class_balanced)
        self.brood = int(settings.brood)  # > offspring: novelty pre-selection before the teacher (most_novel)
        self.reachability = reachability  # None: every fresh child may be asked
        self.power = float(settings.committee.power)  # with an estimate: most_critical_novel's weight exponent
        self.novelty = bool(settings.committee.novelty)  # with an estimate: False ranks by the estimate alone
        self.immigrants = int(settings.immigrants)  # children per round drawn uniformly in the box, not bred
        self.committee = committee  # a selfteach.search.committee.Committee: label-free criticality, or None
        # real: genomes are the coded coordinates scaled to [0, 1] (CreationSettings.genes), not input units
        self.genes = settings.genes
        # the start region (real genes): the brood in the box shrunk to `start` about the labelled inputs'
        # centroid, widening with the known inputs to the whole box at `widen` of them
        self.start, self.widen = float(settings.start), int(settings.widen)

    def step_at(self, examples: int) -> float:
        """The frontier step (metres) with ``examples`` in D: ``frontier_step``, or the shrinking step's value."""
        return shrinking(self.frontier_step, self.frontier_end, self.frontier_shrink, examples)

    def parent_probabilities(self, train: Examples, scores: Tensor) -> Tensor:
        if self.reproductivity == "class_balanced":
            return class_balanced_reproductivity(
                scores, self.categories(train), num_categories=getattr(self.task, "num_categories", None)
            )
        return reproductivity(scores)

    def breed(self, train: Examples, scores: Tensor, generator: torch.Generator, count: int | None = None) -> Tensor:
        """Offspring genomes (count, units), default ``offspring`` of them, from D, parents drawn with probability r_p."""
        count = self.offspring if count is None else int(count)
        probs = self.parent_probabilities(train, scores)
        a, b = sample_parents(probs, (count + 1) // 2, generator)
        code = self.task.input_code
        if self.genes == "real":  # one real gene per coded coordinate, whatever the input code
            parents = self.positions_to_genes(train.positions)
            child_a, child_b = two_point_crossover(parents[a], parents[b], generator)
            children = torch.cat([child_a, child_b])[:count]
            ones = torch.ones(children.shape[1], dtype=children.dtype)
            return breeder_mutation(children, self.mu, torch.zeros_like(ones), ones, generator)
        parents = train.inputs
        # Bit strings breed as bool tensors (a quarter of the memory traffic, mutation a plain xor) and
        # become the inputs' dtype at the end; the draws and so the children are those of the float path.
        # Below a few hundred children the conversions cost more than they save.
        bits = not code.continuous and count >= 256 and bool(((parents == 0) | (parents == 1)).all())
        if bits:
            parents = parents.bool()
        child_a, child_b = two_point_crossover(parents[a], parents[b], generator)
        children = torch.cat([child_a, child_b])[:count]
        if code.continuous:
            low = torch.zeros(code.units, dtype=children.dtype)
            high = torch.ones(code.units, dtype=children.dtype)
            return breeder_mutation(children, self.mu, low, high, generator)
        children = flip_bits(children, self.mu, generator)
        return children.to(train.inputs.dtype) if bits else children

    def random_genomes(self, count: int, generator: torch.Generator) -> Tensor:
        """``count`` random immigrants: the genomes of grid points drawn uniformly (with replacement)."""
        positions = self.random_positions(count, generator)
        if self.genes == "real":
            return self.positions_to_genes(positions)
        return self.task.encode_positions(positions.to(self.task.dtype))

    def random_positions(self, count: int, generator: torch.Generator) -> Tensor:
        """Positions (count, D), float64, of grid points drawn uniformly (with replacement) in the task's domain:
        the immigrants', and a gridless task's box pool (``creation.pool: box`` samples the box, it cannot list it).

        Without a grid to list (``task.gridded`` False) each coordinate's level is drawn on its own:
        the same uniform draw over the grid points, without listing them. A draw outside the task's
        domain (``task.inside``, e.g. pose6's 30° ball of rotation vectors) is drawn again, so the
        positions are uniform over the grid points inside it."""
        code = self.task.input_code

        def draw(n: int) -> Tensor:
            if getattr(self.task, "gridded", True):
                levels = code.grid_levels()
                chosen = levels[torch.randint(levels.shape[0], (n,), generator=generator)]
            else:
                chosen = torch.stack(
                    [torch.randint(int(k), (n,), generator=generator) for k in code.levels.tolist()], dim=1
                )
            return self.task.positions_of(code.level_to_value(chosen.to(torch.float64)))

        positions = draw(int(count))
        return redraw_outside(self.task, positions, draw)

    def uniform_genomes(self, count: int, generator: torch.Generator) -> Tensor:
        """``count`` real genomes uniform in [0, 1]: positions uniform in the box (real genes or a real input code)."""
        width = len(self.task.axes) if self.genes == "real" else self.task.input_code.units
        return torch.rand(int(count), width, generator=generator, dtype=torch.float64)

    def positions_to_genes(self, positions: Tensor) -> Tensor:
        """Real genes (N, coded axes) in [0, 1] of positions (N, D): each coded coordinate scaled to the box."""
        axes = self.task.axes
        low, high = self.task.low[axes], self.task.high[axes]
        return ((positions[:, axes].to(torch.float64) - low) / (high - low)).clamp(0.0, 1.0)

    def genes_to_positions(self, genomes: Tensor) -> tuple[Tensor, Tensor]:
        """Positions (N, D) of genomes (N, genes) and which genomes are valid: input codes, or real genes."""
        if self.genes != "real":
            return self.task.genomes_to_positions(genomes)
        axes = self.task.axes
        low, high = self.task.low[axes], self.task.high[axes]
        coordinates = low + genomes.to(torch.float64).clamp(0.0, 1.0) * (high - low)
        return (self.task.positions_of(coordinates).to(self.task.dtype), torch.ones(genomes.shape[0], dtype=torch.bool))

    def round(
        self,
        train: Examples,
        scores: Tensor,
        known: Tensor,
        generator: torch.Generator,
        estimate: Estimate | None = None,
        reachable: Tensor | None = None,
        unreachable: Tensor | None = None,
        limit: int | None = None,
        model=None,
    ) -> CreationRound:
        """One creation round: the new labelled candidates, the newly rejected inputs, counts, estimates.

        Breed a brood and keep its fresh children (:meth:`fresh_children`); then, in one pass or in
        sub-batches of ``reachability.batch`` (each chosen after the teacher's answers to the last):
        skip the children the reachability rule flags (:meth:`skip_unreachable`), choose the ones to ask
        (:meth:`choose`: by novelty, estimated criticality, P(reachable)) and have the teacher label them.

        ``estimate`` (inputs -> (N,) estimated criticality, :mod:`selfteach.search.estimate`) picks the
        children to ask among the brood, and its scores of those labelled come back with them; ``reachable``/``unreachable`` (input codes of labelled and rejected
        queries) feed the reachability rule when there is one. ``limit`` caps the round's queries (what
        the run's budgets have left; ``counts.limited`` says it cut the round below ``offspring``).
        ``model`` is the learner's net, which movement lessons move the arm by.
        """
        counts = CreationCounts()
        positions, inputs = self.fresh_children(train, scores, known, generator, counts, reachable)
        rule_on = self.reachability is not None and unreachable is not None
        told = self._answers_so_far(positions, known, reachable, unreachable, rule_on)
        estimates = estimate(inputs) if estimate is not None and positions.shape[0] else None
        rule = self.reachability if rule_on else None
        batch = rule.batch if rule is not None and rule.batch else 0
        parts, rejected_parts, estimate_parts, skipped = [], [], [], 0
        asked = 0
        wanted = self.offspring if limit is None else min(self.offspring, max(0, int(limit)))
        counts.limited = int(wanted < self.offspring)
        while positions.shape[0]:
            take = wanted - asked
            if batch:
                take = min(batch, take)
            if take <= 0:
                break
            skip = self.skip_unreachable(positions, told, take, bool(batch), estimates, rule_on)
            skipped = int(skip.sum())
            cand_pos, cand_inp = positions[~skip], inputs[~skip]
            label_free = estimates[~skip] if estimates is not None else None  # the committee's own estimates
            keep = self.choose(cand_pos, label_free, told, take, bool(batch), rule_on)
            if keep.numel() == 0:
                break
            ask_pos = cand_pos[keep]
            # the movements a budget leaves this round (a critic's search spends several per goal)
            left = None if limit is None else int(limit) - counts.movements
            lessons = self.lessons.ask(ask_pos, counts, model=model, generator=generator, limit=left, known=train)
            reachable_mask = lessons.answered
            parts.append(lessons.examples)
            if label_free is not None:
                estimate_parts.append(label_free[keep][reachable_mask])
            if self.lessons.rejects_goals:
                rejected_parts.append(cand_inp[keep][~reachable_mask])
            asked += ask_pos.shape[0]
            if not batch:
                break
            # The answers join what the next sub-batch knows; the asked leave the brood.
            told = told.with_answers(ask_pos, reachable_mask)
            remaining = torch.ones(positions.shape[0], dtype=torch.bool)
            remaining[(~skip).nonzero().flatten()[keep]] = False
            positions, inputs = positions[remaining], inputs[remaining]
            estimates = estimates[remaining] if estimates is not None else None
        counts.skipped = skipped
        if not parts:
            return CreationRound(train.empty(), inputs[:0], counts)
        labelled = torch.cat(estimate_parts) if estimate_parts else None
        rejected = torch.cat(rejected_parts) if rejected_parts else inputs[:0]
        return CreationRound(Examples.cat(parts), rejected, counts, labelled)

    # ------------------------------------------------------------------ the steps of a round
    def start_region(
        self, train: Examples, known: Tensor, reachable: Tensor | None = None
    ) -> tuple[Tensor, float] | None:
        """The start region's centre (real genes, in [0, 1]) and share, or None where it is the whole box.

        The share grows linearly from ``start`` with the known inputs (labelled and rejected) to 1 at ``widen``;
        the centre is the centroid of the labelled inputs (``reachable``, else D). The region is the box shrunk
        by the share about the centre, [c (1 - share), c + share (1 - c)]: at share 1, the whole box.
        """
        if self.start >= 1.0 or self.widen <= 0 or known.shape[0] >= self.widen:
            return None
        share = self.start + (1.0 - self.start) * known.shape[0] / self.widen
        labelled = train.positions
        if reachable is not None and reachable.shape[0]:
            labelled = self.task.genomes_to_positions(reachable)[0]
        return self.positions_to_genes(labelled).mean(dim=0), share

    def fresh_children(
        self,
        train: Examples,
        scores: Tensor,
        known: Tensor,
        generator: torch.Generator,
        counts: CreationCounts,
        reachable: Tensor | None = None,
    ) -> tuple[Tensor, Tensor]:
        """(positions, inputs) of a brood's valid children not yet known (in D, C or rejected) nor twice in it:
        ``max(offspring, brood)`` bred from D and the random immigrants, within the start region where there is
        one (:meth:`start_region`: the immigrants drawn in it, the children outside it dropped before they are
        counted). Counts bred, invalid, duplicates."""
        if self.goals == "uniform":  # goals at random in the box, no parents (real genes: the box scaled to [0, 1])
            genomes = self.uniform_genomes(max(self.offspring, self.brood), generator)
        elif self.goals == "paths":  # the next goals along goal babbling's paths (movement lessons)
            paths = self.paths
            assert paths is not None  # the constructor takes them with goals=paths
            if paths.home is None:  # the paths start where D's first example, the home posture's movement, is
                paths.start(train.positions[0])
            genomes = self.positions_to_genes(paths.next(max(self.offspring, self.brood), generator))
        elif self.goals == "frontier":  # a bounded step from D's nearest example towards points drawn in the box
            targets, _ = self.genes_to_positions(self.uniform_genomes(max(self.offspring, self.brood), generator))
            goals = frontier_goals(targets.to(torch.float64), train.positions, self.step_at(len(train)))
            genomes = self.positions_to_genes(goals)
        else:
            genomes = self.breed(train, scores, generator, max(self.offspring, self.brood))
        region = self.start_region(train, known, reachable)
        if region is not None:
            centre, share = region
            low, high = centre * (1.0 - share), centre + share * (1.0 - centre)
            genomes = genomes[((genomes >= low - REGION_SLACK) & (genomes <= high + REGION_SLACK)).all(dim=1)]
        if self.immigrants:
            immigrants = self.random_genomes(self.immigrants, generator)
            if region is not None:  # the box's random genomes shrunk into the region
                immigrants = centre + share * (immigrants - centre)
            genomes = torch.cat([genomes, immigrants.to(genomes.dtype)])
        counts.bred = genomes.shape[0]
        positions, valid = self.genes_to_positions(genomes)
        valid = valid & self.task.inside(positions)  # a child outside the task's domain is no question of it
        counts.invalid = int((~valid).sum())
        positions = positions[valid]
        inputs = self.task.encode_positions(positions)
        fresh = unique_rows(inputs) & ~rows_in(inputs, known)
        counts.duplicates = int((~fresh).sum())
        return positions[fresh], inputs[fresh]

    def _answers_so_far(
        self, positions: Tensor, known: Tensor, reachable: Tensor | None, unreachable: Tensor | None, rule_on: bool
    ) -> _Answers:
        """The positions of what the teacher said so far (for the rule: reached, rejected) and of every known input."""

        def to_positions(x: Tensor) -> Tensor:
            return self.task.genomes_to_positions(x)[0] if x.shape[0] else positions[:0]

        reach = to_positions(reachable if reachable is not None else known[:0]) if rule_on else positions[:0]
        rejected = to_positions(unreachable) if rule_on and unreachable is not None else positions[:0]
        return _Answers(reach, rejected, to_positions(known))

    def skip_unreachable(
        self, positions: Tensor, told: _Answers, take: int, batch: bool, estimates: Tensor | None, rule_on: bool
    ) -> Tensor:
        """(N,) bool: the children the reachability rule judges probably unreachable, once the teacher has
        rejected something. It never starves the round: at least ``take`` are kept where the round chooses
        among the children (sub-batches, a brood, an estimate), else at least one."""
        skip = torch.zeros(positions.shape[0], dtype=torch.bool)
        rule = self.reachability
        if rule_on and rule is not None and told.rejected.shape[0]:
            risk = rule.risk(positions, told.reach, told.rejected, self.task.low, self.task.high)
            chooses = batch or self.brood > self.offspring or estimates is not None
            skip = rule.keep_at_least(risk, take if chooses else 1)
        return skip

    def choose(
        self, positions: Tensor, estimates: Tensor | None, told: _Answers, take: int, batch: bool, rule_on: bool
    ) -> Tensor:
        """Indices of the (at most) ``take`` children to ask among ``positions``.

        With no estimate: the most novel (:func:`most_novel`). With one (a committee's ``estimates``, or
        P(reachable)^weight of the logistic rule with ``reachability.weight``, or their product):
        farthest-first weighted by it (:func:`most_critical_novel`), or with ``novelty`` off the highest
        estimates. All of them when there are no more than ``take`` or the round makes no choice.
        """
        low, high = self.task.low, self.task.high  # the task's box (a fixed axis included)
        weights, power = estimates, self.power
        rule = self.reachability
        if (
            rule_on
            and rule is not None
            and rule.weight
            and told.rejected.shape[0]
            and told.reach.shape[0]
            and positions.shape[0]
        ):
            # Novelty weighted by P(reachable)^weight of the logistic rule: far, but not where the
            # teacher's rejections say the work space ends.
            reach_weight = 1.0 - rule.unreachable_probability(positions, told.reach, told.rejected, low, high)
            weights = reach_weight if weights is None else weights * reach_weight
            power = rule.weight if estimates is None else self.power
        if not (positions.shape[0] > take and (weights is not None or self.brood > self.offspring or batch)):
            return torch.arange(min(positions.shape[0], take))  # take: offspring, or what a budget left
        if weights is None:
            return most_novel(positions, told.known, take, low, high)
        if self.novelty or estimates is None:
            return most_critical_novel(positions, told.known, weights, take, low, high, power)
        return torch.sort(weights, descending=True, stable=True).indices[:take]

    def state(self) -> dict:
        """What creation carries between steps: where goal babbling's paths are (nothing otherwise)."""
        return {} if self.paths is None else {"paths": self.paths.state()}

    def load_state(self, state: dict) -> None:
        if self.paths is not None and "paths" in state:
            self.paths.load_state(state["paths"])


@dataclass
class _Answers:
    """What a creation round knows, as positions: the teacher's reached and rejected queries, every known input."""

    reach: Tensor
    rejected: Tensor
    known: Tensor

    def with_answers(self, asked: Tensor, reached: Tensor) -> _Answers:
        """Knowing also the teacher's answers to ``asked``."""
        return _Answers(
            torch.cat([self.reach, asked[reached].to(self.reach.dtype)]),
            torch.cat([self.rejected, asked[~reached].to(self.reach.dtype)]),
            torch.cat([self.known, asked.to(self.known.dtype)]),
        )
