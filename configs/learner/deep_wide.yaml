# @package _global_
# The learner of pose6_deep_wide for budgets up to about 1,000 lessons (docs/METHOD.md §13): growth in depth,
# the hidden layer widening by ν = 5 to 50 units, then a second layer of 20 inserted above it (function
# preserving, a skip readout) that widens to network.max_hidden = 100; every phase to convergence, as pose6.
# Use in an experiment's defaults: `- /learner: deep_wide` (after the experiment it builds on).
network:
  max_hidden: 100
development:
  max_layers: 2
  deepen_at: 50
  new_layer: 20
