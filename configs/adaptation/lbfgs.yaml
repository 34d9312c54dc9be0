# Adaptation beyond the paper: full-batch L-BFGS with a strong-Wolfe line search on eq. 6 summed
# over D (+ α‖W‖²), run in each phase until the objective stops falling, warm-started from the last
# phase's weights (docs/METHOD.md §5.1). network.dtype auto makes it float64.
defaults:
  - base_adaptation

optimizer: lbfgs
learning_rate: 1.0  # unused by lbfgs (the line search picks the step)
momentum: 0.9  # unused by lbfgs
batch_size: 0  # full batch, always
precision: 0.1  # growth: a phase that converged with a unit farther than this grows by ν
stop_at_precision: false  # train every phase to convergence, not only until the precision is met
max_iterations: 2000  # L-BFGS iterations per adaptation phase
step_iterations: null  # a cap for the phases whose net only serves the next step; null: max_iterations
final_rounds: 1  # the fit a run stops on: while a round of max_iterations ends unconverged, another, at most this many
full_fit_every: null  # with step_iterations: a full fit (max_iterations, growth) each time this many more labels came in
weight_decay: 0.0  # α
rtol: 1.0e-4  # converged: the objective fell by less than rtol of itself ...
check_every: 25  # ... over this many iterations
atol: 1.0e-4  # or once the root mean square unit error is this small (D fitted exactly)
history_size: 20
member_histories: false  # true: an ensemble's members each their own L-BFGS over one batched pass (slower here)
