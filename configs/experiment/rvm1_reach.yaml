# @package _global_
# rvm1_plus with reachability-aware creation only (issue 11, item 2): a bred child whose nearest
# labelled neighbours (within creation.reachability.radius) were mostly unreachable is skipped
# before the teacher is asked. Novelty alone picks the 20 children asked, as in rvm1_plus.
# Use: selfteach-train +experiment=rvm1_reach
defaults:
  - /experiment/rvm1_plus
  - _self_

name: rvm1_reach
creation:
  reachability:
    enabled: true
