# @package _global_
# description: rvm1_random with the ensemble of 5 nets as the network
# rvm1_random with the ensemble as the network (docs/METHOD.md §11): 5 nets of one shape trained
# as one batched model, predicting their mean, grown together:
# random examples from the reachable grid.
defaults:
  - /experiment/rvm1_random
  - _self_

name: rvm1_random_k5
network:
  members: 5
