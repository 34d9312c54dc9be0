# @package _global_
# description: a critic instead of a teacher: only the distance from goal to hand is told; the angles are searched by the arm's movements
# Type 5 of Zhang's learning types (docs/METHOD.md §12): creation breeds goals as rvm1_movement does
# (a brood of 200, the 5 farthest from every known position searched), and for each goal the arm
# searches its joint angles, each trial one movement of which it is told only the distance from the
# goal. The directed search probes along the net's own Jacobian, locates the hand by trilateration and
# steps to the goal (Newton rounds on the squared distance where the Jacobian is still wrong); the goal
# is kept once within 2 mm, or given up (and never bred again) after 40 movements or when the search
# stops making progress. Seeds 0-4: 4.8 movements per learned goal at 1001 movements, 19 ± 6 mm there
# (rvm1_movement 1.1); seeds 0-2: 1.4-1.9 mm at 4001 (rvm1_movement 1.3 at 501). The genetic search in joint space
# it replaces (4 trials a generation from the net's answer, 1 mm, 200 trials): exploration.search=genetic
# exploration.tolerance=1e-3 exploration.trials=200 exploration.give_up=retry, about 160 movements per
# learned goal and 117 ± 8 mm at 1001. docs/TASKS.md "Learning without a teacher".
# Use: selfteach-train +experiment=rvm1_critic stopping.max_movements=1001
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_critic
lessons: critic
exploration:
  search: directed
  noise: 0.1  # the genetic search's spread, radians
  population: 4
  trials: 40
  tolerance: 2.0e-3
creation:
  offspring: 5
