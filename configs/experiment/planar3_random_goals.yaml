# @package _global_
# description: the planar arm (end yaw fixed): movements towards goals drawn at random in the box (no creation)
# rvm1_random_goals on task=planar3: the movement rule and learner of planar3_movement, five goals a
# round uniform in the box, every movement that lands in the box learned.
# Use: selfteach-train +experiment=planar3_random_goals stopping.max_movements=501
defaults:
  - /experiment/planar3_movement
  - _self_

name: planar3_random_goals
exploration:
  goals: uniform
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
