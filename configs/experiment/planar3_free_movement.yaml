# @package _global_
# description: the redundant planar arm (end yaw free, 3 joints for x, y) teaches itself from its own movements
# rvm1_movement on task=planar3_free (docs/TASKS.md "Learning without a teacher"): creation breeds goals
# in the flat box, the arm moves by the net's answer for each goal plus 0.1 rad of noise per joint
# (every joint clamped to its limits, no orientation rule), and the example is where the hand went with
# the angles that took it there. The learner of every planar3_free row: rvm1_real's (h0 = 21, growth)
# with α = 0.01. Examples of a redundant arm disagree on the end yaw, so a phase never fits them within
# the precision and the net grows to the cap of 200 units; with α = 1e-4 each new unit fits the
# disagreement (seed 0, 501 movements, 0.3 rad of noise: 298 mm); with α = 0.01 and 0.1 rad the fit
# stays smooth (seeds 0, 1, 1001 movements: 6.0 and 6.1 mm; h fixed at 21: 10.8 and 29.1 mm). The
# noise (h fixed at 21, α = 0.01, random goals): seed 0, 251 movements, 12.6 mm with 0.1 rad and 15.4
# with 0.2; seeds 0, 1, 1001 movements, 7.5 and 4.7 mm with 0.1 rad, 10.5 and 4.0 with 0.05.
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
adaptation:
  weight_decay: 0.01
creation:
  mu: 0.5  # breeder GA: each of the n = 2 genes mutates with probability 1/n
