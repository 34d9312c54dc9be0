# @package _global_
# description: pose6_position with an ensemble of five nets (network.members=5)
# Self-teaching on the UR5's position (3 inputs), creation as pose6_position, five nets trained side by side on D and averaged.
# Use: selfteach-train +experiment=pose6_position_k5
defaults:
  - /experiment/pose6_position
  - _self_

name: pose6_position_k5
network:
  members: 5
