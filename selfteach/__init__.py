"""selfteach: self-teaching neural networks by genetic exploration (after B.-T. Zhang, 1993).

The package reads as its loop, top to bottom (each layer imports only the ones below it):

- ``selfteach.cli``: the Hydra entry point (``selfteach-train``, ``python -m selfteach``).
- ``selfteach.analysis``: reading runs (the comparison, sweeps' summaries, the scikit-activeml peers).
- ``selfteach.run``: one experiment from settings to files (checkpoints, model files, logs, validation).
- ``selfteach.build`` and ``selfteach.learner``: the loop, ``SelfTeacher``, built from settings.
- ``selfteach.nets`` and ``selfteach.search``: the network and how it learns; how examples are made and chosen.
- ``selfteach.tasks``: what is learned (tasks, teachers, input codes, metrics).
- ``selfteach.config``: the typed settings and the rules on their values. ``selfteach.figures`` draws
  (matplotlib only; every layer may use it).
"""

from .config.resources import urdf_path
from .config.settings import ExperimentSettings
from .learner import SelfTeacher
from .nets.network import GrowingMLP
from .run.model_io import TrainedModel, load_model, save_model
from .tasks.codes import VectorCode, make_code, vector_code
from .tasks.task import Examples, ExampleSpace, FunctionTeacher, GridTask, IKTask, register_task
from .tasks.teacher import KinematicTeacher, TeacherError

__all__ = [
    "KinematicTeacher",
    "TeacherError",
    "VectorCode",
    "vector_code",
    "make_code",
    "GrowingMLP",
    "IKTask",
    "GridTask",
    "FunctionTeacher",
    "register_task",
    "Examples",
    "ExampleSpace",
    "SelfTeacher",
    "ExperimentSettings",
    "TrainedModel",
    "load_model",
    "save_model",
    "urdf_path",
]

__version__ = "0.1.0"
