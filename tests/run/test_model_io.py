"""A trained model's file: load_model names a missing, foreign or truncated file; predict checks what it is asked,
against the task's own domain (a pose task's ball of rotations), naming what is out in metres and degrees."""

from __future__ import annotations

import math

import pytest
import torch

from selfteach import load_model
from selfteach.cli import compose_settings
from selfteach.nets.network import GrowingMLP
from selfteach.run.model_io import ModelFileError, save_model
from selfteach.tasks.task import build_task_of, input_code_of


@pytest.fixture(scope="module")
def model(reference):
    return load_model(reference)


@pytest.mark.parametrize(
    "positions, message",
    [
        (
            torch.tensor([0.25, 0.05, 0.15]),
            "must have shape (N, 3), one column per coordinate of the task's box (x, y, z in metres), got (3,)",
        ),
        (torch.rand(2, 2), "got (2, 2)"),
        (torch.rand(1, 2, 3), "got (1, 2, 3)"),
        (torch.tensor([[math.nan, 0.0, 0.1]]), "NaN or infinite values (rows [0]"),
        (torch.tensor([[0.2, 0.0, 0.1], [0.2, math.inf, 0.1]]), "NaN or infinite values (rows [1]"),
        (torch.tensor([[0.25, 0.05, 0.15], [1.0, 0.0, 0.1]]), "row 1: x = 1 m is above the box's 0.36 m"),
        ([[0.25, 0.05, 0.15], [1.0]], "array of numbers, x, y, z in metres"),
        ("abc", "array of numbers, x, y, z in metres, got str"),
        (None, "got NoneType"),
        (torch.tensor([[True, False, True]]), "real numbers, x, y, z in metres, got dtype torch.bool"),
        (torch.tensor([[0.25 + 1j, 0.05, 0.15]]), "complex64"),
    ],
)
def test_predict_rejects_bad_input_clearly(model, positions, message):
    with pytest.raises(ValueError) as info:
        model.predict(positions)
    assert message in str(info.value)


def test_predict_flags_or_clamps_rows_outside_the_box(model):
    inside = [0.25, 0.05, 0.15]
    p = torch.tensor([inside, [1.0, 0.0, 0.1], [math.nan, 0.0, 0.1], [0.2, -math.inf, 0.1]])
    flags = model.inside(p)
    assert flags.tolist() == [True, False, False, False]
    nan = model.predict(p, outside="nan")
    assert nan.shape == (4, 4)
    assert torch.isfinite(nan[0]).all() and torch.isnan(nan[1:]).all()
    assert torch.equal(nan[0], model.predict(p[:1])[0])  # the good row is answered as on its own
    clamped = model.predict(p[:2], outside="clamp")
    assert torch.equal(clamped[1], model.predict(torch.tensor([[0.36, 0.0, 0.1]]))[0])
    with pytest.raises(ValueError, match="NaN"):
        model.predict(p, outside="clamp")
    with pytest.raises(ValueError, match="outside must be"):
        model.predict(p[:1], outside="ignore")
    assert model.predict(torch.zeros(0, 3)).shape == (0, 4)
    assert model.predict([inside]).shape == (1, 4)  # lists are fine


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: None, "no model file at"),
        (lambda p: p.write_text("hello"), "not a readable model file"),
        (lambda p: torch.save({"format": "other"}, p), "not a selfteach model file"),
        (lambda p: torch.save({"format": "selfteach-model/1", "network": {}}, p), "damaged selfteach model"),
    ],
)
def test_load_model_names_a_missing_or_foreign_file(tmp_path, make, message):
    path = tmp_path / "model.pt"
    make(path)
    with pytest.raises(ModelFileError, match=message) as info:
        load_model(path)
    assert str(path) in str(info.value)


def test_load_model_names_a_task_class_it_cannot_import(reference, tmp_path):
    payload = torch.load(reference / "model.pt", weights_only=True)
    payload["task"]["kind"] = "no_such_module:Task"
    torch.save(payload, tmp_path / "model.pt")
    with pytest.raises(ModelFileError, match="task class cannot be loaded.*cannot import module 'no_such_module'"):
        load_model(tmp_path)


