# @package _global_
# description: the planar arm (end yaw fixed): movements towards goals drawn at random in the box (no creation)
# planar3_free_random_goals on task=planar3: the movement rule and learner of planar3_movement, five goals
# a round uniform in the box, every movement that lands in the box learned.
# Use: selfteach-train +experiment=planar3_random_goals stopping.max_movements=501
defaults:
  - /experiment/planar3_free_random_goals
  - override /task: planar3
  - _self_

name: planar3_random_goals
