# @package _global_
# description: rvm1_committee, its label-free criticality read from the ensemble's 5 members
# rvm1_committee with the ensemble as the network (docs/METHOD.md §11): 5 nets of one shape trained
# as one batched model, predicting their mean, grown together. The label-free criticality is read
# from the ensemble's members: no committee nets of its own.
defaults:
  - /experiment/rvm1_reach
  - _self_

name: rvm1_committee_k5
creation:
  committee:
    size: 8  # as rvm1_committee
network:
  members: 5
