# Network: the growing sigmoid MLP f(x; w) (eq. 3-5), starting with h0 hidden units.
defaults:
  - base_network

hidden: [1]  # h0, one entry per hidden layer
max_hidden: 200  # development stops growing past this
init_scale: 0.5
new_unit_scale: 0.1
function_preserving: true  # new units start with zero outgoing weights
dtype: auto  # auto (float64 for lbfgs, else float32) | float32 | float64
output_activation: sigmoid  # sigmoid (eq. 4) | identity (linear output units)
# What the net reads and emits (docs/METHOD.md §9): code | coordinates; none | centred; none | standard | pooled
inputs: code
input_scaling: none
target_scaling: none
# The ensemble as the network (docs/METHOD.md §11): K members trained as one batched model (adaptation=lbfgs)
members: 1  # 1: the single net of the paper
bootstrap: false  # members > 1: each member weighs D's examples by its own Poisson(1) counts
