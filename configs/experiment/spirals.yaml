# @package _global_
# Two spirals (configs/task/spirals.yaml) taught by genetic exploration: one seed example, eq. 10
# criticality selection, creation with class-balanced reproductivity (eq. 11: parents of the class
# rarer in D are drawn more often), and the converged learner (experiment `converged`: L-BFGS to
# convergence, one linear output unit, α = 1e-4), growing by ν = 2 units from h0 = 4 whenever a
# phase converges with a training example on the wrong side of 0.5. The anchor for the net size is
# Cascade-Correlation's 12-19 hidden units (Fahlman & Lebiere 1990, with cascaded layers).
# Random picks from the grid with the same net: creation.source=pool selection.strategy=random.
# Use: selfteach-train +experiment=spirals
defaults:
  - /experiment/converged
  - override /task: spirals
  - _self_

name: spirals
network:
  hidden: [4]
  max_hidden: 60
adaptation:
  precision: 0.5  # a phase that converged with an output 0.5 or more off (a wrong class) grows
development:
  nu: 2
creation:
  reproductivity: class_balanced
stopping:
  max_labels: 401
  max_queries: 5000
  max_seconds: 900.0
