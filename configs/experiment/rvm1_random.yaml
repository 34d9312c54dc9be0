# @package _global_
# Baseline: the rvm1 loop and growth, but the λ new examples are drawn at random from the reachable
# grid (no creation, no criticality). Only the picked examples are labelled.
# Use: selfteach-train +experiment=rvm1_random
defaults:
  - /experiment/rvm1
  - _self_

name: rvm1_random
creation:
  source: pool  # candidates: the whole reachable grid
selection:
  strategy: random
