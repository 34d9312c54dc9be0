"""A trained model's file: load_model names a missing, foreign or truncated file; predict checks what it is asked."""

from __future__ import annotations

import math

import pytest
import torch

from selfteach import load_model
from selfteach.run.model_io import ModelFileError


@pytest.fixture(scope="module")
def model(reference):
    return load_model(reference)


@pytest.mark.parametrize(
    "positions, message",
    [
        (torch.tensor([0.25, 0.05, 0.15]), "must have shape (N, 3) in metres, got (3,)"),
        (torch.rand(2, 2), "got (2, 2)"),
        (torch.rand(1, 2, 3), "got (1, 2, 3)"),
        (torch.tensor([[math.nan, 0.0, 0.1]]), "NaN or infinite values (rows [0]"),
        (torch.tensor([[0.2, 0.0, 0.1], [0.2, math.inf, 0.1]]), "NaN or infinite values (rows [1]"),
        (torch.tensor([[0.25, 0.05, 0.15], [1.0, 0.0, 0.1]]), "outside the workspace box"),
        ([[0.25, 0.05, 0.15], [1.0]], "array of numbers in metres"),
        ("abc", "array of numbers in metres, got str"),
        (None, "got NoneType"),
        (torch.tensor([[True, False, True]]), "real numbers in metres, got dtype torch.bool"),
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


def test_load_model_names_a_truncated_file(reference, tmp_path):
    data = (reference / "model.pt").read_bytes()
    (tmp_path / "model.pt").write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelFileError, match="truncated or foreign"):
        load_model(tmp_path)
