"""What several test files share: the repository's root and the tiny run of a few seconds on a 5 x 5 x 5 grid.

Importable from every test folder (pyproject.toml's ``pythonpath``); not itself a test module.
"""

from pathlib import Path

from selfteach.config.settings import CodeSettings, ExperimentSettings

ROOT = Path(__file__).resolve().parents[1]

# The converged learner on the tiny run: L-BFGS, linear outputs, growth one stage a step (pass as **LBFGS).
LBFGS = dict(
    adaptation__optimizer="lbfgs",
    adaptation__stop_at_precision=False,
    adaptation__precision=0.02,
    network__output_activation="identity",
    development__max_stages_per_step=1,
)
# What the shared learner reads and emits (METHOD.md §9): the decoded position centred, z-scored targets.
SCALED = dict(network__inputs="coordinates", network__input_scaling="centred", network__target_scaling="standard")


def tiny(steps: int = 6, **changes) -> ExperimentSettings:
    """A run of a few seconds: thermometer 4 units per coordinate (125 grid points), 100 epochs a step.

    ``changes`` set nested fields by ``section__name`` (``adaptation__optimizer="lbfgs"``).
    """
    s = ExperimentSettings()
    s.task.input_code = CodeSettings("thermometer", 4)
    s.task.offgrid_targets = 20
    s.adaptation.max_iterations = 100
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
