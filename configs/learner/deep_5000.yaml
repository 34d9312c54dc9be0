# @package _global_
# The learner and schedule of a 5,000-lesson run on a pose (docs/METHOD.md §13): growth in depth, and steps cheap
# enough for the whole budget.
# - growth in depth: the hidden layer widens by ν = 5 to 80 units, then a second layer of 20 is inserted above
#   it (function preserving, a skip readout) and widens to network.max_hidden = 128;
# - λ = 20: a round's answers join D in one step;
# - the phases between steps capped at 500 L-BFGS iterations (the step a run stops on trains on for
#   max_iterations more), a capped phase above the precision growing the net as a converged one does;
# - the fit the run is read at converges: up to four rounds of max_iterations, while a round ends unconverged.
# Use in an experiment's defaults: `- /learner: deep_5000` (after the experiment it builds on).
network:
  max_hidden: 128
development:
  max_layers: 2
  deepen_at: 80
  new_layer: 20
  after_budget: true
selection:
  lam: 20
adaptation:
  step_iterations: 500
  final_rounds: 4  # the read fit: another round of max_iterations while one ends short of convergence, 4 at most
