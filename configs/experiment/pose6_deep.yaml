# @package _global_
# description: pose6 with growth in depth (a second hidden layer inserted at 50 units, both capped at 100)
# Self-teaching on the UR5's pose (6 inputs), creation and learner as pose6, with growth in depth
# (docs/METHOD.md §13, selfteach/nets/development.py): a stage widens the hidden layer by ν = 5 units as in
# pose6 until it holds 50, then inserts a second hidden layer of 5 units above it, function preserving (the
# output keeps reading the first layer through a skip readout), which widens to network.max_hidden = 100.
# Use: selfteach-train +experiment=pose6_deep
defaults:
  - /experiment/pose6
  - _self_

name: pose6_deep
network:
  max_hidden: 100
development:
  max_layers: 2
  deepen_at: 50
