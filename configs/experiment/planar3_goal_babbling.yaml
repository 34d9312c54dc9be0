# @package _global_
# description: the planar arm (end yaw fixed): goal babbling's w_dir x w_eff weights on random goals from home
# rvm1_goal_babbling on task=planar3: planar3_random_goals from the home posture, each movement weighted
# by w_dir x w_eff against the one before it.
# Use: selfteach-train +experiment=planar3_goal_babbling stopping.max_movements=501
defaults:
  - /experiment/planar3_random_goals
  - _self_

name: planar3_goal_babbling
exploration:
  weighting: direction_efficiency
