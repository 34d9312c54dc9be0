# @package _global_
# description: self-teaching on the two spirals (genetic creation, eq. 11 class-balanced reproductivity)
# Two spirals (configs/task/spirals.yaml) taught by genetic exploration: one seed example, eq. 10
# criticality selection, creation with class-balanced reproductivity (eq. 11: parents of the class
# rarer in D are drawn more often), and the converged learner (experiment `converged`: L-BFGS to
# convergence, one linear output unit, α = 1e-4), from h0 = 12 hidden units (the low end of
# Cascade-Correlation's 12-19, Fahlman & Lebiere 1990, whose units are cascaded), growing by ν = 2
# whenever a phase converges with an output more than 0.1 off its class.
# Random picks from the grid with the same net: creation.source=pool selection.strategy=random.
# Use: selfteach-train +experiment=spirals
defaults:
  - /experiment/converged
  - override /task: spirals
  - _self_

name: spirals
network:
  # h0 = 12, the config's choice: a net that classifies D right does not grow, however poorly it
  # generalizes (docs/REPRODUCTION.md §4).
  hidden: [12]
  max_hidden: 60
adaptation:
  precision: 0.1
development:
  nu: 2
creation:
  reproductivity: class_balanced
stopping:
  max_labels: 401
  max_queries: 5000
  max_seconds: 900.0
