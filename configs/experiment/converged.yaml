# @package _global_
# description: the converged learner for any task: L-BFGS to convergence, linear outputs, h0 = 21, eq. 10 selection, genetic creation
# The converged learner on its own, for any task (docs/TASKS.md "Add your own task"): L-BFGS to convergence
# in every phase (float64), linear output units, a small L2 penalty (α = 1e-4, as scikit-learn's
# MLPRegressor), h0 = 21, growth by ν = 5 when a phase converges above the precision, eq. 10
# selection of λ = 5 and genetic creation from one seed example. It sets no task: choose one
# (`task=<name>`) or let an experiment built on it do so (rvm1_real is the RV-M1 with this learner,
# spirals the two-spirals task). Runs end at their label or query budget (target_g above 1).
# Use: selfteach-train +experiment=converged task=<your task> stopping.max_labels=101
defaults:
  - override /adaptation: lbfgs
  - _self_

name: converged
seed_examples: 1
network:
  # h0 = 21: with L2 and L-BFGS a larger net interpolates between sparse examples more smoothly
  # (docs/REPRODUCTION.md §1).
  hidden: [21]
  output_activation: identity
adaptation:
  stop_at_precision: false  # every phase to convergence
  precision: 0.01  # growth: a converged phase with an output off by more than 1 % of its range grows by ν
  rtol: 1.0e-4
  weight_decay: 1.0e-4  # α, as scikit-learn's MLPRegressor default
development:
  nu: 5  # ν
  max_stages_per_step: 1
selection:
  lam: 5  # λ
creation:
  mu: 0.05  # μ
stopping:
  # No stop on G: this learner counts 90 % of the grid within half an output level long before its
  # error stops falling, so runs end at a budget.
  target_g: 1.1
  max_queries: 800
  max_seconds: 285.0
