# @package _global_
# description: rvm1_movement with frontier goals whose step and noise shrink as D grows: far goals first, near ones later
# Frontier goals (an RRT's step from D's nearest example) with a step of 0.24 m, about the box's
# half-diagonal, while D is empty, shrinking linearly to 0.03 m at 200 examples, and a movement's noise
# of 0.15 rad shrinking to 0.05 rad at 400 examples (exploration.frontier_end / frontier_shrink,
# noise_end / noise_shrink; docs/METHOD.md §12). Early on the goals spread over the whole box and the
# noise spreads the hand; once D covers the box the goals stay near what the arm has reached and the
# hand lands near its goal, so fewer movements leave the box. Results: docs/REPRODUCTION.md §9.
# Use: selfteach-train +experiment=rvm1_movement_shrink stopping.max_movements=501
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_movement_shrink
exploration:
  goals: frontier  # as rvm1_movement_frontier_far
  frontier_step: 0.24  # metres: the step while D is empty ...
  frontier_end: 0.03  # ... the step at frontier_shrink examples and beyond
  frontier_shrink: 200
  noise: 0.15  # radians: the noise while D is empty ...
  noise_end: 0.05  # ... the noise at noise_shrink examples and beyond
  noise_shrink: 400
