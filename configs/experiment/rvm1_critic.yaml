# @package _global_
# description: a critic instead of a teacher: only the distance from goal to hand is told; the angles are searched by the arm's movements
# Type 5 of Zhang's learning types (docs/METHOD.md §12): creation breeds goals as rvm1_movement does
# (a brood of 200, the 5 farthest from every known position searched), and for each goal the arm
# searches its joint angles by a genetic search seeded from the net's answer (4 trials a generation,
# 0.1 rad of initial spread), each trial one movement of which it is told only the distance from the
# goal. The goal is kept with the best angles once within 1 mm, or given up after 200 movements.
# Probe, 40 reference targets, start 0.15 rad off the true angles: 37 of 40 kept, 120 movements each.
# Use: selfteach-train +experiment=rvm1_critic stopping.max_movements=501
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_critic
lessons: critic
exploration:
  noise: 0.1
  population: 4
  trials: 200
  tolerance: 1.0e-3
creation:
  offspring: 5
