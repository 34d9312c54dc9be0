# Adaptation beyond the paper: full-batch Levenberg-Marquardt on eq. 6 summed over D (+ α‖W‖²):
# Gauss-Newton steps with Marquardt's damping from the net's Jacobian, each ensemble member its own
# problem, run in each phase until the objective stops falling, warm-started from the last phase's
# weights (docs/METHOD.md §5.1). The same stop rules and growth as lbfgs; float64 with network.dtype
# auto. Measured against lbfgs on rvm1_random (docs/BENCHMARKS.md): no faster, worse at 51 labels.
defaults:
  - base_adaptation

optimizer: lm
learning_rate: 1.0  # unused by lm (the damping picks the step)
momentum: 0.9  # unused by lm
batch_size: 0  # full batch, always
precision: 0.1  # growth: a phase that converged with a unit farther than this grows by ν
stop_at_precision: false  # train every phase to convergence, not only until the precision is met
max_iterations: 2000  # LM iterations per adaptation phase
step_iterations: null  # a cap for the phases whose net only serves the next step; null: max_iterations
full_fit_every: null  # with step_iterations: a full fit (max_iterations, growth) each time this many more labels came in
weight_decay: 0.0  # α
rtol: 1.0e-4  # converged: the objective fell by less than rtol of itself ...
check_every: 5  # ... over this many iterations (an LM iteration does far more than an L-BFGS one)
atol: 1.0e-4  # or once the root mean square unit error is this small (D fitted exactly)
history_size: 20  # unused by lm
