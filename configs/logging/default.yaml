# Logging: what a run writes into its run dir.
defaults:
  - base_logging

tensorboard: true
console: true
save_model: true
checkpoint: true  # a checkpoint after every selection step, for resume
figures: true  # the paper's figures 8-10 as PNG in the run dir and in TensorBoard
# Grid and off-grid metrics every k selection steps, and always at the step the run stops on; the
# steps between record NaN for them, and stopping.target_g is tested on evaluated steps only.
eval_every: 1
# mm: evaluated records also hold offgrid/coverage, the share of reference targets reached within it (an arm)
coverage_mm: null
