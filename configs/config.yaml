# Primary config of a self-teaching run (Zhang 1993; docs/METHOD.md §2). Each group picks one option
# file; `+experiment=<name>` (configs/experiment/) then overrides the values a named run changes.
# Typed by the `base_config` schema (selfteach.config.settings.ExperimentSettings, registered by
# selfteach.cli.register_configs): misspelled keys and wrong types fail at composition.
defaults:
  - base_config
  - task: rvm1
  - network: mlp
  - adaptation: sgd
  - development: default
  - selection: criticality
  - creation: genetic
  - stopping: default
  - logging: default
  - _self_
# No `experiment` default: `+experiment=<name>` appends one after _self_, so its values win.

name: selfteach
method: incremental  # incremental (the self-teaching loop) | passive (all grid examples at once)
seed: 0
device: cpu
threads: 1  # torch intra-op threads; tiny nets run faster on one
seed_examples: 1  # examples in D before the first selection step (the RV-M1 run: one)
# Where lessons come from (docs/METHOD.md §12): teacher (the IK teacher labels each goal) | movement (the
# arm moves by the net's own answer plus exploration noise; the example is where the hand went, no IK) |
# critic (only the distance from goal to hand is told; the learner searches the angles, no IK)
lessons: teacher
exploration:  # how the arm moves (lessons: movement)
  noise: 0.3  # radians: Gaussian noise on each predicted joint angle
  policy: prediction  # prediction: the net's answer + noise | random: uniform in the joint limits (motor babbling)
  goals: bred  # bred by creation | uniform: at random in the box
  weighting: none  # none | direction_efficiency: goal babbling's w_dir x w_eff
  wasted: keep  # a wasted movement's goal: keep (may be bred again) | reject (never bred again; reachability learns it)
  posture: free  # a redundant arm's posture: free (answer + noise) | home (noise only where it moves the hand, the answer pulled home along the pose's self-motion)
  posture_pull: 1.0  # posture=home: the share (0, 1] of that null-space offset taken back per movement
  # lessons: critic, the search for one goal's angles (each trial one movement, only its distance told):
  search: directed  # directed: probes shaped by the net's Jacobian locate the hand, a step to the goal | genetic
  trials: 200  # the most trials (movements) before the goal is given up ...
  tolerance: 1.0e-3  # ... and how close (metres) the hand must come to keep the goal with its best angles
  give_up: reject  # a goal given up: reject (never bred again) | retry (may be bred and searched again)
  population: 4  # genetic: trials per generation
  probe: 0.02  # directed: the largest probe, metres in task space
  patience: 2  # directed: rounds that may fail to shrink the best distance by a tenth before the genetic search
  neighbours: 0  # the examples of D nearest the goal whose angles also start the search
resume: null  # a run directory to continue from its last checkpoint

hydra:
  run:
    dir: outputs/${name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/${name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    name: train  # the log file and job name of every entry point (selfteach-train, scripts/train.py, python -m selfteach)
    # selfteach-train reads the run dir from HydraConfig; relative paths stay relative to where it started.
    chdir: false
    config:
      override_dirname:
        # seed stays in: runs that differ only by seed must not share a folder name.
        # experiment and search are out: the sweep dir is already named after the experiment, and
        # a run dir then reads `0_seed=0,selection.lam=5` (README "Sweeps and clusters").
        exclude_keys:
          - hydra/launcher
          - hydra/sweeper
          - experiment
          - search
