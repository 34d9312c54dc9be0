# @package _global_
# description: random examples from the box's whole grid (unreachable picks cost a query; no oracle)
# Baseline without the oracle: rvm1_random, picking from the grid of the whole box instead of
# the reachable grid. It is not told which targets the arm can reach: an unreachable pick costs a
# teacher query and returns no label, exactly as an unreachable child does for self-teaching.
# Use: selfteach-train +experiment=rvm1_random_box
defaults:
  - /experiment/rvm1_random
  - _self_

name: rvm1_random_box
creation:
  pool: box
