"""The tiny run several test files share: a few seconds, on a 5 x 5 x 5 grid (not itself a test module)."""

from selfteach.config.settings import CodeSettings, ExperimentSettings


def tiny(steps: int = 6, **changes) -> ExperimentSettings:
    """A run of a few seconds: thermometer 4 units per coordinate (125 grid points), 100 epochs a step.

    ``changes`` set nested fields by ``section__name`` (``adaptation__optimizer="lbfgs"``).
    """
    s = ExperimentSettings()
    s.task.input_code = CodeSettings("thermometer", 4)
    s.task.offgrid_targets = 20
    s.adaptation.max_epochs = 100
    s.stopping.max_steps = steps
    s.stopping.max_seconds = 600.0
    s.logging.console = False
    s.logging.tensorboard = False
    s.logging.figures = False
    for key, value in changes.items():
        obj = s
        *parents, last = key.split("__")
        for p in parents:
            obj = getattr(obj, p)
        setattr(obj, last, value)
    return s
