"""Development: the test that decides when the net grows (eq. 9), and the rule that says how: in width or in depth."""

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

    How a stage grows (:meth:`plan`, :meth:`grow`): without growth in depth (``max_layers`` None, the
    paper) it widens hidden layer ``layer`` by ν. With growth in depth it widens the *top* hidden layer
    by ν while that layer holds fewer than ``deepen_at`` units (None: ``network.max_hidden``); once it
    holds them, it inserts a new top layer of ``new_layer`` units (None: ν; :meth:`GrowingMLP.insert`,
    function preserving through a skip readout) while the net has fewer than ``max_layers`` hidden
    layers; at ``max_layers`` the top layer widens on to ``network.max_hidden``. The rule reads the net's
    shape alone, so it keeps no state: a resumed run, whose net is restored with its shape, decides as
    the original did.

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
        self.max_layers = None if settings.max_layers is None else int(settings.max_layers)
        self.deepen_at = None if settings.deepen_at is None else int(settings.deepen_at)
        self.new_layer = self.nu if settings.new_layer is None else int(settings.new_layer)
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

    def plan(self, network) -> tuple[str, int, int] | None:
        """The growth a stage would take now: ``("widen", layer, units)``, ``("insert", top, units)`` (a new
        layer above hidden layer ``top``) or None when nothing may grow (the layer the rule would widen is at
        its cap). A widening below ``deepen_at`` stops at it (fewer than ν units if ν would pass it)."""
        if self.max_layers is None:
            return ("widen", self.layer, self.nu) if network.can_grow(self.layer) else None
        top = len(network.hidden_sizes) - 1
        width = network.hidden_sizes[top]
        limit = network.max_hidden if self.deepen_at is None else self.deepen_at
        if len(network.hidden_sizes) < self.max_layers and limit is not None:
            if width < limit and network.can_grow(top):
                return ("widen", top, min(self.nu, limit - width))
            return ("insert", top, self.new_layer)
        return ("widen", top, self.nu) if network.can_grow(top) else None

    def can_grow(self, network) -> bool:
        """Whether a stage could grow ``network`` now (:meth:`plan` is not None)."""
        return self.plan(network) is not None

    def grow(self, network, optimizer=None) -> int:
        """Take one development stage on ``network`` (:meth:`plan`); the units it added (0: none could be).

        ``optimizer`` (SGD, Adam) is retargeted by a widening; an insertion is refused with one (the
        settings allow growth in depth with the converged optimisers only, which keep no state)."""
        step = self.plan(network)
        if step is None:
            return 0
        kind, layer, units = step
        if kind == "widen":
            return network.grow(units, layer) if optimizer is None else network.grow(units, layer, optimizer)
        if optimizer is not None:
            raise ValueError("growth in depth replaces the output layer: it needs adaptation.optimizer=lbfgs or lm")
        return network.insert(units)

    def after_convergence(self, error: float, network, stages: int, steps: int = 1) -> bool:
        """A phase converged with the precision not reached at ``error``; True if ν units should be added.

        ``stages``: development stages already taken in this phase; ``steps``: the selection steps the
        phase stands for (a full fit after capped phases that were not asked). No growth when development
        is off, nothing may grow (:meth:`plan`), the per-step cap (times ``steps``) is spent, or the previous
        growth of this phase lowered the converged error by less than ``min_gain`` of it.
        """
        if not self.enabled or not self.can_grow(network):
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
