# @package _global_
# description: planar3 with rvm1_reach's creation (broods, random immigrants, reachability-aware)
# planar3 with the creation of rvm1_reach (docs/REPRODUCTION.md §4): broods of 200 filtered for novelty,
# 200 random immigrants a round, and children a nearest-neighbour rule calls unreachable skipped unasked.
defaults:
  - /experiment/planar3
  - _self_

name: planar3_reach
creation:
  brood: 200
  immigrants: 200
  reachability:
    enabled: true
