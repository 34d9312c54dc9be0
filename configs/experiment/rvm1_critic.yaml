# @package _global_
# description: a critic instead of a teacher: only the distance from goal to hand is told; the angles are searched by the arm's movements
# Type 5 of Zhang's learning types (docs/METHOD.md §12). Goals grow out of D as an RRT grows (LaValle
# 1998): 5 points drawn uniformly in the box each pull the example of D nearest to them by a step of
# at most 0.03 m, so every goal lies where the net's answer is still close, and D spreads into the box's
# emptiest parts; creation.reachability skips goals among the critic's given-up ones. For each goal the
# arm searches its joint angles, each trial one movement of which it is told only the distance from the
# goal: the directed search probes along the net's own Jacobian, locates the hand by trilateration and
# steps to the goal; Newton rounds on the squared distance take over where the net's Jacobian moves
# nothing yet (at once) or stalls. The goal is kept once within 2e-3 m, or given up (and never asked
# again) after 40 movements or when the search stops making progress. Bred goals instead:
# exploration.goals=bred creation.brood=200 creation.reachability.enabled=false exploration.newton=stalled;
# the trials' located hands learned too: exploration.estimates=checked (docs/REPRODUCTION.md §9 has its runs).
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
