# @package _global_
# description: rvm1_movement with frontier goals whose step and noise shrink as D grows: far goals first, near ones later
# Frontier goals (an RRT's step from D's nearest example) with a step of 240 mm, about the box's
# half-diagonal, while D is empty, shrinking linearly to 30 mm at 200 examples, and a movement's noise
# of 0.15 rad shrinking to 0.05 rad at 400 examples (exploration.frontier_end / frontier_shrink,
# noise_end / noise_shrink; docs/METHOD.md §12). Early on the goals spread over the whole box and the
# noise spreads the hand; once D covers the box the goals stay near what the arm has reached and the
# hand lands near its goal, so fewer movements leave the box (docs/TASKS.md "Learning without a teacher").
# Seeds 0-4, final fit: 9.1 / 4.0 / 1.7 / 1.13 / 0.92 mm at 51 / 101 / 251 / 501 / 1,001 movements,
# against goal babbling's weights 9.9 / 4.0 / 2.4 / 1.15 / 0.95 and random goals 11.5 / 4.9 / 2.2 /
# 1.14 / 0.89; 13 % of the movements wasted at 1,001, against 34-36 %.
# Use: selfteach-train +experiment=rvm1_movement_shrink stopping.max_movements=501
defaults:
  - /experiment/rvm1_movement_frontier_far
  - _self_

name: rvm1_movement_shrink
exploration:
  frontier_end: 0.03  # metres: the step at frontier_shrink examples and beyond
  frontier_shrink: 200
  noise_end: 0.05  # radians: the noise at noise_shrink examples and beyond
  noise_shrink: 400
