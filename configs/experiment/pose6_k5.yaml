# @package _global_
# description: pose6 with an ensemble of five nets (network.members=5)
# Self-teaching on the UR5's pose (6 inputs), creation as pose6, five nets trained side by side on D and averaged.
# Use: selfteach-train +experiment=pose6_k5
defaults:
  - /experiment/pose6
  - _self_

name: pose6_k5
network:
  members: 5
