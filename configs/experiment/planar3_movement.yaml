# @package _global_
# description: the planar arm (end yaw fixed along -y) teaches itself from its own movements
# rvm1_movement on task=planar3 (docs/TASKS.md "A redundant arm"): creation breeds goals in the flat
# box, the arm moves by the net's answer for each goal plus 0.1 rad of noise on θ1 and θ2, θ3 set by the
# end-yaw rule (θ3 = end yaw - θ1 - θ2) and every joint clamped to its limits, and the example is where
# the hand went with the angles that took it there. The learner and noise of planar3_free_movement, so
# that the two planar arms differ by the end-yaw rule alone.
# Use: selfteach-train +experiment=planar3_movement stopping.max_movements=501
defaults:
  - /experiment/planar3_free_movement
  - override /task: planar3
  - _self_

name: planar3_movement
