# @package _global_
# description: random examples from the planar arm's whole box grid (no oracle)
# Baseline on the planar arm without the oracle: planar3's learner, the λ new examples drawn at random
# from the grid of the whole box (planar3_random picks from the reachable grid); an unreachable pick
# costs a teacher query and returns no label, as for self-teaching.
# Use: selfteach-train +experiment=planar3_random_box
defaults:
  - /experiment/planar3
  - _self_

name: planar3_random_box
creation:
  source: pool  # as planar3_random
  pool: box
selection:
  strategy: random
