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
  - /experiment/converged  # the learner: L-BFGS to convergence, linear outputs, α = 1e-4, h0 = 21
  - _self_

name: rvm1_real
task:
  output_code:
    kind: real
    units: 1
    levels: 7
