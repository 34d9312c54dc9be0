"""selfteach: self-teaching neural networks by genetic exploration (after B.-T. Zhang, 1993)."""

from .codes import VectorCode, make_code, vector_code
from .learner import SelfTeacher
from .model_io import TrainedModel, load_model, save_model
from .network import GrowingMLP
from .resources import urdf_path
from .settings import ExperimentSettings
from .task import Examples, ExampleSpace, FunctionTeacher, GridTask, IKTask, register_task
from .teacher import KinematicTeacher, TeacherError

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
