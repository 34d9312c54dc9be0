# @package _global_
# description: the redundant planar arm: goal babbling's w_dir x w_eff weights on random goals from home
# rvm1_goal_babbling on task=planar3_free: planar3_free_random_goals (the movement rule and learner of
# planar3_free_movement, five goals a round uniform in the box) from the home posture, each movement
# weighted by w_dir x w_eff against the one before it. On a redundant arm w_eff favours the postures
# that move the hand most per radian, so among the ways of reaching a position the efficient one weighs most.
# Use: selfteach-train +experiment=planar3_free_goal_babbling stopping.max_movements=1001
defaults:
  - /experiment/planar3_free_movement
  - _self_

name: planar3_free_goal_babbling
exploration:
  goals: uniform  # as planar3_free_random_goals
  weighting: direction_efficiency
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
