# Adaptation: the paper's per-pattern rule, eq. 8 — one weight update per example presented.
# ε = learning_rate, η = momentum.
defaults:
  - base_adaptation

learning_rate: 0.3  # ε
momentum: 0.9  # η
batch_size: 1  # per pattern
precision: 0.1  # done when every output unit of every training example is this close
max_iterations: 2000  # epochs per adaptation phase (an SGD iteration is one epoch)
