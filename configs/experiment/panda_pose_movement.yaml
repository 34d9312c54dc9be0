# @package _global_
# description: the Panda teaches itself its pose (no IK teacher): pose6_movement on task=panda_pose
# pose6_movement (its lessons, creation and learner) on the redundant seven-joint Panda (configs/task/panda_pose.yaml):
# movements start from the ready posture (the task's home), every joint clamped to Franka's limits, and the
# example is the flange pose the movement reached, by forward kinematics alone. The exploration noise is
# 0.03 rad a joint: on seven joints a part of it moves the arm along the postures of one pose, and the
# examples' postures drift apart with it (docs/METHOD.md §14).
# Its learner and schedule: configs/learner/deep_5000.yaml (growth in depth to two layers, λ = 20, phases
# between steps capped at 500 iterations), for budgets up to 5,000 lessons.
# Use: selfteach-train +experiment=panda_pose_movement stopping.max_movements=5001
defaults:
  - /experiment/pose6
  - /learner: deep_5000  # growth in depth, on a schedule that fits 5,000 lessons
  - override /task: panda_pose
  - _self_

name: panda_pose_movement
lessons: movement  # as pose6_movement
exploration:
  noise: 0.03  # radians: less than pose6_movement's 0.1, whose null-space share walks the postures apart
  wasted: reject  # as pose6_movement: a wasted movement's goal is rejected, and the reachability rule learns from it
stopping:
  final_fit: true  # as pose6_movement
