# @package _global_
# description: the redundant planar arm (end yaw free, 3 joints for x, y) teaches itself from its own movements
# rvm1_movement on task=planar3_free (docs/TASKS.md "Learning without a teacher"): creation breeds goals
# in the flat box, the arm moves by the net's answer for each goal plus 0.1 rad of noise per joint
# (every joint clamped to its limits, no orientation rule), and the example is where the hand went with
# the angles that took it there. The learner of every planar3_free row: rvm1_real's with h fixed at 21
# and α = 0.01. Examples of a redundant arm disagree in the end yaw, so a phase never fits them within
# the precision and growth ran to the cap of 200 units, each new unit fitting the disagreement (seed 0,
# 501 movements: 298 mm); with h = 21 and α = 1e-4 random goals gave 92 mm at 251 movements, with
# α = 0.01 and 0.1 rad of noise 12.6 mm (0.3 rad: 89 mm; α = 0.1: 15.5 mm).
# Use: selfteach-train +experiment=planar3_free_movement stopping.max_movements=1001
defaults:
  - /experiment/rvm1_movement
  - override /task: planar3_free
  - _self_

name: planar3_free_movement
task:
  input_code:  # real genes, one per coded axis (x, y); 11 levels set G's grid and the seed example
    kind: real
    units: 1
    levels: 11
exploration:
  noise: 0.1
development:
  enabled: false  # h stays at h0 = 21
adaptation:
  weight_decay: 0.01
creation:
  mu: 0.5  # breeder GA: each of the n = 2 genes mutates with probability 1/n
