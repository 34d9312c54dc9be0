# @package _global_
# The RV-M1 run (METHOD.md §4) with real-valued output units: one unit per angle, 7 levels as
# the thermometer's 6 units give, mutated as reals (eq. 13).
# Use: selfteach-train +experiment=rvm1_real
defaults:
  - /experiment/rvm1
  - _self_

name: rvm1_real
task:
  output_code:
    kind: real
    units: 1
    levels: 7
