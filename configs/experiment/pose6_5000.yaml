# @package _global_
# description: pose6 on the schedule that fits 5,000 queries in 30 minutes (λ = 20, phases capped at 500 iterations)
# pose6 (its creation, rule and learner) with a cheaper schedule for its whole budget of 5,000 queries:
# - λ = 20: a round's answers join D in one step, about 240 steps instead of pose6's 900 or more;
# - the phases between steps capped at 500 L-BFGS iterations (adaptation.step_iterations; the step a
#   run stops on trains on for max_iterations more), so a step costs at most 500 passes over D;
# - a capped phase above the precision grows the net as a converged one does (development.after_budget):
#   capped phases seldom converge, and a net that never grows stays small.
# The records before the last step are of capped nets, so the comparison runs pose6 itself. What each
# choice costs and gives: docs/REPRODUCTION.md §8. Use: selfteach-train +experiment=pose6_5000
defaults:
  - /experiment/pose6
  - _self_

name: pose6_5000
selection:
  lam: 20
adaptation:
  step_iterations: 500
development:
  after_budget: true
