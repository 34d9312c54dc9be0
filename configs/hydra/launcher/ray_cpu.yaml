# Ray, one CPU per job: hydra-ray-launcher (pip install -e ".[cluster]"; ray is about 250 MB).
# With address null the launcher starts a local Ray and runs as many jobs at once as it has CPUs.
# To use a running Ray cluster, start the sweep on one of its nodes with
# hydra.launcher.ray.init.address=auto: Ray runs the job function where it lands, so the checkout
# and .venv must be at the same path on every node. num_cpus and object_store_memory stay null
# for that case: Ray refuses them when it joins a cluster (and the plugin would otherwise put in
# its own object_store_memory).
#   selfteach-train -m hydra/launcher=ray_cpu +experiment=rvm1 seed=0,1,2,3
#   selfteach-train -m hydra/launcher=ray_cpu hydra.launcher.ray.init.address=auto +experiment=rvm1 seed=0,1,2,3
defaults:
  - ray

ray:
  init:
    address: null  # null: start a local Ray; auto: the cluster this node belongs to
    num_cpus: null  # a local Ray's CPUs, i.e. jobs at once; null: every core
    object_store_memory: null  # null: Ray's own default
    include_dashboard: false
  remote:
    num_cpus: 1  # = threads (default 1): torch runs one intra-op thread per job
    num_gpus: 0
