# Adaptation: backprop with momentum on the sum-of-squares error (eq. 6, 8), full batch.
# ε = learning_rate, η = momentum.
defaults:
  - base_adaptation

optimizer: sgd  # sgd: eq. 8 | adam: beyond the paper, with β1 = η
learning_rate: 0.1  # ε
momentum: 0.9  # η
batch_size: 0  # 0: full batch; 1: per pattern; else mini-batches
precision: 0.1  # done when every output unit of every training example is this close
max_iterations: 2000  # epochs per adaptation phase (an SGD iteration is one epoch)
