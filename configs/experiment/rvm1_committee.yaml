# @package _global_
# description: rvm1_reach with label-free criticality (a batched committee)
# rvm1_reach (broods of 200, 200 random immigrants a round, children a nearest-neighbour rule calls
# unreachable skipped unasked) with label-free criticality: a committee of 8 networks, each fitted to a
# bootstrap of D from its own initial weights and trained together as one batched model, estimates
# every child's criticality before the teacher is asked; the 20 children asked are picked
# farthest-first on (distance to the known inputs) x (estimated criticality). Eq. 10 still picks the λ
# labelled candidates that join D. Results: docs/REPRODUCTION.md §3, §6.
# Use: selfteach-train +experiment=rvm1_committee
defaults:
  - /experiment/rvm1_reach
  - _self_

name: rvm1_committee
creation:
  committee:
    size: 8
