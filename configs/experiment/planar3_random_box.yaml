# @package _global_
# description: random examples from the planar arm's whole box grid (no oracle)
# Baseline on the planar arm without the oracle: random picks from the grid of the whole box; an
# unreachable pick costs a teacher query and returns no label, as for self-teaching.
# Use: selfteach-train +experiment=planar3_random_box
defaults:
  - /experiment/planar3_random
  - _self_

name: planar3_random_box
creation:
  pool: box
