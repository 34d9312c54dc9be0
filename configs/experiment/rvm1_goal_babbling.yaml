# @package _global_
# description: goal babbling's weights: random goals from the home posture, each movement weighted by w_dir x w_eff
# Goal babbling (Rolf, Steil & Gienger 2010) on the project's learner (docs/METHOD.md §12): rvm1_random_goals
# (movements from the home posture, the seed example, towards goals drawn uniformly in the box, five a
# round, by the net's answer plus 0.3 rad of noise), each movement weighted in adaptation by
# w_dir x w_eff against the movement before it (selfteach.search.lessons.direction_efficiency_weights),
# the weights of D scaled to mean 1. Not as published: the goals are not along continuous paths, there
# are no returns to the home posture, and the net is refitted by L-BFGS every five movements rather
# than updated online after each.
# Use: selfteach-train +experiment=rvm1_goal_babbling stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_goal_babbling
exploration:
  goals: uniform  # as rvm1_random_goals
  weighting: direction_efficiency
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
