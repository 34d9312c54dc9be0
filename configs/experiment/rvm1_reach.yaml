# @package _global_
# description: rvm1_plus with random immigrants and reachability-aware creation
# Self-teaching with rvm1_real's learner and a repaired creation: each round breeds a brood of 200
# children from D (creation.brood, as rvm1_plus) plus 200 random immigrants (random grid codes), skips the
# children whose 3 nearest labelled positions were more than 30 % unreachable (creation.reachability,
# docs/METHOD.md §5.8), and asks the teacher for the 20 farthest from every known input. Eq. 10 picks
# the λ labelled candidates that join D. Results: docs/REPRODUCTION.md §3.
# Use: selfteach-train +experiment=rvm1_reach
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_reach
creation:
  brood: 200  # as rvm1_plus
  immigrants: 200
  reachability:
    enabled: true
