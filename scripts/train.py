"""Train a self-teaching network: ``python scripts/train.py +experiment=rvm1 [key=value ...]``.

Writes into Hydra's run directory: the resolved config, TensorBoard event files (tb/), metrics per
selection step (metrics.jsonl), summary.json, the trained model (model.pt) and a checkpoint after
every step (checkpoint.pt; ``resume=<run dir>`` continues the run there). Returns the
objective (mean off-grid position error in mm, lower is better) for Hydra's sweepers.
"""

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from selfteach.checkpoint import FAULTS, CheckpointError
from selfteach.config import CONFIG_DIR, register_configs, to_settings
from selfteach.experiment import run_experiment
from selfteach.validation import ConfigError

register_configs()


@hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")
def main(cfg: DictConfig) -> float:
    settings = to_settings(cfg)  # typed: a misspelled key or a bad type fails here, before any work
    # resume=<run dir> goes on in that directory, with the settings saved there (README "Resuming and faults").
    run_dir = settings.resume or HydraConfig.get().runtime.output_dir
    if not settings.resume:
        OmegaConf.save(cfg, f"{run_dir}/config.yaml", resolve=True)
    try:
        summary = run_experiment(settings, run_dir)
    except (ConfigError, CheckpointError) as err:  # the message names every bad key or file
        raise SystemExit(f"error: {err}") from None
    print(f"stopped: {summary['stop_reason']}  h={summary['hidden']}  |D|={summary['train_size']}  "
          f"labelled={summary['labelled']}  T={summary['weight_updates']:.3e}  G={summary['grid_G']:.3f}  "
          f"pos={summary['grid_position_error_mm']:.1f}mm  off-grid={summary['offgrid_position_error_mm']:.1f}mm  "
          f"wall={summary['wall_time']:.0f}s  -> {run_dir}")
    if summary["stop_reason"] in FAULTS:
        print(f"{summary['message'] or 'interrupted'}\nthe checkpoint holds step {summary['checkpoint_step']}; "
              f"resume: python scripts/train.py resume={run_dir}", file=sys.stderr)
        if HydraConfig.get().mode == RunMode.RUN:  # a sweep goes on with its other jobs
            raise SystemExit(130 if summary["stop_reason"] == "interrupted" else 1)
    return float(summary["objective"])


if __name__ == "__main__":
    main()
