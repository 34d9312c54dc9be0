"""Real-valued genomes end to end: breeder-mutated children stay in the box, off-grid children are
labelled where they lie, and `+experiment=rvm1_realgenes` runs two selection steps."""

from __future__ import annotations

import json
import math

import pytest
import torch

from selfteach.build import build_task
from selfteach.cli import compose_settings
from selfteach.config.settings import CreationSettings
from selfteach.run.experiment import run_experiment
from selfteach.search.creation import Creation
from selfteach.tasks.task import Examples

REAL = ["+experiment=rvm1_realgenes", "task.input_code.levels=5", "task.offgrid_targets=0"]


@pytest.fixture(scope="module")
def task():
    return build_task(compose_settings(REAL))


def _corners(task) -> Examples:
    """A fabricated training set at the eight corners of the box (genes 0 and 1): every mutation that
    points outwards would leave the box unless it is clipped at the wall."""
    genes = torch.tensor([[a, b, c] for a in (0.0, 1.0) for b in (0.0, 1.0) for c in (0.0, 1.0)], dtype=task.dtype)
    positions = task.genomes_to_positions(genes)[0]
    return Examples(positions, torch.zeros(8, 4, dtype=task.dtype), genes, torch.zeros(8, 4, dtype=task.dtype))


def test_the_experiment_uses_real_genes_and_breeder_rate():
    s = compose_settings(["+experiment=rvm1_realgenes"])
    assert (s.task.input_code.kind, s.task.input_code.units, s.task.input_code.levels) == ("real", 1, 11)
    assert s.creation.mu == pytest.approx(1 / 3)  # 1/n for n = 3 genes
    real = compose_settings(["+experiment=rvm1_real"])
    assert (real.task.input_code.kind, s.task.output_code, s.network) == (
        "thermometer",
        real.task.output_code,
        real.network,
    )


def test_breeder_mutation_keeps_children_inside_the_box(task):
    assert task.input_code.continuous and task.num_inputs == 3
    creation = Creation(task, CreationSettings(mu=1.0, offspring=20))
    g = torch.Generator().manual_seed(0)
    genomes = creation.breed(_corners(task), torch.ones(8, dtype=torch.float64), g, count=4000)
    assert genomes.shape == (4000, 3)
    positions, valid = task.genomes_to_positions(genomes)
    assert valid.all()
    # (the box of the input code is float32: its walls are the box to 1e-8 m)
    assert bool(((positions >= task.low - 1e-7) & (positions <= task.high + 1e-7)).all())
    on_wall = (genomes == 0) | (genomes == 1)
    assert 0.3 < on_wall.float().mean() < 0.7  # outward moves end on the wall, inward ones inside
    levels = task.input_code.value_to_level(positions)
    assert ((levels - levels.round()).abs() > 1e-3).any(dim=1).float().mean() > 0.3  # off the grid


def test_off_grid_children_are_labelled_where_they_lie(task):
    creation = Creation(task, CreationSettings(mu=1.0, offspring=64))
    g = torch.Generator().manual_seed(1)
    train = task.space.examples.take(torch.arange(0, len(task.space.examples), 7))
    scores = torch.ones(len(train), dtype=torch.float64)
    made = creation.round(train, scores, train.inputs, g)
    examples, counts = made.examples, made.counts
    assert counts.labelled == len(examples) > 10 and counts.invalid == 0
    levels = task.input_code.value_to_level(examples.positions.double())
    # Children keep the genes they were bred with: most lie off the grid (those of unmutated genes, or
    # of steps whose α are all zero, stay on it), and none was moved onto it.
    assert ((levels - levels.round()).abs() > 1e-6).any(dim=1).float().mean() > 0.5
    assert torch.allclose(task.encode_positions(examples.positions), examples.inputs)
    reached = task.teacher.forward(examples.angles.double())
    assert (reached - examples.positions.double()).norm(dim=1).max() <= task.teacher.tolerance


