# The comparison on the UR5's position (3 inputs, the orientation held; task=pose6_position), the control of pose6 for the effect of dimension: self-teaching against random picks on a box that cannot be listed
# (task.grid: false: a pool is random samples of the box, creation.pool_samples), at equal teacher
# queries and labels. Read by selfteach.analysis.methods; each method is configs/experiment/<name>.yaml.
# Its twin is pose6, of 6 inputs: the same methods, budgets and learner.

# The tables' budgets; the last is every run's label budget, and the query budget below is the same, so
# every run stops at its queries (a label costs at least one query).
label_budgets: [51, 101, 251, 501, 1001, 2501, 5001]
# The output code (the experiments' own) is said for the GP, which otherwise takes rvm1_real's.
budget: [stopping.max_queries=5001, stopping.target_g=1.1, stopping.max_seconds=7200, stopping.final_fit=true,
  task.output_code.levels=361]
# The reference set's position errors (mm) of the convergence-speed table.
speed_levels: [100.0, 50.0, 25.0, 10.0]
# --quick: a few steps of each method (the real input code has one unit per coordinate, so the default
# quick budget's 4 units per coordinate would not fit it).
quick:
  - task.offgrid_targets=50
  - adaptation.max_iterations=200
  - stopping.max_steps=10
  - stopping.max_seconds=60
  - stopping.target_g=1.1
  - stopping.max_queries=51
  - stopping.final_fit=true
  - task.output_code.levels=361
# The queries each method needs to reach twice this method's final error, and their ratio to its own.
reach: pose6_position_random_box
# The default set: self-teaching, random picks from the box and from the reachable poses (the oracle),
# and the ensemble of five.
default: [pose6_position, pose6_position_random_box, pose6_position_random, pose6_position_k5]
# family: the figures' colour; pool: box, random samples of the box (an unreachable pick costs a query),
# or reachable, the oracle's (only the answered samples); learner: single or ensemble.
# The Gaussian process (selfteach/analysis/gp.py) beside them, from the box's random samples and the
# oracle's (the pool: 1,000 of them, GPSettings.pool_samples): `--peers` runs these.
peers: [gp_random_box, gp_random]
methods:
  pose6_position: {family: self-teaching}
  pose6_position_committee: {family: self-teaching}
  pose6_position_k5: {family: self-teaching, learner: ensemble}
  pose6_position_random_box: {family: pool, pool: box}
  pose6_position_random: {family: pool}
  # growth in depth (docs/METHOD.md §13) as pose6_deep_wide: a second layer of 20 inserted at 50 units, cap 100
  pose6_position_deep:
    family: self-teaching
    experiment: pose6_position
    overrides: [network.max_hidden=100, development.max_layers=2, development.deepen_at=50, development.new_layer=20]
    description: "pose6_position growing in depth, as pose6_deep_wide"
