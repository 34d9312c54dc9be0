# @package _global_
# description: random motor babbling: joint angles uniform in their limits, hand down, kept when the hand lands in the box
# A baseline of rvm1_movement (docs/METHOD.md §12): the arm moves to joint angles drawn uniformly
# within their limits (the wrist pitch set by the hand-down rule), whatever the goal, five a round; a
# movement whose hand lands in the box joins D, the rest are wasted movements. Direct inverse modelling
# on random movements (Jordan & Rumelhart 1992), with the same learner.
# Use: selfteach-train +experiment=rvm1_motor_babbling stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_motor_babbling
exploration:
  goals: uniform  # as rvm1_random_goals
  policy: random
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