def test_load_model_names_a_truncated_file(reference, tmp_path):
    data = (reference / "model.pt").read_bytes()
    (tmp_path / "model.pt").write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelFileError, match="truncated or foreign"):
        load_model(tmp_path)


# ------------------------------------------------------------------------------- a pose model's domain
@pytest.fixture(scope="module")
def pose6(tmp_path_factory):
    """The pose6 task and a model of it saved and loaded back (an untrained net: the domain is the subject)."""
    settings = compose_settings(["+experiment=pose6", "task.offgrid_targets=5"]).task
    task = build_task_of(settings)
    network = GrowingMLP(
        input_code_of(settings).units, task.output_code.units, generator=torch.Generator().manual_seed(0)
    )
    path = save_model(tmp_path_factory.mktemp("pose6") / "model.pt", network, task, settings)
    return task, load_model(path)


def rotation(degrees: float, direction=(1.0, 1.0, 1.0)) -> list[float]:
    """A rotation vector (radians) of ``degrees`` about ``direction``."""
    d = torch.tensor(direction, dtype=torch.float64)
    return (d / d.norm() * math.radians(degrees)).tolist()


def test_a_pose_models_inside_is_the_tasks_own(pose6):
    task, model = pose6
    g = torch.Generator().manual_seed(1)
    points = task.low + (task.high - task.low) * torch.rand(400, 6, generator=g, dtype=torch.float64)
    flags = model.inside(points)
    assert torch.equal(flags, task.inside(points))
    assert 0 < int(flags.sum()) < 400  # both kinds of rows were asked
    # 50° about (1, 1, 1): each component 28.9°, inside the box's ±30°, outside the task's 30° ball
    fifty = [-0.45, 0.0, 0.25, *rotation(50.0)]
    assert all(abs(v) < math.radians(30.0) for v in fifty[3:])
    assert model.inside([fifty, [-0.45, 0.0, 0.25, *rotation(29.0)]]).tolist() == [False, True]


def test_a_pose_model_refuses_or_nans_a_rotation_outside_the_ball_naming_it_in_degrees(pose6):
    _, model = pose6
    good, fifty = [-0.45, 0.0, 0.25, *rotation(20.0)], [-0.45, 0.0, 0.25, *rotation(50.0)]
    with pytest.raises(ValueError) as info:
        model.predict([good, fifty])
    message = str(info.value)
    assert "1 position outside the task's domain" in message
    assert "row 1: |(r_x, r_y, r_z)| = 50° is longer than 30° (r_x = 28.87°, r_y = 28.87°, r_z = 28.87°)" in message
    assert "row 0" not in message
    nan = model.predict([good, fifty], outside="nan")
    assert torch.isfinite(nan[0]).all() and torch.isnan(nan[1]).all()
    assert torch.equal(nan[0], model.predict([good])[0])
    # clamp: the rotation shortened to the ball's 30°, along its own axis
    clamped = model.predict([fifty], outside="clamp")
    assert torch.allclose(clamped, model.predict([[-0.45, 0.0, 0.25, *rotation(30.0 - 1e-9)]]), atol=1e-6)


def test_a_pose_model_names_each_coordinate_out_of_its_box_in_its_unit(pose6):
    _, model = pose6
    with pytest.raises(ValueError) as info:
        model.predict([[0.3, 0.0, 0.25, 0.0, 0.0, math.radians(-40.0)]])
    message = str(info.value)
    assert "row 0: x = 0.3 m is above the box's 0 m, r_z = -40° is below the box's -30°" in message
    with pytest.raises(
        ValueError,
        match=r"shape \(N, 6\), one column per coordinate of the task's box \(x, y, z in metres, r_x, r_y, r_z",
    ):
        model.predict([[0.3, 0.0, 0.25]])
