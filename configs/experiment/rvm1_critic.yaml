# @package _global_
# description: a critic instead of a teacher: only the distance from goal to hand is told; the angles are searched by the arm's movements
# Type 5 of Zhang's learning types (docs/METHOD.md §12): creation breeds goals as rvm1_movement does
# (a brood of 200, the 5 farthest from every known position searched), and for each goal the arm
# searches its joint angles, each trial one movement of which it is told only the distance from the
# goal. The directed search (exploration.search) probes along the net's Jacobian, locates the hand by
# trilateration and steps to the goal; the goal is kept once within 1 mm, or given up after 40
# movements. The genetic search in joint space (4 trials a generation, 0.1 rad): exploration.search=genetic
# exploration.trials=200, about 125 movements per learned goal.
# Use: selfteach-train +experiment=rvm1_critic stopping.max_movements=501
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_critic
lessons: critic
exploration:
  search: directed
  noise: 0.1
  population: 4
  trials: 40
  tolerance: 2.0e-3
creation:
  offspring: 5
