# @package _global_
# description: the UR5 teaches itself its pose (no IK teacher): bred goals, the net's answer plus noise, the movement's own pose
# pose6's creation and learner with lessons from the arm's own movements (docs/METHOD.md §12), as
# rvm1_movement on the RV-M1: creation breeds goal poses with real genes (μ = 1/6, a brood of 200 and
# 1,000 immigrants a round, the start region widened by 300 movements), the arm moves by the net's
# answer for each goal plus Gaussian noise of 0.1 rad per joint (every joint clamped to its limits), and
# the example is the flange pose the movement reached, by forward kinematics alone (PoseTask.move): the
# position and the rotation vector about the nominal orientation. A movement whose pose leaves the task's
# domain (the box and the 30° ball) is a wasted lesson. No reachability rule: every movement's pose is
# reachable, and an unreached goal costs no teacher query. Criticality (eq. 10) picks the λ movements
# that join D; the final fit trains on every kept movement. Runs end at stopping.max_movements.
# Use: selfteach-train +experiment=pose6_movement stopping.max_movements=1001
defaults:
  - /experiment/pose6
  - _self_

name: pose6_movement
lessons: movement
exploration:
  noise: 0.1
creation:
  reachability:
    enabled: false  # a movement's pose is reachable by construction
stopping:
  final_fit: true
