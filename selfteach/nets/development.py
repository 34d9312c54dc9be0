"""Development: the test that decides when the hidden layer grows (eq. 9)."""

from __future__ import annotations

from ..config.settings import DevelopmentSettings

__all__ = ["Development"]


class Development:
    """Watches the training error every Δt epochs and says when the network should grow by ν units.

    eq. 9: ΔE(t) = E(t−Δt) − E(t); ΔE_sum(t) = ΔE(t) + ½ ΔE_sum(t−Δt); ΔE_avg = ΔE_sum / (N·O).
    The paper says the net grows when ΔE_avg "exceeds" the tolerance; growth is meant for a stalled
    net, so (METHOD.md 5.1) it grows when ΔE_avg falls *below* the tolerance while the desired
    precision is not reached. After a growth the history starts afresh, giving the new units Δt
    epochs to show what they do before the next test.

    ``criterion="relative"`` compares ΔE_avg with E_avg = E / (N·O) instead: grow when the error
    fell by less than ``tolerance`` of itself per Δt epochs. The absolute test never fires on a
    diverse training set whose error keeps falling slowly; the relative one does.

    With a converged optimiser (L-BFGS) eq. 9 reads "the phase converged above the precision"
    (docs/METHOD.md §5.1): :meth:`after_convergence` decides then. Growth stops on its own when the
    last ν units lowered the converged error by less than ``min_gain`` of it: more units no longer help.

    Built from its :class:`~selfteach.config.settings.DevelopmentSettings`, which hold the defaults.
    """

    def __init__(self, settings: DevelopmentSettings) -> None:
        self.nu = int(settings.nu)
        self.interval = int(settings.interval)
        self.tolerance = float(settings.tolerance)
        self.enabled = bool(settings.enabled)
        self.layer = int(settings.layer)
        self.max_stages_per_step = settings.max_stages_per_step
        self.criterion = settings.criterion
        self.min_gain = float(settings.min_gain)
        self.after_budget = bool(settings.after_budget)
        self.reset()

    def reset(self) -> None:
        """Forget the error history (a new adaptation phase, or a growth, starts one).

        Every adaptation phase starts with a reset, so nothing of it lives from one step to the next and a
        checkpoint holds none of it."""
        self.previous_error: float | None = None
        self.delta_sum = 0.0
        self.delta_avg: float | None = None
        self.converged_error: float | None = None  # the converged error before the last growth

    def due(self, epoch: int) -> bool:
        return self.enabled and epoch > 0 and epoch % self.interval == 0

    def observe(self, error: float, num_examples: int, num_outputs: int) -> bool:
        """Take the training error E at a test epoch; True if the network should grow now."""
        if self.previous_error is None:
            self.previous_error = error
            return False
        delta = self.previous_error - error
        self.delta_sum = delta + 0.5 * self.delta_sum
        self.delta_avg = self.delta_sum / (num_examples * num_outputs)
        self.previous_error = error
        if self.criterion == "relative":
            return self.delta_avg < self.tolerance * error / (num_examples * num_outputs)
        return self.delta_avg < self.tolerance

    def after_convergence(self, error: float, network, stages: int, steps: int = 1) -> bool:
        """A phase converged with the precision not reached at ``error``; True if ν units should be added.

        ``stages``: development stages already taken in this phase; ``steps``: the selection steps the
        phase stands for (a full fit after capped phases that were not asked). No growth when development
        is off, the layer is at ``max_hidden``, the per-step cap (times ``steps``) is spent, or the previous
        growth of this phase lowered the converged error by less than ``min_gain`` of it.
        """
        if not self.enabled or not network.can_grow(self.layer):
            return False
        if self.max_stages_per_step is not None and stages >= self.max_stages_per_step * steps:
            return False
        if (
            stages > 0
            and self.converged_error is not None
            and self.converged_error - error < self.min_gain * self.converged_error
        ):
            return False
        self.converged_error = error
        return True
