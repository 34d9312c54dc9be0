# @package _global_
# description: panda_pose_movement with pose6_deep_5000_lean's net, for a 5,000-movement run within one core's 30 minutes
# panda_pose_movement (the Panda teaches itself its pose from its own movements, the home posture rule) with a
# smaller cap on configs/learner/deep_5000.yaml's growth: the hidden layer widens by ν = 5 to 60 units, then a
# second layer of 20 is inserted above it and widens to network.max_hidden = 64 (a loss and gradient about a
# third of the 80 + 128 net's, docs/METHOD.md §13).
# Use: selfteach-train +experiment=panda_pose_movement_lean stopping.max_movements=5001
defaults:
  - /experiment/panda_pose_movement
  - _self_

name: panda_pose_movement_lean
network:
  max_hidden: 64
development:
  deepen_at: 60
