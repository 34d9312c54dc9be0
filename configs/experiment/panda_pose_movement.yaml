# @package _global_
# description: the Panda teaches itself its pose (no IK teacher): pose6_movement on task=panda_pose
# pose6_movement (its lessons, creation and learner) on the redundant seven-joint Panda (configs/task/panda_pose.yaml):
# movements start from the ready posture (the task's home), every joint clamped to Franka's limits, and the
# example is the flange pose the movement reached, by forward kinematics alone. One posture per pose
# (docs/METHOD.md §14): the home posture rule sends the net's answer pulled back to the ready posture along
# its pose's self-motion, and its 0.03 rad noise only where it moves the flange
# (exploration.posture=free: the answer plus noise in every joint, whose postures walk apart).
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
  noise: 0.03  # radians a joint, before the posture rule keeps the part that moves the flange
  posture: home  # the answer pulled home along its pose's self-motion, the noise only where it moves the flange
  wasted: reject  # as pose6_movement: a wasted movement's goal is rejected, and the reachability rule learns from it
stopping:
  final_fit: true  # as pose6_movement
