# @package _global_
# description: self-teaching on the planar three-link arm (genetic creation, criticality selection)
# The second arm, by config alone: the planar three-link arm of configs/task/planar3.yaml (x, y ->
# θ1, θ2, θ3 with the end effector along -y) learned by the shared learner of rvm1_real (real-valued
# output units, L-BFGS to convergence, h0 = 21, weight decay 1e-4), eq. 10 selection and genetic
# creation on 2 x 10 thermometer input units (an 11 x 11 grid).
# Use: selfteach-train +experiment=planar3
defaults:
  - /experiment/rvm1_real
  - override /task: planar3
  - _self_

name: planar3
task:
  input_code:  # 20 input units: 10 per coordinate
    kind: thermometer
    units: 10
