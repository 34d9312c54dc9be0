# Adaptation beyond the paper: Adam (β1 = η) on the same sum-of-squares error, full batch.
# It fits the training set far faster than eq. 8's momentum SGD on this task.
defaults:
  - base_adaptation

optimizer: adam
learning_rate: 0.01  # ε
momentum: 0.9  # η, used as Adam's β1
batch_size: 0  # 0: full batch; 1: per pattern; else mini-batches
precision: 0.1  # done when every output unit of every training example is this close
max_iterations: 2000  # epochs per adaptation phase (an SGD iteration is one epoch)
