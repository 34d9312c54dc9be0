# @package _global_
# description: planar3_free_movement with frontier goals whose step shrinks as D grows (0.43 to 0.03 m by 400 examples)
# The redundant arm's own movements with goals at D's frontier (an RRT's step from D's nearest example,
# docs/METHOD.md §12): a step of 0.43 m, the flat box's half-diagonal, while D is empty, so most goals are
# points drawn anywhere in the box and the novelty pick takes the farthest from D, shrinking linearly
# to 0.03 m at 400 examples. The noise stays at planar3_free_movement's 0.1 rad
# (docs/REPRODUCTION.md §9 has its runs).
# Use: selfteach-train +experiment=planar3_free_movement_shrink stopping.max_movements=1001
defaults:
  - /experiment/planar3_free_movement
  - _self_

name: planar3_free_movement_shrink
exploration:
  goals: frontier
  frontier_step: 0.43  # metres
  frontier_end: 0.03
  frontier_shrink: 400
