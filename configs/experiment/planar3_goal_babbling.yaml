# @package _global_
# description: the planar arm (end yaw fixed): goal babbling's w_dir x w_eff weights on random goals from home
# rvm1_goal_babbling on task=planar3: planar3_random_goals (the movement rule and learner of
# planar3_movement, five goals a round uniform in the box) from the home posture, each movement weighted
# by w_dir x w_eff against the one before it.
# Use: selfteach-train +experiment=planar3_goal_babbling stopping.max_movements=501
defaults:
  - /experiment/planar3_movement
  - _self_

name: planar3_goal_babbling
exploration:
  goals: uniform  # as planar3_random_goals
  weighting: direction_efficiency
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
