# Parallel jobs on one machine: hydra-joblib-launcher (pip install -e ".[sweeps]"), one process per job.
# Each job runs torch on `threads` intra-op threads (1 by default; selfteach-train sets it in the
# worker), so n_jobs jobs keep n_jobs cores busy. Set n_jobs to the cores you may use, e.g. on a
# shared 2-core machine: hydra.launcher.n_jobs=2; -1 takes every core.
# Use: selfteach-train -m hydra/launcher=local_parallel +experiment=rvm1 seed=0,1,2,3
defaults:
  - joblib

n_jobs: 2
backend: loky  # processes: each job has its own torch, seeds and thread setting
