# @package _global_
# description: random examples from the spirals' grid (every point is answered)
# Baseline on the two spirals: the spirals learner, the λ new examples drawn at random from the grid
# (every point of the plane is answered, so the grid is the box's). docs/REPRODUCTION.md §4.
# Use: selfteach-train +experiment=spirals_random
defaults:
  - /experiment/spirals
  - _self_

name: spirals_random
creation:
  source: pool
selection:
  strategy: random
