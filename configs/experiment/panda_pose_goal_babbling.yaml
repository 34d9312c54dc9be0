# @package _global_
# description: goal babbling on the Panda's pose: pose6_goal_babbling on task=panda_pose
# pose6_goal_babbling (its lessons, creation and learner) on the redundant seven-joint Panda (configs/task/panda_pose.yaml):
# movements start from the ready posture (the task's home), every joint clamped to Franka's limits, and the
# example is the flange pose the movement reached, by forward kinematics alone; the home posture rule holds
# one posture per pose (as panda_pose_movement, docs/METHOD.md §14).
# Its learner and schedule: configs/learner/deep_5000.yaml (growth in depth to two layers, λ = 20, phases
# between steps capped at 500 iterations), for budgets up to 5,000 lessons.
# Use: selfteach-train +experiment=panda_pose_goal_babbling stopping.max_movements=5001
defaults:
  - /experiment/pose6
  - /learner: deep_5000  # growth in depth, on a schedule that fits 5,000 lessons
  - override /task: panda_pose
  - _self_

name: panda_pose_goal_babbling
lessons: movement  # as pose6_movement
exploration:
  noise: 0.03  # as panda_pose_movement
  posture: home  # as panda_pose_movement
  goals: uniform
  weighting: direction_efficiency
creation:
  brood: 0
  offspring: 5
  reachability:
    enabled: false  # as pose6_movement
selection:
  strategy: random
stopping:
  final_fit: true  # as pose6_movement
