# @package _global_
# description: the redundant planar arm: random motor babbling, joint angles uniform in their limits
# rvm1_motor_babbling on task=planar3_free: the arm moves to joint angles uniform within their limits,
# five a round, kept when the hand lands in the box. Direct inverse modelling on random movements: a
# position is reached by many postures, the net fits their mean, and the mean of postures on a
# one-parameter family is no posture of it (Jordan & Rumelhart 1992): its angles put the hand off the target.
# Use: selfteach-train +experiment=planar3_free_motor_babbling stopping.max_movements=1001
defaults:
  - /experiment/planar3_free_movement
  - _self_

name: planar3_free_motor_babbling
exploration:
  goals: uniform  # as planar3_free_random_goals
  policy: random
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
