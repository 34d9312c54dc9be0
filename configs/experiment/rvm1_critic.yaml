# @package _global_
# description: a critic instead of a teacher: only the distance from goal to hand is told; the angles are searched by the arm's movements
# Type 5 of Zhang's learning types (docs/METHOD.md §12). Goals grow out of D as an RRT grows (LaValle
# 1998): 5 points drawn uniformly in the box each pull the example of D nearest to them by a step of
# at most 30 mm, so every goal lies where the net's answer is still close, and D spreads into the box's
# emptiest parts; creation.reachability skips goals among the critic's given-up ones. For each goal the
# arm searches its joint angles, each trial one movement of which it is told only the distance from the
# goal: the directed search probes along the net's own Jacobian, locates the hand by trilateration and
# steps to the goal; Newton rounds on the squared distance take over where the net's Jacobian moves
# nothing yet (at once) or stalls. The goal is kept once within 2 mm, or given up (and never asked
# again) after 40 movements or when the search stops making progress. Seeds 0-2: 5.7 ± 0.7 mm at 1001
# movements, 2.4 ± 0.1 at 1503, 1.2 ± 0.1 at 3003 (rvm1_movement: 1.3 at 501). Goals bred as
# rvm1_movement's (exploration.goals=bred creation.brood=200 creation.reachability.enabled=false
# exploration.newton=stalled) stay near D: 18.8 ± 6.3 mm at 1001, 9.0 ± 1.2 at 1503, 2.7 ± 0.3 at 3003.
# Learning also the trials' hands its trilateration located (exploration.estimates=checked, 2 mm bound):
# 1.8-2.8x the examples per movement, 6.4 ± 1.9 mm at 1001, 2.7 ± 1.2 at 1503, 1.6 ± 0.3 at 2003 (seeds 0-4):
# not adopted.
# docs/TASKS.md "Learning without a teacher", "The critic".
# Use: selfteach-train +experiment=rvm1_critic stopping.max_movements=1001
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_critic
lessons: critic
exploration:
  goals: frontier
  frontier_step: 0.03  # metres: the longest step of a goal beyond D
  search: directed
  newton: unmoved
  noise: 0.1  # the genetic search's spread, radians
  population: 4
  trials: 40
  tolerance: 2.0e-3
creation:
  offspring: 5
  brood: 0  # every goal is searched: no novelty pick among them
  reachability:
    enabled: true  # knn: skip a goal whose nearest asked goals were mostly given up
