# @package _global_
# description: random motor babbling: joint angles uniform in their limits, hand down, kept when the hand lands in the box
# A baseline of rvm1_movement (docs/METHOD.md §12): the arm moves to joint angles drawn uniformly
# within their limits (the wrist pitch set by the hand-down rule), whatever the goal; a movement
# whose hand lands in the box joins D (about 13 % on the RV-M1), the rest are wasted movements. Direct
# inverse modelling on random movements (Jordan & Rumelhart 1992), with the same learner.
# Use: selfteach-train +experiment=rvm1_motor_babbling stopping.max_movements=251
defaults:
  - /experiment/rvm1_random_goals
  - _self_

name: rvm1_motor_babbling
exploration:
  policy: random
