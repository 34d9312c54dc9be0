# A Slurm cluster, one CPU per job: hydra-submitit-launcher (pip install -e ".[cluster]").
# Each job is one sbatch array task that runs selfteach-train's job in the Python that submitted
# it, so the checkout and .venv must sit on a file system the nodes share. The values marked
# "yours" are placeholders: set them here or on the command line, e.g.
#   selfteach-train -m hydra/launcher=slurm_cpu hydra.launcher.partition=cpu \
#       +experiment=rvm1 seed=0,1,2,3 selection.lam=5,10
defaults:
  - submitit_slurm

partition: null  # yours: null sends jobs to the cluster's default partition
account: null  # yours, where the cluster bills an account
qos: null
timeout_min: 30  # Slurm kills a job past this; the rvm1 run stops itself at stopping.max_seconds (270 s)
cpus_per_task: 1  # = threads (default 1): torch runs one intra-op thread per job
mem_gb: 4
nodes: 1
tasks_per_node: 1
array_parallelism: 64  # jobs of the sweep running at once
setup: []  # shell lines run before the job, e.g. ["module load python/3.11"]
