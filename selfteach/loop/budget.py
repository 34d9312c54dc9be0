"""What a run may spend and which stopping rule ends it (METHOD.md §2, §10): the budgets of StoppingSettings."""

from __future__ import annotations

from ..config.errors import ConfigError
from ..config.settings import StoppingSettings
from ..search.counts import CreationCounts

__all__ = ["Budget", "STOP_REASONS", "BUDGETS", "FINAL_FIT_AFTER"]

STOP_REASONS = (
    "target_g",
    "max_queries",
    "max_labels",
    "max_steps",
    "max_seconds",
    "max_movements",
    "converged",
    "exhausted",
    "interrupted",
    "non_finite",
)
# The stopping rules of StoppingSettings: a run they stopped may be resumed with a larger budget.
BUDGETS = ("target_g", "max_queries", "max_labels", "max_steps", "max_seconds", "max_movements")
# The budgets after which stopping.final_fit trains once more on every labelled example (target_g met
# needs no more training).
FINAL_FIT_AFTER = ("max_queries", "max_labels", "max_steps", "max_seconds", "max_movements")


class Budget:
    """What a run may still spend and which stopping rule ends it: the rules of StoppingSettings (METHOD.md §2).

    The query and label budgets are hard (METHOD.md §10): creation asks, and a pool picks, at most
    :meth:`left` queries, so neither is ever exceeded. The counts are the learner's (``CreationCounts``).
    """

    def __init__(self, stopping: StoppingSettings, moves: bool = False) -> None:
        self.stopping = stopping
        self.moves = moves  # the lessons are movements (LessonSource.moves): max_movements counts those

    def movements(self, counts: CreationCounts) -> int:
        """Lessons so far: the arm's movements, or (lessons that are not movements) the teacher's queries."""
        return counts.movements if self.moves else counts.queries

    def left(self, counts: CreationCounts) -> int:
        """Lessons the budgets still allow: the fewest of the queries, the labels and the movements left."""
        s = self.stopping
        return max(
            0,
            min(
                s.max_queries - counts.queries, s.max_labels - counts.labelled, s.max_movements - self.movements(counts)
            ),
        )

    def spent(self, counts: CreationCounts) -> str | None:
        """The lessons' budget that is used up ('max_queries', then 'max_labels', then 'max_movements'), or None."""
        if counts.queries >= self.stopping.max_queries:
            return "max_queries"
        if counts.labelled >= self.stopping.max_labels:
            return "max_labels"
        if self.movements(counts) >= self.stopping.max_movements:
            return "max_movements"
        return None

    def stop_reason(self, g: float, counts: CreationCounts, step: int, seconds: float) -> str | None:
        """The first rule that stops the run after step ``step`` measured G = ``g`` (NaN, an unevaluated step,
        never meets target_g), ``seconds`` into it; None: go on."""
        s = self.stopping
        if g >= s.target_g:
            return "target_g"
        spent = self.spent(counts)
        if spent is not None:
            return spent
        if step >= s.max_steps:
            return "max_steps"
        if seconds >= s.max_seconds:
            return "max_seconds"
        return None

    def empty_reason(self, counts: CreationCounts) -> str:
        """Why a step that found no candidate to select ends the run: creation stops at a spent budget, so
        that budget; else creation could make nothing new (``exhausted``)."""
        return self.spent(counts) or "exhausted"

    def final_fit_after(self, reason: str | None) -> bool:
        """Whether ``stopping.final_fit`` moves C into D once more after a run stopped for ``reason``."""
        return bool(self.stopping.final_fit) and reason in FINAL_FIT_AFTER

    @staticmethod
    def may_resume(reason: str | None) -> bool:
        """Whether a run stopped for ``reason`` may go on under larger budgets (``BUDGETS``)."""
        return reason in BUDGETS

    def refuse_up_front(self, counts: CreationCounts, method: str | None) -> None:
        """Raise ConfigError if what a run spends before its first step (``counts``) is over a budget.

        ``method`` names what labels the whole grid up front (passive training, selection by eq. 10 from
        the pool): it cannot keep a smaller budget. None: only the seed examples were asked."""
        s = self.stopping
        for key, spent, budget in (
            ("max_queries", counts.queries, s.max_queries),
            ("max_labels", counts.labelled, s.max_labels),
            ("max_movements", self.movements(counts), s.max_movements),
        ):
            if spent <= budget:
                continue
            if method is None:
                problem = (
                    f"stopping.{key}={budget} is below the {spent} {key[4:]} the seed examples cost before the "
                    f"first step; raise stopping.{key} or lower seed_examples"
                )
            else:
                problem = (
                    f"stopping.{key}={budget} is below the {spent} {key[4:]} that {method} spends before its "
                    f"first step (it labels the whole grid up front); raise stopping.{key} or pick a method "
                    "that labels as it goes"
                )
            raise ConfigError([problem], "a budget this method cannot keep")
