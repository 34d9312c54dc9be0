# @package _global_
# description: random samples of the Panda's pose (6 inputs) box (each asked when picked; unreachable picks cost a query)
# pose6_random_box on the Panda (configs/task/panda_pose.yaml), its settings copied onto pose6 (on
# pose6_random_box the chain of experiments would be four deep): the λ examples of a step are drawn at
# random from the pool of random samples of the box (creation.pool_samples at a time, drawn from the
# run's generator); each pick is a teacher query, and an unreachable one returns no label, as an
# unreachable child does for self-teaching. The learner of panda_pose (pose6's).
# Its learner and schedule: configs/learner/deep_5000.yaml (growth in depth to two layers, λ = 20, phases
# between steps capped at 500 iterations), for budgets up to 5,000 lessons.
# Use: selfteach-train +experiment=panda_pose_random_box
defaults:
  - /experiment/pose6
  - /learner: deep_5000  # growth in depth, on a schedule that fits 5,000 lessons
  - override /task: panda_pose
  - _self_

name: panda_pose_random_box
creation:
  source: pool
  pool: box
selection:
  strategy: random
