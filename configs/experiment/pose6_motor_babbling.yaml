# @package _global_
# description: random motor babbling on the UR5: joint angles uniform in their limits, kept when the pose lands in the domain
# The baseline of pose6_movement (docs/METHOD.md §12), as rvm1_motor_babbling: the arm moves to joint
# angles drawn uniformly within their limits, whatever the goal, five a round; a movement whose flange
# pose lands in the task's domain (the box and the 30° ball) joins D, the rest are wasted movements.
# Direct inverse modelling on random movements with pose6_movement's learner (growth in depth).
# Use: selfteach-train +experiment=pose6_motor_babbling stopping.max_movements=1001
defaults:
  - /experiment/pose6
  - /learner: deep_wide  # as pose6_movement
  - _self_

name: pose6_motor_babbling
lessons: movement  # as pose6_movement
exploration:
  noise: 0.1  # as pose6_movement
  goals: uniform
  policy: random
creation:
  brood: 0
  offspring: 5
  max_rounds: 1000  # creation rounds a step may take before it ends the run as exhausted (each: 5 movements)
  reachability:
    enabled: false  # as pose6_movement
selection:
  strategy: random
stopping:
  final_fit: true  # as pose6_movement
