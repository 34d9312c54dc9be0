# @package _global_
# description: rvm1_movement_frontier with steps of up to 240 mm: goals almost anywhere in the box, the 20 most novel
# rvm1_movement_frontier (frontier goals, 0.15 rad of noise) with exploration.frontier_step = 0.24 m,
# about the box's half-diagonal: most of the 200 points drawn in the box are their own goals, so the
# novelty pick takes the 20 farthest from D among points spread over the box. Results:
# docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=rvm1_movement_frontier_far stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_movement_frontier_far
exploration:
  goals: frontier  # as rvm1_movement_frontier
  frontier_step: 0.24  # metres
  noise: 0.15
