# @package _global_
# description: goal babbling as published: goals along paths from the home posture (back home at times), own prediction + noise, w_dir·w_eff weights
# Rolf, Steil & Gienger (2010, 2011): the arm moves along straight goal paths between targets drawn in
# the box, starting from the home posture and returning to it with probability exploration.home_return
# after each path; every movement is kept (five a round), weighted by w_dir · w_eff against the one
# before it. No creation, no teacher: the baseline the movement lessons are compared with. Still not
# as published: the net is refitted by L-BFGS every five movements rather than updated online after
# each, and the way home is a path of goals to the home posture's position, not a movement in joint space.
# Use: selfteach-train +experiment=rvm1_goal_babbling_paths stopping.max_movements=251
defaults:
  - /experiment/rvm1_movement
  - _self_

name: rvm1_goal_babbling_paths
exploration:
  goals: paths
  path_steps: 10  # goals a path takes from one target to the next
  home_return: 0.1  # a path's next target is the home position with this probability
  weighting: direction_efficiency  # as rvm1_goal_babbling
creation:
  brood: 0
  offspring: 5
selection:
  strategy: random
