# @package _global_
# description: self-teaching with the paper's own adaptation, eq. 8 momentum SGD (rvm1 before L-BFGS)
# The paper's RV-M1 run with the paper's own adaptation, eq. 8 (momentum SGD, full batch), as
# `rvm1` was until L-BFGS replaced it (docs/REPRODUCTION.md §7): one seed example, a
# 30-1-24 net, ν = 5, growth by the absolute eq. 9 test every Δt epochs.
# Written out even where equal to the defaults, to document the run.
# Use: selfteach-train +experiment=rvm1_sgd
name: rvm1_sgd
seed_examples: 1
network:
  hidden: [1]  # h0 = 1
task:
  input_code:  # 30 input units: 10 per coordinate
    kind: thermometer
    units: 10
  output_code:  # 24 output units: 6 per angle
    kind: thermometer
    units: 6
development:
  nu: 5  # ν
  interval: 100  # Δt
  tolerance: 1.0e-6
  # At most one development stage per selection step: new units start with zero outgoing weights,
  # so a slow momentum-SGD learner would otherwise grow again and again within one stalled phase
  # (docs/REPRODUCTION.md §7); one per step gives the paper's gradual staircase.
  max_stages_per_step: 1
adaptation:
  optimizer: sgd  # eq. 8
  learning_rate: 0.1  # ε
  momentum: 0.9  # η
  batch_size: 0  # full batch: the same rule averaged over D, far faster here than per pattern
  precision: 0.1
  max_iterations: 2000
selection:
  lam: 5  # λ
creation:
  mu: 0.05  # μ
stopping:
  target_g: 0.9
  max_queries: 800
  max_seconds: 285.0
