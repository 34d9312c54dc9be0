"""What the net reads and emits (METHOD.md §9, selfteach/nets/scaling.py): coordinates apart from the genome's
code, centred inputs, targets standardised on D; carried by checkpoints, resume and model.pt."""

from __future__ import annotations

import pytest
import torch
from helpers import LBFGS, SCALED, records, tiny

from selfteach import load_model
from selfteach.build import build_learner
from selfteach.config.settings import ExperimentSettings
from selfteach.nets.network import GrowingMLP
from selfteach.nets.scaling import ScaledNetwork, Scaling
from selfteach.run.checkpoint import load_checkpoint
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError, validate_settings
from selfteach.tasks.codes import vector_code


def test_coordinates_are_the_decoded_position_scaled_to_the_box():
    code = vector_code("thermometer", 4, [0.0, -1.0], [2.0, 1.0])
    values = torch.tensor([[0.0, -1.0], [2.0, 1.0], [1.0, 0.5]], dtype=torch.float64)
    units = code.encode(values)
    s = Scaling.of_code(code, "coordinates", "centred")
    assert s.num_features(code.units) == 2
    assert torch.allclose(s.features(units), torch.tensor([[-1.0, -1.0], [1.0, 1.0], [0.0, 0.5]], dtype=torch.float64))
    box = Scaling.of_code(code, "coordinates", "none")
    assert torch.allclose(box.features(units), torch.tensor([[0.0, 0.0], [1.0, 1.0], [0.5, 0.75]], dtype=torch.float64))
    centred_code = Scaling.of_code(code, "code", "centred")
    assert centred_code.num_features(code.units) == 8
    assert torch.equal(centred_code.features(units), 2 * units - 1)


@pytest.mark.parametrize("kind", ["standard", "pooled"])
def test_refitting_the_target_scale_keeps_the_function_and_standardises_d(kind):
    g = torch.Generator().manual_seed(0)
    core = GrowingMLP(3, 4, hidden=[5], generator=g, dtype=torch.float64, output_activation="identity")
    net = ScaledNetwork(core, Scaling("code", "none", kind))
    x = torch.rand(30, 3, generator=g, dtype=torch.float64)
    first = torch.rand(10, 4, generator=g, dtype=torch.float64) * torch.tensor([1.0, 0.1, 0.5, 2.0]) + 3.0
    net.refit_targets(first)
    scaled = net.scaling.scale_targets(first)
    assert torch.allclose(scaled.mean(dim=0), torch.zeros(4, dtype=torch.float64), atol=1e-12)
    spread = scaled.std(dim=0, unbiased=False)
    if kind == "standard":
        assert torch.allclose(spread, torch.ones(4, dtype=torch.float64))
    else:  # one common spread: the units keep their relative scales
        assert torch.allclose(spread.pow(2).mean(), torch.tensor(1.0, dtype=torch.float64))
        assert spread[3] > 5 * spread[1]
    assert torch.allclose(net.scaling.unscale(scaled), first)
    before = net(x)
    weight = core.layers[-1].weight.clone()
    second = torch.cat([first, torch.rand(5, 4, generator=g, dtype=torch.float64) * 4.0 - 1.0])
    net.refit_targets(second)  # a new D: a new scale, the same function
    assert not torch.equal(core.layers[-1].weight, weight)
    assert torch.allclose(net(x), before, atol=1e-12, rtol=1e-12)


def test_precision_maps_to_the_widest_unit():
    s = Scaling("code", "none", "standard")
    s.fit_targets(torch.tensor([[0.0, 0.0], [0.2, 0.8]], dtype=torch.float64))  # stds 0.1 and 0.4
    assert s.precision(0.01) == pytest.approx(0.01 / 0.4)
    assert Scaling().precision(0.01) == 0.01


def test_scaling_settings_are_checked_by_validation():
    s = ExperimentSettings()
    s.network.target_scaling = "standard"  # sigmoid outputs: no linear map back
    with pytest.raises(ConfigError, match="network.target_scaling"):
        validate_settings(s)
    s = ExperimentSettings()
    s.network.inputs = "positions"
    with pytest.raises(ConfigError, match="network.inputs: must be one of"):
        validate_settings(s)
    s = ExperimentSettings()
    s.network.input_scaling = "minmax"
    with pytest.raises(ConfigError, match="network.input_scaling: must be one of"):
        validate_settings(s)


def test_a_scaled_run_learns_and_its_model_file_predicts_angles_in_the_tasks_units(tmp_path):
    settings = tiny(6, **LBFGS, **SCALED)
    summary = run_experiment(settings, tmp_path / "run")
    learner = build_learner(tiny(1, **LBFGS, **SCALED))
    task = learner.task
    model = load_model(tmp_path / "run")
    assert model.core.in_features == 3 and model.scaling.inputs == "coordinates"
    saved = torch.load(tmp_path / "run" / "model.pt", weights_only=True)["scaling"]
    assert saved["target_scaling"] == "standard" and torch.equal(model.scaling.std, saved["std"])
    angles = model.predict(task.offgrid.positions)
    error = float((angles.double() - task.offgrid.angles.double()).abs().mean()) * 180 / torch.pi
    assert error == pytest.approx(summary["offgrid_angle_error_deg"], rel=1e-4)
    # the same untrained net, through the same map: far worse (the bound is one it cannot meet)
    with torch.no_grad():
        raw = learner.model(task.offgrid.inputs)
    untrained_error = (
        float((task.decode_angles(raw).double() - task.offgrid.angles.double()).abs().mean()) * 180 / torch.pi
    )
    assert error < 0.5 * untrained_error


def test_a_scaled_lbfgs_run_resumed_is_bit_identical_to_one_run_through(tmp_path):
    through = run_experiment(tiny(6, **LBFGS, **SCALED), tmp_path / "through")
    run = tmp_path / "halves"
    run_experiment(tiny(3, **LBFGS, **SCALED), run)
    state = load_checkpoint(run).learner["scaling"]
    assert state["target_scaling"] == "standard" and state["std"] is not None
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    summary = run_experiment(again, run)
    assert records(run) == records(tmp_path / "through")
    a = torch.load(run / "model.pt", weights_only=True)
    b = torch.load(tmp_path / "through" / "model.pt", weights_only=True)
    assert all(
        torch.equal(a["network"]["state_dict"][k], b["network"]["state_dict"][k]) for k in a["network"]["state_dict"]
    )
    assert torch.equal(a["scaling"]["mean"], b["scaling"]["mean"]) and torch.equal(
        a["scaling"]["std"], b["scaling"]["std"]
    )
    assert summary["offgrid_position_error_mm"] == through["offgrid_position_error_mm"]
