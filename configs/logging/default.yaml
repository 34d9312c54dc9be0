# Logging: what a run writes into its run dir.
defaults:
  - base_logging

tensorboard: true
console: true
save_model: true
