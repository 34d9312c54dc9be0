# @package _global_
# description: rvm1_movement_frontier with steps of up to 240 mm: goals almost anywhere in the box, the 20 most novel
# rvm1_movement_frontier (0.15 rad of noise) with exploration.frontier_step = 0.24 m, about the box's
# half-diagonal: most of the 200 points drawn in the box are their own goals, so the novelty pick takes
# the 20 farthest from D among points spread over the box (docs/TASKS.md "Learning without a teacher").
# Use: selfteach-train +experiment=rvm1_movement_frontier_far stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement_frontier
  - _self_

name: rvm1_movement_frontier_far
exploration:
  frontier_step: 0.24
