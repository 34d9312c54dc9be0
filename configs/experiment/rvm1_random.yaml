# @package _global_
# description: random examples from the reachable grid
# Baseline: the λ new examples drawn at random from the reachable grid (no creation, no
# criticality); only the picked examples are labelled. The learner of rvm1_real.
# Use: selfteach-train +experiment=rvm1_random
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_random
creation:
  source: pool  # candidates: the whole reachable grid
selection:
  strategy: random
