"""What creation rounds count: the lessons asked and what came of them (one dataclass the loop and the lessons share)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CreationCounts"]


@dataclass
class CreationCounts:
    """What creation rounds made and threw away."""

    bred: int = 0  # offspring produced by crossover and mutation
    invalid: int = 0  # bit strings that decode to no valid input
    duplicates: int = 0  # already in D, in C, already rejected, or twice in one brood
    queries: int = 0  # offspring sent to the teacher
    unreachable: int = 0  # queried, but the teacher could not reach or solve them
    labelled: int = 0  # queried and labelled: they joined C
    skipped: int = 0  # not queried: judged probably unreachable by creation.reachability
    limited: int = 0  # rounds that asked fewer than creation.offspring because a budget had less left
    movements: int = 0  # movements of the arm (lessons=movement; each also one of the queries)

    def add(self, other: CreationCounts) -> None:
        for k in self.__dataclass_fields__:
            setattr(self, k, getattr(self, k) + getattr(other, k))
