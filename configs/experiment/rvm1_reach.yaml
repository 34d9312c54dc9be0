# @package _global_
# description: rvm1_plus with random immigrants and reachability-aware creation
# rvm1_plus with a free brood and reachability-aware creation, no committee:
# each round breeds 200 children from D plus 200 random immigrants (random grid codes), skips the
# children whose 3 nearest labelled positions were more than 30 % unreachable
# (creation.reachability), and asks the teacher for the 20 farthest from every known input.
# Use: selfteach-train +experiment=rvm1_reach
defaults:
  - /experiment/rvm1_plus
  - _self_

name: rvm1_reach
creation:
  immigrants: 200
  reachability:
    enabled: true
