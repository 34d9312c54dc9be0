# @package _global_
# description: goal babbling on the UR5's pose: random goal poses from home, each movement weighted by w_dir x w_eff
# Goal babbling (Rolf, Steil & Gienger 2010) as rvm1_goal_babbling, on pose6_movement's task, learner and
# movement rule: goal poses drawn uniformly in the task's domain, five a round, reached from the home
# posture (the seed example) by the net's answer plus 0.1 rad of noise, each movement weighted in
# adaptation by w_dir x w_eff against the movement before it (the weights of D scaled to mean 1).
# Use: selfteach-train +experiment=pose6_goal_babbling stopping.max_movements=1001
defaults:
  - /experiment/pose6
  - /learner: deep_wide  # as pose6_movement
  - _self_

name: pose6_goal_babbling
lessons: movement  # as pose6_movement
exploration:
  noise: 0.1  # as pose6_movement
  goals: uniform
  weighting: direction_efficiency
creation:
  brood: 0
  offspring: 5
  reachability:
    enabled: false  # as pose6_movement
selection:
  strategy: random
stopping:
  final_fit: true  # as pose6_movement
