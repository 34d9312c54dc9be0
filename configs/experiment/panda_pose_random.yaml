# @package _global_
# description: random reachable samples of the Panda's pose (6 inputs) box (the oracle: it never wastes a query)
# pose6_random on the Panda (configs/task/panda_pose.yaml), its settings copied onto pose6 (on
# pose6_random the chain of experiments would be four deep): random samples of the box, of which only
# those the teacher answers join the pool (it is told which poses the arm can reach, for free); each
# pick is a query and is labelled. The learner of panda_pose (pose6's).
# Its learner and schedule: configs/learner/deep_5000.yaml (growth in depth to two layers, λ = 20, phases
# between steps capped at 500 iterations), for budgets up to 5,000 lessons.
# Use: selfteach-train +experiment=panda_pose_random
defaults:
  - /experiment/pose6
  - /learner: deep_5000  # growth in depth, on a schedule that fits 5,000 lessons
  - override /task: panda_pose
  - _self_

name: panda_pose_random
creation:
  source: pool
  pool: reachable
selection:
  strategy: random
