# @package _global_
# description: the UR5 teaches itself its pose (no IK teacher): bred goals, the net's answer plus noise, the movement's own pose
# pose6's creation with lessons from the arm's own movements (docs/METHOD.md §12), as rvm1_movement on
# the RV-M1: creation breeds goal poses with real genes (μ = 1/6, a brood of 200 and 1,000 immigrants a
# round, the start region widened by 300 movements), the arm moves by the net's answer for each goal plus
# Gaussian noise of 0.1 rad per joint (every joint clamped to its limits), and the example is the flange
# pose the movement reached, by forward kinematics alone (PoseTask.move): the position and the rotation
# vector about the nominal orientation. A movement whose pose leaves the task's domain (the box and the
# 30° ball) counts as a lesson and joins nothing; its goal is rejected (exploration.wasted: reject): never
# bred again, and pose6's reachability rule learns from it which children to skip.
# Criticality (eq. 10) picks the λ movements that join D; the final fit trains on every kept movement.
# The learner grows in depth (configs/learner/deep_wide.yaml). Runs end at stopping.max_movements.
# Use: selfteach-train +experiment=pose6_movement stopping.max_movements=1001
defaults:
  - /experiment/pose6
  - /learner: deep_wide
  - _self_

name: pose6_movement
lessons: movement
exploration:
  noise: 0.1
  wasted: reject  # a wasted movement's goal is rejected, and the reachability rule learns from it
stopping:
  final_fit: true
