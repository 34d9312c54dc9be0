"""One whole run, from typed settings to a run directory: the body of ``selfteach-train``."""

from __future__ import annotations

import math
from pathlib import Path

import torch

from ..build import build_learner, build_task, seed_everything
from ..config.settings import ExperimentSettings
from .checkpoint import CHECKPOINT_FILE, Checkpointer, load_checkpoint, resume_settings
from .files import METRICS_FILE, write_run_files
from .logger import RunLogger
from .model_io import MODEL_FILE, save_model
from .validation import validate_settings

__all__ = ["run_experiment", "hparams_of", "OBJECTIVE", "objective_key"]

# What selfteach-train returns to sweepers (lower is better): the task's objective on its reference set at
# the end of the run; for an arm the mean off-grid position error.
OBJECTIVE = "offgrid_position_error_mm"


def objective_key(task) -> str:
    """The summary key of ``task``'s objective: ``offgrid_`` + its ``objective`` metric."""
    return f"offgrid_{getattr(task, 'objective', 'position_error_mm')}"


def hparams_of(s: ExperimentSettings) -> dict:
    """The settings a sweep varies, flat, for the HParams dashboard and sweep tables."""
    return {
        "method": s.method,
        "seed": s.seed,
        "lam": s.selection.lam,
        "strategy": s.selection.strategy,
        "nu": s.development.nu,
        "interval": s.development.interval,
        "growth_tolerance": s.development.tolerance,
        "mu": s.creation.mu,
        "offspring": s.creation.offspring,
        "brood": s.creation.brood,
        "schedule": s.creation.schedule,
        "source": s.creation.source,
        "optimizer": s.adaptation.optimizer,
        "learning_rate": s.adaptation.learning_rate,
        "weight_decay": s.adaptation.weight_decay,
        "rtol": s.adaptation.rtol,
        "output_activation": s.network.output_activation,
        "inputs": s.network.inputs,  # what the net reads and emits (METHOD.md §9)
        "input_scaling": s.network.input_scaling,
        "target_scaling": s.network.target_scaling,
        "momentum": s.adaptation.momentum,
        "batch_size": s.adaptation.batch_size,
        "precision": s.adaptation.precision,
        "h0": ",".join(str(h) for h in s.network.hidden),
        "output_code": s.task.output_code.kind,
        "task": s.task.name,
    }


def run_experiment(settings: ExperimentSettings, run_dir: str | Path) -> dict:
    """Build, run to a stopping rule, and write metrics, TensorBoard logs, summary.json and the model.

    Settings are validated first (``ConfigError`` lists every problem). A checkpoint is kept after
    every completed step (``logging.checkpoint``). With ``settings.resume`` (a run directory) the run
    continues from its checkpoint with the saved settings (only ``stopping.*`` and ``logging.*`` may
    change, see ``resume_settings``); ``selfteach-train`` passes that directory as ``run_dir``, so the
    run goes on in place: metrics.jsonl is continued and TensorBoard picks up at the step. A Ctrl-C or a
    non-finite loss stops the run at the last completed step (stop_reason ``interrupted`` or
    ``non_finite`` with ``message``); that step's state is what the checkpoint, model and summary hold.
    """
    validate_settings(settings)
    resumed = load_checkpoint(settings.resume) if settings.resume else None
    if resumed is not None:
        settings = resume_settings(resumed.settings, settings)
        validate_settings(settings)  # the saved run's files (the URDF) must still be there
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    generator = seed_everything(settings.seed, settings.threads)
    task = build_task(settings)
    learner = build_learner(settings, task, generator)
    log = settings.logging
    checkpoints = Checkpointer(run_dir / CHECKPOINT_FILE, settings, enabled=log.checkpoint)
    purge = checkpoints.start(learner, resumed, run_dir / METRICS_FILE)
    logger = RunLogger(
        run_dir, tensorboard=log.tensorboard, console=log.console, append=resumed is not None, purge_step=purge
    )
    try:
        if resumed is not None and log.console:
            print(f"resuming {resumed.path} at step {learner.step}: {learner.stop_reason or 'going on'}")
        if resumed is not None and learner.history:
            logger.log(learner.history[-1])  # again: raising a budget completes this step's record
        summary = learner.run(checkpoints.after_step(learner, logger.log))
        if checkpoints.roll_back(learner):  # stopped mid-step: back to the last completed one
            summary = learner.summary()
            logger.rewind(learner.history)  # a step logged but not kept (Ctrl-C before its checkpoint) is gone
        summary["checkpoint_step"] = checkpoints.step if log.checkpoint else None
        summary["objective"] = summary.get(objective_key(task), math.nan)
        summary["objective_key"] = objective_key(task)
        if log.save_model:
            save_model(run_dir / MODEL_FILE, learner.network, task, settings.task, summary, learner.scaling)
        if log.figures and learner.history:  # the paper's figures 8-10: PNG in run_dir and TensorBoard images
            from ..figures import run_figures, save_figures

            save_figures(
                run_figures(
                    learner.history,
                    learner.training_set.positions,
                    learner.training_set.generation,
                    learner.training_set.values,
                    task,
                    settings.name,
                    network=learner.model,
                ),
                run_dir,
                logger.log_image,
                learner.step,
            )
        logger.log_hparams(hparams_of(settings), summary)
    finally:
        logger.close()
    # What the job really ran with: parallel launchers must not oversubscribe the cores (tests/analysis/test_sweeps.py).
    summary["torch_threads"] = torch.get_num_threads()
    write_run_files(
        run_dir,
        summary,
        train_positions=learner.training_set.positions.tolist(),
        train_generation=learner.training_set.generation.tolist(),
        train_angles=learner.training_set.values.tolist(),
    )
    return summary
