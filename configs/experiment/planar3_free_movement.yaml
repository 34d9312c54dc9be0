# @package _global_
# description: the redundant planar arm (end yaw free, 3 joints for x, y) teaches itself from its own movements
# rvm1_movement on task=planar3_free: creation breeds goals in the flat box (real genes, one per coded
# axis, the breeder GA's mutation with μ = 1/2; a brood of 200, the 20 farthest from every known
# position moved towards), the arm moves by the net's answer for each goal plus 0.1 rad of noise per
# joint (every joint clamped to its limits, no orientation rule), and the example is where the hand
# went with the angles that took it there; the final fit trains on every kept movement. The learner of
# every planar3_free row: rvm1_real's (h0 = 21, growth) with α = 0.01, so that the fit stays smooth where
# the examples of a redundant arm disagree on the end yaw. Results: docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=planar3_free_movement stopping.max_movements=1001
defaults:
  - /experiment/rvm1_real
  - override /task: planar3_free
  - _self_

name: planar3_free_movement
lessons: movement
task:
  input_code:  # real genes, one per coded axis (x, y); 11 levels set G's grid and the seed example
    kind: real
    units: 1
    levels: 11
exploration:
  noise: 0.1
adaptation:
  weight_decay: 0.01
creation:
  mu: 0.5  # breeder GA: each of the n = 2 genes mutates with probability 1/n
  brood: 200  # as rvm1_movement
stopping:
  final_fit: true
