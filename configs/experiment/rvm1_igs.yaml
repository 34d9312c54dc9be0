# @package _global_
# description: iGS greedy sampling from the reachable grid (Wu et al. 2019)
# Baseline, a modern query strategy: the rvm1 loop and growth, the λ new examples picked from the
# reachable grid by improved greedy sampling (iGS, Wu, Lin & Huang 2019): far from D in input and in
# predicted output. It needs no labels to choose, so only the picked examples are labelled.
# Use: selfteach-train +experiment=rvm1_igs
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_igs
creation:
  source: pool
selection:
  strategy: igs
