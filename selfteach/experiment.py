"""One whole run, from typed settings to a run directory: the body of ``scripts/train.py``."""

from __future__ import annotations

import json
import math
from pathlib import Path

from .build import build_learner, build_task, seed_everything
from .logger import RunLogger
from .model_io import MODEL_FILE, save_model
from .settings import ExperimentSettings

__all__ = ["run_experiment", "hparams_of", "OBJECTIVE"]

# What train.py returns to sweepers (lower is better): mean off-grid position error at the end of the run.
OBJECTIVE = "offgrid_position_error_mm"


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
        "schedule": s.creation.schedule,
        "source": s.creation.source,
        "optimizer": s.adaptation.optimizer,
        "learning_rate": s.adaptation.learning_rate,
        "momentum": s.adaptation.momentum,
        "batch_size": s.adaptation.batch_size,
        "precision": s.adaptation.precision,
        "h0": ",".join(str(h) for h in s.network.hidden),
        "output_code": s.task.output_code.kind,
    }


def run_experiment(settings: ExperimentSettings, run_dir: str | Path) -> dict:
    """Build, run to a stopping rule, and write metrics, TensorBoard logs, summary.json and the model."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    generator = seed_everything(settings.seed, settings.threads)
    task = build_task(settings)
    learner = build_learner(settings, task, generator)
    log = settings.logging
    logger = RunLogger(run_dir, tensorboard=log.tensorboard, console=log.console)
    try:
        summary = learner.run(logger.log)
        summary["objective"] = summary.get(OBJECTIVE, math.nan)
        if log.save_model:
            save_model(run_dir / MODEL_FILE, learner.network, task, settings.task, summary)
        generations = {"train_generation": learner.train_generation.tolist(),
                       "train_positions": learner.train.positions.tolist(),
                       "train_angles": learner.train.angles.tolist()}
        (run_dir / "training_set.json").write_text(json.dumps(generations))
        logger.log_hparams(hparams_of(settings), summary)
    finally:
        logger.close()
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    return summary
