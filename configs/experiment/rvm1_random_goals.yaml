# @package _global_
# description: movements towards goals drawn at random in the box (no creation), every kept movement learned
# A baseline of rvm1_movement (docs/METHOD.md §12): the same learner and the same movement rule (the
# net's answer plus 0.3 rad of noise, hand down, no IK), but the goals are drawn uniformly in the box
# instead of bred, five a round, and every movement that lands in the box joins D (random selection
# of λ = 5 from at most five): no creation, no criticality.
# Use: selfteach-train +experiment=rvm1_random_goals stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_random_goals
exploration:
  goals: uniform
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
