# @package _global_
# description: the arm teaches itself (no IK teacher): bred goals, the net's own answer plus noise, the movement's own example
# Type 6 of Zhang's learning types (docs/METHOD.md §12) with rvm1_real's learner: creation breeds goals
# with real genes as rvm1_realgenes does (one gene per coordinate, the breeder GA's mutation, μ = 1/3;
# a brood of 200, the 20 farthest from every known position moved towards), the arm moves by the net's
# answer for each goal plus Gaussian noise of 0.3 rad per joint, the wrist pitch set by the hand-down
# rule, and the example is where the hand went with the angles that took it there (forward kinematics
# only). A movement that leaves the box is a wasted lesson. Criticality (eq. 10) on a movement's example
# is the net's error at the reached position; it picks the λ movements that join D, and the final fit
# (stopping.final_fit) trains on every kept movement. Runs end at a budget: stopping.max_movements
# (or max_labels). Results: docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=rvm1_movement stopping.max_movements=251
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_movement
lessons: movement
task:
  input_code:  # as rvm1_realgenes: one real gene per coordinate; 11 levels set G's grid and the seed example
    kind: real
    units: 1
    levels: 11
exploration:
  noise: 0.3
creation:
  mu: 0.3333333333333333  # breeder GA: each of the n = 3 genes mutates with probability 1/n
  brood: 200
stopping:
  final_fit: true
