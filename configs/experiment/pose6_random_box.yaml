# @package _global_
# description: random samples of the UR5's pose (6 inputs) box (each asked when picked; unreachable picks cost a query)
# Baseline without the oracle on a box that cannot be listed (task.grid: false): the λ examples of a
# step are drawn at random from the pool of random samples of the box (creation.pool_samples at a time,
# drawn from the run's generator); each pick is a teacher query, and an unreachable one returns no label,
# as an unreachable child does for self-teaching. The learner of pose6.
# Use: selfteach-train +experiment=pose6_random_box
defaults:
  - /experiment/pose6
  - _self_

name: pose6_random_box
creation:
  source: pool
  pool: box
selection:
  strategy: random
