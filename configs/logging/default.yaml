# Logging: what a run writes into its run dir.
defaults:
  - base_logging

tensorboard: true
console: true
save_model: true
checkpoint: true  # a checkpoint after every selection step, for resume
figures: true  # the paper's figures 8-10 as PNG in the run dir and in TensorBoard
