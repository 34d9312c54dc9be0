# @package _global_
# description: self-teaching (the paper): genetic creation, criticality selection, L-BFGS, thermometer outputs
# The paper's RV-M1 run (docs/METHOD.md §4): one seed example, a 30-1-24 net, ν = 5, thermometer
# codes (30 input, 24 output units), eq. 10 selection, genetic creation. Adaptation: L-BFGS run to
# convergence in every phase; the net grows by ν when a phase converges above the precision
# (docs/METHOD.md §5.1). The literal eq. 8 momentum-SGD run is `rvm1_sgd`.
# Use: selfteach-train +experiment=rvm1
defaults:
  - override /adaptation: lbfgs
  - _self_

name: rvm1
seed_examples: 1
network:
  hidden: [1]  # h0 = 1
  # Linear output units: with sigmoid ones (eq. 4) L-BFGS drives output units into saturation on the
  # 0/1 thermometer targets, where their gradient vanishes (docs/REPRODUCTION.md §1).
  output_activation: identity
task:
  input_code:  # 30 input units: 10 per coordinate
    kind: thermometer
    units: 10
  output_code:  # 24 output units: 6 per angle
    kind: thermometer
    units: 6
adaptation:
  precision: 0.1
  stop_at_precision: true  # the paper: a phase ends once every unit is within the precision ...
  rtol: 1.0e-3  # ... or once the objective falls by less than a thousandth over 25 iterations
  # The phases between selection steps only serve the next creation, selection and growth: 200
  # iterations each; the step the run stops on trains on to max_iterations and is evaluated again
  # (docs/METHOD.md §3; what it saves: docs/REPRODUCTION.md §2).
  step_iterations: 200
development:
  nu: 5  # ν
  # One development stage per selection step: the paper's staircase of h = 1, 6, 11, ...
  max_stages_per_step: 1
selection:
  lam: 5  # λ
creation:
  mu: 0.05  # μ
stopping:
  target_g: 0.9
  max_queries: 800
  max_seconds: 285.0
