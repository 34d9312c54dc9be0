# @package _global_
# description: iGS greedy sampling from the box's whole grid (unreachable picks cost a query; no oracle)
# Baseline without the oracle: rvm1_igs, picking from the grid of the whole box instead of
# the reachable grid. It is not told which targets the arm can reach: an unreachable pick costs a
# teacher query and returns no label, exactly as an unreachable child does for self-teaching.
# Use: selfteach-train +experiment=rvm1_igs_box
defaults:
  - /experiment/rvm1_igs
  - _self_

name: rvm1_igs_box
creation:
  pool: box
