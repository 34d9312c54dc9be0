"""Train a self-teaching network: ``python scripts/train.py +experiment=rvm1 [key=value ...]``.

Writes into Hydra's run directory: the resolved config, TensorBoard event files (tb/), metrics per
selection step (metrics.jsonl), summary.json and the trained model (model.pt). Returns the
objective (mean off-grid position error in mm, lower is better) for Hydra's sweepers.
"""

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from selfteach.config import CONFIG_DIR, register_configs, to_settings
from selfteach.experiment import run_experiment

register_configs()


@hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")
def main(cfg: DictConfig) -> float:
    settings = to_settings(cfg)  # typed: a misspelled key or a bad type fails here, before any work
    run_dir = HydraConfig.get().runtime.output_dir
    OmegaConf.save(cfg, f"{run_dir}/config.yaml", resolve=True)
    summary = run_experiment(settings, run_dir)
    print(f"stopped: {summary['stop_reason']}  h={summary['hidden']}  |D|={summary['train_size']}  "
          f"labelled={summary['labelled']}  T={summary['weight_updates']:.3e}  G={summary['grid_G']:.3f}  "
          f"pos={summary['grid_position_error_mm']:.1f}mm  off-grid={summary['offgrid_position_error_mm']:.1f}mm  "
          f"wall={summary['wall_time']:.0f}s  -> {run_dir}")
    return float(summary["objective"])


if __name__ == "__main__":
    main()
