# @package _global_
# description: the planar arm (end yaw fixed along -y) teaches itself from its own movements
# rvm1_movement on task=planar3 (docs/TASKS.md "A redundant arm"): creation breeds goals in the flat
# box, the arm moves by the net's answer for each goal plus 0.3 rad of noise on θ1 and θ2, θ3 set by the
# end-yaw rule (θ3 = end yaw - θ1 - θ2) and every joint clamped to its limits, and the example is where
# the hand went with the angles that took it there. The learner of rvm1_movement (α = 1e-4) on
# planar3_free_movement's real genes: with one posture per position there is no disagreement between
# postures to smooth over, and planar3_free's α = 0.01 and 0.1 rad cost here (seed 0, 501 movements:
# 19.5 mm; α = 1e-4 with 0.1 rad 3.5, with 0.3 rad 1.9; the IK teacher on the box 5.3 mm with α = 0.01,
# 1.3 with 1e-4).
# Use: selfteach-train +experiment=planar3_movement stopping.max_movements=501
defaults:
  - /experiment/rvm1_movement
  - override /task: planar3
  - _self_

name: planar3_movement
task:
  input_code:  # real genes, one per coded axis (x, y); 11 levels set G's grid and the seed example
    kind: real
    units: 1
    levels: 11
creation:
  mu: 0.5  # breeder GA: each of the n = 2 genes mutates with probability 1/n
