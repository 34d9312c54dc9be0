# @package _global_
# description: pose6_deep with a wider inserted layer (20 units, then ν = 5 a stage)
# Self-teaching on the UR5's pose (6 inputs) as pose6_deep (growth in depth: the hidden layer widens by
# ν = 5 to 50 units, then a second layer is inserted, both capped at network.max_hidden = 100), the second
# hidden layer inserted with 20 units rather than ν = 5 (development.new_layer), function preserving as there.
# Use: selfteach-train +experiment=pose6_deep_wide
defaults:
  - /experiment/pose6
  - _self_

name: pose6_deep_wide
network:
  max_hidden: 100
development:
  max_layers: 2
  deepen_at: 50
  new_layer: 20
