# @package _global_
# description: pose6_deep_5000 with a leaner net for one core's 20 minutes: 60 units, then a second layer to 64
# pose6 (its creation, rule and learner) with configs/learner/deep_5000.yaml (λ = 20, the phases between steps
# capped at 500 L-BFGS iterations, growth in depth) and a smaller cap: the hidden layer widens by ν = 5 to 60
# units, then a second layer of 20 is inserted above it and widens to network.max_hidden = 64, so that a loss
# and gradient on 4,900 examples costs about a third of the 80 + 128 net's (docs/METHOD.md §13).
# Use: selfteach-train +experiment=pose6_deep_5000_lean
defaults:
  - /experiment/pose6
  - /learner: deep_5000
  - _self_

name: pose6_deep_5000_lean
network:
  max_hidden: 64
development:
  deepen_at: 60