@pytest.mark.slow
def test_a_real_genome_run_runs_two_steps(tmp_path):
    s = compose_settings(
        [
            "+experiment=rvm1_realgenes",
            "task.offgrid_targets=20",
            "stopping.max_steps=2",
            "logging.console=false",
            "logging.tensorboard=false",
            "logging.checkpoint=false",
            "logging.figures=false",
        ]
    )
    summary = run_experiment(s, tmp_path)
    assert (summary["stop_reason"], summary["steps"]) == ("max_steps", 2)
    records = [json.loads(line) for line in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert records[-1]["search/bred"] > 0 and records[-1]["search/invalid"] == 0
    assert all(math.isfinite(r["offgrid/position_error_mm"]) for r in records)
    positions = torch.tensor(
        json.loads((tmp_path / "training_set.json").read_text())["train_positions"], dtype=torch.float64
    )
    levels = build_task(s).input_code.value_to_level(positions)
    assert ((levels - levels.round()).abs() > 1e-3).any(dim=1).sum() >= 1  # bred off the grid, labelled there


# --------------------------------------------- real genes, thermometer inputs (creation.genes: real)
THERMO = ["+experiment=rvm1_realgenes_thermo", "task.input_code.units=4", "task.offgrid_targets=0"]


def test_real_genes_with_a_thermometer_input_code_breed_coordinates_inside_the_box():
    s = compose_settings(THERMO)
    assert (s.creation.genes, s.task.input_code.kind) == ("real", "thermometer")
    task = build_task(s)
    creation = Creation(task, CreationSettings(mu=1.0, offspring=20, genes="real"))
    genes = torch.tensor([[a, b, c] for a in (0.0, 1.0) for b in (0.0, 1.0) for c in (0.0, 1.0)], dtype=torch.float64)
    positions = creation.genes_to_positions(genes)[0]
    train = Examples(
        positions,
        torch.zeros(8, 4, dtype=task.dtype),
        task.encode_positions(positions),
        torch.zeros(8, 4, dtype=task.dtype),
    )
    assert torch.allclose(creation.positions_to_genes(train.positions), genes, atol=1e-6)  # genes <-> positions
    children = creation.breed(train, torch.ones(8, dtype=torch.float64), torch.Generator().manual_seed(0), count=4000)
    assert children.shape == (4000, 3)  # one gene per coordinate, not the 12 thermometer units
    assert bool(((children >= 0) & (children <= 1)).all())
    assert 0.3 < ((children == 0) | (children == 1)).double().mean() < 0.7  # clipped at the walls, or inside
    again = creation.breed(train, torch.ones(8, dtype=torch.float64), torch.Generator().manual_seed(0), count=4000)
    assert torch.equal(children, again)


def test_real_genes_with_thermometer_inputs_are_labelled_where_they_lie(tmp_path):
    s = compose_settings(
        THERMO
        + [
            "task.offgrid_targets=10",
            "stopping.max_steps=3",
            "logging.console=false",
            "logging.tensorboard=false",
            "logging.checkpoint=false",
            "logging.figures=false",
        ]
    )
    summary = run_experiment(s, tmp_path)
    assert (summary["stop_reason"], summary["steps"]) == ("max_steps", 3) and summary["labelled"] > 5
    task = build_task(s)
    positions = torch.tensor(
        json.loads((tmp_path / "training_set.json").read_text())["train_positions"], dtype=torch.float64
    )
    levels = task.input_code.value_to_level(task.coordinates(positions))
    assert ((levels - levels.round()).abs() > 1e-3).any(dim=1).sum() >= 1  # bred off the grid, labelled there
    units = task.encode_positions(positions.to(task.dtype))
    assert ((units > 1e-6) & (units < 1 - 1e-6)).any()  # ... and coded by fractional thermometer units


def test_real_genes_need_an_input_code_that_codes_between_levels():
    from selfteach.run.validation import ConfigError, validate_settings

    with pytest.raises(ConfigError, match=r"creation\.genes: 'real' labels children where they lie.*binary"):
        validate_settings(compose_settings(THERMO + ["task.input_code.kind=binary"]))
