# @package _global_
# description: spirals with broods and random immigrants (docs/REPRODUCTION.md §4)
# Two spirals with the creation of rvm1_reach: each round breeds 200 children and adds 200 random
# immigrants (grid points drawn uniformly in the box), and only the 20 farthest from every known input
# go to the teacher (novelty); eq. 10 still picks the λ that join D. No reachability rule: the spirals'
# teacher answers every point. The rest is `spirals` (class-balanced reproductivity, h0 = 12).
# Use: selfteach-train +experiment=spirals_plus
defaults:
  - /experiment/spirals
  - _self_

name: spirals_plus
creation:
  brood: 200
  immigrants: 200
