# @package _global_
# description: the RV-M1 run with the baselines' shared learner: real-valued outputs, centred inputs, L-BFGS to convergence
# The RV-M1 run with real-valued output units: one linear unit per angle (the angle scaled into
# [0, 1] over its joint range; 7 levels, as the thermometer's 6 units give, set what "half a level"
# means for G), L-BFGS to convergence in every phase with a small L2 penalty. The genome stays the
# thermometer bits, so creation flips bits (eq. 13's bit mutation); real genes with breeder mutation
# are rvm1_realgenes. The net reads the position those bits decode to, centred in [-1, 1] over the box,
# and fits the angles z-scored on D (METHOD.md §9), and each phase may run 10,000 L-BFGS
# iterations (a phase that does not converge never grows; why this learner: docs/REPRODUCTION.md §1).
# Every baseline and rvm1_plus inherit this learner. The paper's reading of the units instead:
# network.inputs=code network.input_scaling=none network.target_scaling=none adaptation.max_iterations=2000.
# Use: selfteach-train +experiment=rvm1_real
defaults:
  - /experiment/rvm1
  - /experiment/converged  # the learner: L-BFGS to convergence, linear outputs, α = 1e-4, h0 = 21
  - _self_

name: rvm1_real
network:
  inputs: coordinates
  input_scaling: centred
  target_scaling: standard
adaptation:
  max_iterations: 10000  # L-BFGS iterations per phase
  step_iterations: null  # every phase to convergence: the methods built on this one read every step's net
task:
  output_code:
    kind: real
    units: 1
    levels: 7
