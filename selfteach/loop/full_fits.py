"""``adaptation.full_fit_every``: which selection steps train fully (and may grow) and which train capped."""

from __future__ import annotations

__all__ = ["FullFits"]


class FullFits:
    """The schedule of full fits: a step is one once the labelled examples have reached a multiple of ``every``
    since the last full fit; between them adaptation is capped at ``adaptation.step_iterations`` and the net
    does not grow. ``every`` None: no schedule (every phase may grow). The schedule keeps its own state (the
    last full fit's step and labelled count), which a checkpoint carries, so a resumed run decides as the
    original did."""

    def __init__(self, every: int | None) -> None:
        self.every = every
        self.last_step = 0  # the step of the last full fit; 0: none yet
        self.last_labelled: int | None = None  # the labelled examples at it

    @property
    def scheduled(self) -> bool:
        return self.every is not None

    def due(self, labelled: int) -> bool:
        """Whether a step with ``labelled`` examples labelled so far is a full fit."""
        if self.every is None:
            return False
        done = 0 if self.last_labelled is None else self.last_labelled // self.every
        return labelled // self.every > done

    def steps_since(self, step: int) -> int:
        """The selection steps a full fit at ``step`` stands for: it and the capped ones since the last full fit."""
        return step - self.last_step

    def mark(self, step: int, labelled: int) -> None:
        """Step ``step`` was a full fit, with ``labelled`` examples labelled when it adapted."""
        self.last_step, self.last_labelled = step, labelled

    def state(self) -> dict:
        return {"last_step": self.last_step, "last_labelled": self.last_labelled}

    def load_state(self, state: dict | None, history: list[dict]) -> None:
        """Restore from ``state``; a checkpoint saved before the schedule kept state reads its records instead."""
        if state is not None:
            self.last_step, self.last_labelled = state["last_step"], state["last_labelled"]
            return
        last = next((r for r in reversed(history) if r.get("train/full_fit")), None)
        self.last_step = 0 if last is None else last["step"]
        self.last_labelled = None if last is None else last["search/labelled"]
