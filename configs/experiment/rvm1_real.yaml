# @package _global_
# The RV-M1 run with real-valued output units: one linear unit per angle (the angle scaled into
# [0, 1] over its joint range; 7 levels, as the thermometer's 6 units give, set what "half a level"
# means for G), L-BFGS to convergence in every phase with a small L2 penalty. Only the outputs are
# real: the inputs stay thermometer bits, so creation flips bits (eq. 13's bit mutation); real genes
# with breeder mutation are rvm1_realgenes. Every baseline and rvm1_plus inherit this learner
# (real-valued inputs, one unit per coordinate, measured worse with it: the net grew to 140-170
# units and rvm1_random reached 4.1-5.9 mm at 251 labels against 1.5-1.7 mm).
# Use: selfteach-train +experiment=rvm1_real
defaults:
  - /experiment/rvm1
  - _self_

name: rvm1_real
network:
  # h0 = 21, growing on convergence as rvm1 does. With L2 and L-BFGS a larger net interpolates
  # between sparse examples more smoothly: rvm1_random at 51 labels, mean of 5 seeds, off-grid
  # 7.7 mm from h0 = 21 against 10.6 mm from h0 = 1 (where the net stays at 6 units: it already
  # fits D within the precision).
  hidden: [21]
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
stopping:
  # This learner counts 90 % of the grid within half an output level (G >= 0.9) after some 40
  # random labels, long before its error stops falling: runs end at their query or label budget.
  target_g: 1.1
