# @package _global_
# description: pose6 growing in depth on a schedule that fits 5,000 queries (configs/learner/deep_5000.yaml)
# pose6 (its creation, rule and learner) with configs/learner/deep_5000.yaml: growth in depth (the hidden
# layer widens by ν = 5 to 80 units, then a second layer of 20 is inserted and widens to 128), λ = 20, the
# phases between steps capped at 500 L-BFGS iterations, a capped phase above the precision growing the net.
# Use: selfteach-train +experiment=pose6_deep_5000
defaults:
  - /experiment/pose6
  - /learner: deep_5000
  - _self_

name: pose6_deep_5000
