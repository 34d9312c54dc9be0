# @package _global_
# description: pose6_deep with a wider inserted layer (20 units, then ν = 5 a stage)
# Self-teaching on the UR5's pose (6 inputs) as pose6_deep, the second hidden layer inserted with 20 units
# rather than ν = 5 (development.new_layer), function preserving as there.
# Use: selfteach-train +experiment=pose6_deep_wide
defaults:
  - /experiment/pose6_deep
  - _self_

name: pose6_deep_wide
development:
  new_layer: 20
