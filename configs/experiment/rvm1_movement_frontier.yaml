# @package _global_
# description: rvm1_movement with goals at D's frontier (an RRT's bounded step) and 0.15 rad of noise
# The goals of rvm1_critic for the arm's own movements: each of 200 points drawn uniformly in the box
# pulls the example of D nearest to it by at most 0.03 m (exploration.frontier_step), the 20 most novel
# of them are moved to, and as a frontier goal lies close to what the net knows, the movement's noise is
# 0.15 rad rather than 0.3. Results: docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=rvm1_movement_frontier stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_movement_frontier
exploration:
  goals: frontier
  frontier_step: 0.03  # metres: the longest step of a goal beyond D
  noise: 0.15
