# @package _global_
# The RV-M1 run with real-valued output units: one linear unit per angle (the angle scaled into
# [0, 1] over its joint range; 7 levels, as the thermometer's 6 units give, set what "half a level"
# means for G), L-BFGS to convergence in every phase with a small L2 penalty. The inputs stay
# thermometer bits, so creation still flips bits. Every baseline and rvm1_plus inherit this learner.
# Use: python scripts/train.py +experiment=rvm1_real
defaults:
  - /experiment/rvm1
  - _self_

name: rvm1_real
task:
  output_code:
    kind: real
    units: 1
    levels: 7
adaptation:
  stop_at_precision: false  # every phase to convergence
  precision: 0.01  # growth: a converged phase with an angle off by more than 1 % of its range grows by ν
  rtol: 1.0e-4
  weight_decay: 1.0e-4  # α, as scikit-learn's MLPRegressor default
