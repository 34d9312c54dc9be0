# @package _global_
# description: random reachable samples of the UR5's position (3 inputs) box (the oracle: it never wastes a query)
# The oracle's baseline on a box that cannot be listed: random samples of the box, of which only those
# the teacher answers join the pool (it is told which poses the arm can reach, for free); each pick
# is a query and is labelled. The learner of pose6_position.
# Use: selfteach-train +experiment=pose6_position_random
defaults:
  - /experiment/pose6_position
  - _self_

name: pose6_position_random
creation:
  source: pool
  pool: reachable
selection:
  strategy: random
