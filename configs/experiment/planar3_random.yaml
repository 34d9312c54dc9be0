# @package _global_
# description: random examples from the planar arm's reachable grid
# Baseline on the planar arm: planar3's learner, the λ new examples drawn at random from the
# reachable grid (an oracle's pool); only the picked examples are labelled.
# Use: selfteach-train +experiment=planar3_random
defaults:
  - /experiment/planar3
  - _self_

name: planar3_random
creation:
  source: pool
selection:
  strategy: random
