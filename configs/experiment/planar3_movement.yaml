# @package _global_
# description: the planar arm (end yaw fixed along -y) teaches itself from its own movements
# rvm1_movement on task=planar3: creation breeds goals in the flat box (real genes, one per coded axis,
# the breeder GA's mutation with μ = 1/2; a brood of 200, the 20 farthest from every known position
# moved towards), the arm moves by the net's answer for each goal plus 0.3 rad of noise on θ1 and θ2,
# θ3 set by the end-yaw rule (θ3 = end yaw - θ1 - θ2) and every joint clamped to its limits, and the
# example is where the hand went with the angles that took it there; the final fit trains on every kept
# movement. The learner of rvm1_movement (α = 1e-4): with one posture per position there is no
# disagreement between postures to smooth over. Results: docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=planar3_movement stopping.max_movements=501
defaults:
  - /experiment/rvm1_real
  - override /task: planar3
  - _self_

name: planar3_movement
lessons: movement
task:
  input_code:  # real genes, one per coded axis (x, y); 11 levels set G's grid and the seed example
    kind: real
    units: 1
    levels: 11
exploration:
  noise: 0.3
creation:
  mu: 0.5  # breeder GA: each of the n = 2 genes mutates with probability 1/n
  brood: 200  # as rvm1_movement
stopping:
  final_fit: true
