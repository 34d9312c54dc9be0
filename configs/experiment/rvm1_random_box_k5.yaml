# @package _global_
# description: rvm1_random_box with the ensemble of 5 nets as the network (no oracle)
# rvm1_random_box with the ensemble as the network (docs/METHOD.md §11): 5 nets of one shape trained
# as one batched model, predicting their mean, grown together:
# random examples from the box's whole grid (unreachable picks cost a query).
defaults:
  - /experiment/rvm1_random
  - _self_

name: rvm1_random_box_k5
creation:
  pool: box  # as rvm1_random_box
network:
  members: 5
