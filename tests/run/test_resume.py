"""Resume: a run stopped after k steps and resumed for k more is the run of 2k steps, bit for bit.

Runs are tiny (a 5 x 5 x 5 grid, 100 epochs a step). The same seed gives the same run; a resumed run keeps
the settings it was made with.
"""

from __future__ import annotations

import json
import os

import pytest
import torch
from helpers import LBFGS, records, same_weights, slow_except, tiny, weights, without_wall

from selfteach.build import build_learner, build_task, seed_everything
from selfteach.config.settings import ExperimentSettings
from selfteach.run.checkpoint import (
    CHECKPOINT_FILE,
    load_checkpoint,
    restore_checkpoint,
    resume_settings,
    save_checkpoint,
)
from selfteach.run.experiment import run_experiment
from selfteach.run.validation import ConfigError


@pytest.mark.parametrize("optimizer, lr", slow_except([("sgd", 0.1), ("adam", 0.01)], ("sgd", 0.1)))
def test_a_restored_learner_continues_exactly(optimizer, lr, tmp_path):
    # Growth every 10 epochs, so the network and the optimizer state change shape before the save.
    s = tiny(
        adaptation__optimizer=optimizer,
        adaptation__learning_rate=lr,
        development__interval=10,
        development__tolerance=1.0,
        network__max_hidden=30,
    )
    learner = build_learner(s, build_task(s), seed_everything(s.seed, 1))
    for _ in range(3):
        learner.run_step()
    assert learner.network.hidden_sizes[0] > 1  # it grew
    path = save_checkpoint(tmp_path / CHECKPOINT_FILE, learner, s)

    other = build_learner(s, build_task(s), seed_everything(s.seed + 1, 1))  # a different start
    restore_checkpoint(other, load_checkpoint(tmp_path))
    assert other.network.generator is other.generator  # later growth draws from the run's generator
    for p, q in zip(learner.network.parameters(), other.network.parameters()):
        assert torch.equal(p, q)
    # Optimizer state sits on the rebuilt network's Parameters, shaped like them, equal to the original.
    for group in other.optimizer.param_groups:
        assert all(any(p is q for q in other.network.parameters()) for p in group["params"])
    for p, q in zip(learner.network.parameters(), other.network.parameters()):
        for key, value in learner.optimizer.state[p].items():
            assert torch.equal(value, other.optimizer.state[q][key]), key
            if value.ndim:
                assert other.optimizer.state[q][key].shape == q.shape
    for name in ("positions", "values", "inputs", "targets", "generation"):
        assert torch.equal(getattr(learner.training_set, name), getattr(other.training_set, name))
        assert torch.equal(getattr(learner.candidates, name), getattr(other.candidates, name))
    # the generations are the steps' (selected in step 3, bred in step 1), not all 0
    assert learner.training_set.generation[-1] == 3 and learner.candidates.generation.min() >= 1
    assert (learner.counts, learner.step, learner.epochs, learner.weight_updates) == (
        other.counts,
        other.step,
        other.epochs,
        other.weight_updates,
    )
    assert learner.history == other.history
    assert torch.equal(learner.generator.get_state(), other.generator.get_state())

    for _ in range(2):  # the next steps, growth included, are the same
        a, b = learner.run_step(), other.run_step()
        assert without_wall(a) == without_wall(b)
    assert other.network.hidden_sizes == learner.network.hidden_sizes
    assert os.path.getsize(path) > 0


def test_run_of_k_steps_resumed_for_k_more_equals_a_run_of_2k(reference, tmp_path):
    run = tmp_path / "run"
    s = tiny(3)
    s.logging.tensorboard = True  # exercises the purge of what a resumed run logs again
    first = run_experiment(s, run)
    assert (first["steps"], first["stop_reason"]) == (3, "max_steps")
    assert load_checkpoint(run).step == 3
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 6
    summary = run_experiment(again, run)
    assert (summary["steps"], summary["stop_reason"]) == (6, "max_steps")
    assert records(run) == records(reference)
    assert same_weights(weights(run), weights(reference))
    assert (run / "training_set.json").read_text() == (reference / "training_set.json").read_text()
    ref_summary = json.loads((reference / "summary.json").read_text())
    assert without_wall(json.loads((run / "summary.json").read_text())) == without_wall(ref_summary)
    assert load_checkpoint(run).step == 6


# LM's phases on the tiny run cost seconds each from the third step on (its damped systems fill with subnormal
# numbers, which the CPU computes slowly), so its run is 2 + 1 steps: 6 units at the save, 11 after the resume.
@pytest.mark.parametrize("optimizer, half, steps", slow_except([("lbfgs", 3, 6), ("lm", 2, 3)], ("lbfgs", 3, 6)))
def test_an_lbfgs_run_resumed_is_bit_identical_to_one_run_through(tmp_path, optimizer, half, steps):
    """L-BFGS and LM keep no optimizer state between phases: weights, D and the RNG are all a resume needs."""
    lbfgs = {**LBFGS, "adaptation__optimizer": optimizer}
    through = run_experiment(tiny(steps, **lbfgs), tmp_path / "through")
    run = tmp_path / "halves"
    first = run_experiment(tiny(half, **lbfgs), run)
    assert first["hidden"] > 1  # it grew on convergence: the checkpoint's shapes are not the start's
    assert load_checkpoint(run).learner["optimizer"] == {}
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = steps
    summary = run_experiment(again, run)
    assert records(run) == records(tmp_path / "through")
    assert same_weights(weights(run), weights(tmp_path / "through"))
    assert without_wall(summary) == without_wall(through)
    assert weights(run)["layers.0.weight"].dtype == torch.float64  # network.dtype auto: float64 for lbfgs and lm


def test_the_same_seed_gives_the_same_run(reference, tmp_path):
    run_experiment(tiny(6), tmp_path / "same")
    assert records(tmp_path / "same") == records(reference)
    assert same_weights(weights(tmp_path / "same"), weights(reference))
    run_experiment(tiny(6, seed=1), tmp_path / "other")  # the comparison can fail
    assert records(tmp_path / "other") != records(reference)


def test_resuming_a_finished_run_does_nothing(reference, tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(2), run)
    before = records(run)
    summary = run_experiment(ExperimentSettings(resume=str(run)), run)  # its own budget: spent
    assert (summary["steps"], summary["stop_reason"]) == (2, "max_steps")
    assert records(run) == before


def test_resume_keeps_the_saved_settings_and_refuses_changes(tmp_path):
    run = tmp_path / "run"
    run_experiment(tiny(1), run)
    saved = load_checkpoint(run).settings
    asked = ExperimentSettings(resume=str(run), seed=5)
    asked.selection.lam = 7
    asked.stopping.max_steps = 9
    with pytest.raises(ConfigError) as info:
        resume_settings(saved, asked)
    text = str(info.value)
    assert "seed: 5 given, the run was made with 0" in text and "selection.lam: 7" in text
    assert "max_steps" not in text  # budgets may change
    asked = ExperimentSettings(resume=str(run))
    asked.stopping.max_steps = 9
    merged = resume_settings(saved, asked)
    assert merged.stopping.max_steps == 9 and merged.task.input_code.units == 4  # the rest is the saved run's
    assert saved.stopping.max_steps == 1  # not mutated
    with pytest.raises(ConfigError, match="seed"):
        run_experiment(ExperimentSettings(resume=str(run), seed=5), run)
