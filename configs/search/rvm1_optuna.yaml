# @package _global_
# Optuna search (hydra-optuna-sweeper, TPE) over λ, ν, μ, the precision (which decides when the net
# grows and, in rvm1, when a phase ends) and the L-BFGS convergence tolerance.
# It minimises what selfteach-train returns: the mean off-grid position error in mm at the end of
# the run (OBJECTIVE in selfteach/run/experiment.py), at a fixed budget of teacher queries.
# The budget is the stopping rule: every trial runs until stopping.max_queries examples went to the
# teacher. target_g is moved out of the way (a trial that reaches G = 0.95 early would be compared
# at a smaller budget) and max_seconds only guards against a runaway trial (wall clock depends on
# the machine's load, so it must not be what stops a trial: the sweep summary shows stop_reason).
# Use (after the experiment, so that these values win):
#   selfteach-train -m +experiment=rvm1 +search=rvm1_optuna
#   selfteach-train -m +experiment=rvm1 +search=rvm1_optuna hydra/launcher=local_parallel
defaults:
  - override /hydra/sweeper: optuna

stopping:
  max_queries: 300  # the budget: ~45 s a trial on one core for rvm1
  target_g: 1.0  # only a perfect grid stops a trial early
  max_seconds: 900.0

logging:
  console: false  # one line per trial, not per selection step

hydra:
  sweep:
    # Trial folders by number: the sampled floats would make folder names of 150 characters.
    # Their values are in each run's config.yaml, the HParams dashboard and sweep_summary.py.
    subdir: trial_${hydra.job.num}
  sweeper:
    sampler:
      seed: 1993
    direction: minimize
    study_name: ${name}_search
    storage: null  # in memory; e.g. sqlite:///search.db to resume or to share between processes
    n_trials: 24
    n_jobs: 2  # trials proposed at once: parallel with hydra/launcher=local_parallel
    params:
      selection.lam: int(interval(2, 20))  # λ
      development.nu: int(interval(1, 10))  # ν
      creation.mu: interval(0.01, 0.2)  # μ
      adaptation.precision: tag(log, interval(0.02, 0.3))  # grow when a converged phase misses this
      adaptation.rtol: tag(log, interval(1e-5, 1e-2))  # lbfgs: converged when F falls by less per 25 iterations
