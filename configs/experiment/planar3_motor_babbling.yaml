# @package _global_
# description: the planar arm (end yaw fixed): random motor babbling, θ1 and θ2 uniform in their limits
# rvm1_motor_babbling on task=planar3: the arm moves to θ1, θ2 uniform within their limits, θ3 set by
# the end-yaw rule, five a round, kept when the hand lands in the box. With one posture per position the
# net does not average branches (as on task=planar3_free); random postures spend most movements outside the box.
# Use: selfteach-train +experiment=planar3_motor_babbling stopping.max_movements=501
defaults:
  - /experiment/planar3_movement
  - _self_

name: planar3_motor_babbling
exploration:
  goals: uniform  # as planar3_random_goals
  policy: random
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
