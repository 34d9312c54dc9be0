# The comparison on the six-joint UR5's pose (6 inputs: position and a rotation vector within 30°, task=pose6): self-teaching against random picks on a box that cannot be listed
# (task.grid: false: a pool is random samples of the box, creation.pool_samples), at equal teacher
# queries and labels. Read by selfteach.analysis.methods; each method is configs/experiment/<name>.yaml.
# Its twin is pose6_position, its control of 3 inputs: the same methods, budgets and learner.

# The tables' budgets; the last is every run's label budget, and the query budget below is the same, so
# every run stops at its queries (a label costs at least one query).
label_budgets: [51, 101, 251, 501, 1001, 2501, 5001]
# The output code (the experiments' own) is said for the GP, which otherwise takes rvm1_real's.
budget: [stopping.max_queries=5001, stopping.target_g=1.1, stopping.max_seconds=7200, stopping.final_fit=true,
  task.output_code.levels=361]
# The task's other metric the report gives at equal queries too (PoseTask.metric_names).
metrics: [orientation_error_deg]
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
reach: pose6_random_box
# The default set: self-teaching, random picks from the box and from the reachable poses (the oracle),
# the ensemble of five, and the learner that grows in depth.
default: [pose6, pose6_random_box, pose6_random, pose6_k5, pose6_deep_wide]
# family: the figures' colour; pool: box, random samples of the box (an unreachable pick costs a query),
# or reachable, the oracle's (only the answered samples); learner: single or ensemble.
# The Gaussian process (selfteach/analysis/gp.py) beside them, from the box's random samples and the
# oracle's (the pool: 1,000 of them, GPSettings.pool_samples): `--peers` runs these.
peers: [gp_random_box, gp_random]
methods:
  pose6: {family: self-teaching}
  pose6_committee: {family: self-teaching}
  pose6_k5: {family: self-teaching, learner: ensemble}
  pose6_deep: {family: self-teaching, description: "pose6 growing in depth: a second layer of 5 inserted at 50 units"}
  pose6_deep_wide: {family: self-teaching, description: "pose6 growing in depth: a second layer of 20 inserted at 50 units"}
  pose6_random_box: {family: pool, pool: box}
  pose6_random: {family: pool}
  # The small-budget study (docs/REPRODUCTION.md §8): the oracle's picks under the learner changed one way each,
  # beside the GP on the same kind of picks (gp_random).
  pose6_random_k5:
    family: pool
    learner: ensemble
    experiment: pose6_random
    overrides: [network.members=5]
    description: "random reachable picks, the ensemble of five"
  pose6_random_decay:
    family: pool
    experiment: pose6_random
    overrides: [adaptation.weight_decay=0.001]
    description: "random reachable picks, weight decay 0.001"
  pose6_random_deep:
    family: pool
    experiment: pose6_random
    overrides: [development.max_layers=2, development.deepen_at=20, development.new_layer=20, network.max_hidden=100]
    description: "random reachable picks, a second layer of 20 inserted at 20 units"
