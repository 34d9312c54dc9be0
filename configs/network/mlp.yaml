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
