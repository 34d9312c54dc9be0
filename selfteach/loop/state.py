"""A learner's state as a checkpoint holds it: everything needed to continue a run exactly.

``learner`` is a ``selfteach.learner.SelfTeacher`` (which calls these from its ``state_dict``/``load_state_dict``)."""

from __future__ import annotations

import time
from dataclasses import asdict
from typing import Any

from ..nets.ensemble import network_from_state
from ..nets.scaling import ScaledNetwork
from ..search.counts import CreationCounts
from ..search.sources import Sets
from ..tasks.examples import Examples
from .records import PhaseTimers

__all__ = ["learner_state", "load_learner_state"]


def learner_state(learner: Any) -> dict:
    """Everything needed to continue this run exactly: weights, optimizer, D, C, counters, RNG, the parts' state."""
    return {
        "network": learner.network.state(),
        "optimizer": learner.optimizer.state_dict(),
        "train": learner.training_set.as_dict(),
        "candidates": learner.candidates.as_dict(),
        "rejected": learner.rejected,
        "counts": asdict(learner.counts),
        "step": learner.step,
        "epochs": learner.epochs,
        "weight_updates": learner.weight_updates,
        "elapsed": learner.wall_time,
        "timers": dict(learner.timers.seconds),
        "history": [dict(r) for r in learner.history],  # copies: resume() edits the last record
        "stop_reason": learner.stop_reason,
        "message": learner.message,
        "final_fitted": learner.final_fitted,
        "generator": learner.generator.get_state(),
        "scaling": learner.scaling.state(),
        "lessons": learner.lessons.state(),
        "creation": {} if learner.creation is None else learner.creation.state(),
        "full_fits": learner.full_fits.state(),
    }


def load_learner_state(learner: Any, state: dict) -> None:
    """Continue from ``state_dict()``. ``learner.network``, ``learner.model`` and ``learner.optimizer`` become new objects:
    re-read them after this call, never keep the old ones."""
    # The rebuilt network grows from the learner's generator, as the original did.
    learner.network = network_from_state(state["network"], generator=learner.generator)
    learner.scaling.load_state(state["scaling"])
    learner.model = ScaledNetwork(learner.network, learner.scaling)
    # A fresh optimizer lists the Parameters in the network's order, which is the order the saved
    # one had (growth swaps Parameters in place), so the saved state maps onto the right tensors.
    learner.optimizer = learner.adaptation.make_optimizer(learner.network)
    learner.optimizer.load_state_dict(state["optimizer"])
    counts = CreationCounts(**state["counts"])
    train, candidates = Examples.from_dict(state["train"]), Examples.from_dict(state["candidates"])
    if state.get("weights") is not None:  # saved before examples carried their weights
        train, candidates = train.weighted(state["weights"]), candidates.weighted(state["candidate_weights"])
    learner.sets = Sets(train, candidates, state["rejected"], counts)
    learner.step, learner.epochs, learner.weight_updates = state["step"], state["epochs"], state["weight_updates"]
    learner.elapsed = state["elapsed"]
    learner.timers = PhaseTimers(state["timers"])
    learner._start = time.perf_counter()
    learner.history = [dict(r) for r in state["history"]]
    learner.stop_reason, learner.message = state["stop_reason"], state["message"]
    learner.final_fitted = bool(state["final_fitted"])
    learner.generator.set_state(state["generator"])
    learner.lessons.load_state(state.get("lessons") or {})
    if learner.creation is not None:
        learner.creation.load_state(state.get("creation") or state.get("lessons") or {})
    learner.full_fits.load_state(state.get("full_fits"), learner.history)
