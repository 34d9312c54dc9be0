# @package _global_
# description: conventional backprop on the whole grid, fixed h = 61, to convergence
# Baseline, conventional backprop (the paper's Figure 7a): every reachable grid example at once, a
# fixed 30-61-24-style net (61 hidden units, what the paper's run ends with; one real-valued output
# unit per angle as every baseline has), no development, L-BFGS until the objective stops falling
# (stop reason `converged`). The reference every label budget is compared with.
# Use: selfteach-train +experiment=rvm1_passive
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_passive
method: passive
network:
  hidden: [61]
development:
  enabled: false
adaptation:
  # One recorded step per 500 L-BFGS iterations: the resolution of its curves against T. Each step
  # starts a fresh L-BFGS history from the last weights; the run ends when a step converges.
  max_iterations: 500
  rtol: 1.0e-6
  atol: 0.0
stopping:
  # The whole grid (1331 queries) is labelled before training: a query budget would stop it after
  # its first chunk.
  max_queries: 1000000
  max_steps: 100000
