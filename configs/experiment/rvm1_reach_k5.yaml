# @package _global_
# description: rvm1_reach with the ensemble of 5 nets as the network (network.members=5)
# rvm1_reach with the ensemble as the network (docs/METHOD.md §11): 5 nets of one shape trained
# as one batched model, predicting their mean, grown together:
# self-teaching with random immigrants and reachability-aware creation.
defaults:
  - /experiment/rvm1_reach
  - _self_

name: rvm1_reach_k5
network:
  members: 5
