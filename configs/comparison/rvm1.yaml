# The RV-M1 comparison, what `selfteach-compare` runs (task=rvm1, the default): self-teaching against
# its baselines on the paper's task, at equal numbers of labels and teacher queries. Read by
# selfteach.analysis.methods (plain YAML: not a Hydra config group). Each method is an experiment,
# configs/experiment/<name>.yaml, whose `# description:` line the report prints.

# The tables' label budgets; the last is the label budget of every method that labels as it goes.
label_budgets: [11, 51, 101, 151, 251]
# What else those methods run under (after stopping.max_labels): no stop on G, a wall-clock cap far
# above any run, a final fit on every labelled example a budget left untrained, and every phase to
# convergence (the tables read every step's net: rvm1's own cheap phases would bias its early columns).
budget: [stopping.target_g=1.1, stopping.max_seconds=900, stopping.final_fit=true, adaptation.step_iterations=null]
# The off-grid position errors (mm) of the convergence-speed table: T to first reach each.
speed_levels: [25.0, 10.0, 5.0, 3.0, 2.0]

# The default set: about 15 min on 2 cores (5 seeds, 2 jobs), where the 15 methods with a teacher take about 70.
# It answers the comparison's main questions: does the paper's self-teaching (rvm1) learn as well as
# random picks from the reachable grid (rvm1_random, an oracle's pool), does our best self-teaching
# (rvm1_reach) beat random picks from the box, which pays for unreachable targets as self-teaching
# does (rvm1_random_box), and what the ensemble of five nets adds (rvm1_reach_k5). A run's wall time
# (docs/REPRODUCTION.md §3, one run at a time on the shared 2-core machine): rvm1 5 s, rvm1_reach 25,
# rvm1_random 35, rvm1_random_box 39, rvm1_reach_k5 85; 5 seeds are about 16 min of runs, an estimated
# 9-10 min on 2 jobs with the start of each run and the report (the nine-method set's 27 min of runs
# took 15.5 min on 2 jobs, docs/BENCHMARKS.md). Left out, each one flag away: the other pool
# strategies (iGS), the label-free committee, the up-front references rvm1_passive (88 s a run) and
# rvm1_select_only (53 s), the paper's momentum SGD (50 s) and the other ensembles (85-96 s).
# `--methods all` runs every method below, `--methods rvm1,rvm1_passive` any of them by name.
default: [rvm1, rvm1_reach, rvm1_random, rvm1_random_box, rvm1_reach_k5]

# Every method of the comparison, in the report's order. family: the figures' colour (self-teaching,
# pool: a baseline that picks from a pool, passive); pool: where a pool baseline picks (reachable, the
# default, or box: the box's whole grid, an unreachable pick costs a query); learner: the network
# (single, the default; ensemble: 5 nets; sgd: the paper's momentum SGD); with pool, the line style.
# up_front: a method that labels the whole grid before its first step cannot stop at a label budget:
# it runs under these overrides instead of the budget above. quick: overrides that replace those of
# the same keys in --quick's budget. seconds: a run's rough wall time under this budget, one run on a
# core of the 2-core development machine; the comparison starts the longest first (only the order and
# the split of a method's seeds over the cores depend on it, never a run's records).
methods:
  rvm1: {family: self-teaching, seconds: 5}
  rvm1_plus: {family: self-teaching, seconds: 17}
  rvm1_reach: {family: self-teaching, seconds: 25}
  rvm1_committee: {family: self-teaching, seconds: 45}
  rvm1_sgd: {family: self-teaching, learner: sgd, seconds: 39}
  rvm1_reach_k5: {family: self-teaching, learner: ensemble, seconds: 85}
  rvm1_committee_k5: {family: self-teaching, learner: ensemble, seconds: 90}
  rvm1_random: {family: pool, seconds: 30}
  rvm1_igs: {family: pool, seconds: 40}
  rvm1_random_box: {family: pool, pool: box, seconds: 39}
  rvm1_igs_box: {family: pool, pool: box, seconds: 45}
  rvm1_random_k5: {family: pool, learner: ensemble, seconds: 90}
  rvm1_random_box_k5: {family: pool, pool: box, learner: ensemble, seconds: 96}
  # criticality selection needs every candidate's label: it trains until it has as many examples as
  # the others labelled
  rvm1_select_only:
    family: pool
    up_front: [stopping.max_steps=51, stopping.target_g=1.1, stopping.max_seconds=900]
    seconds: 44
  # passive backprop on the whole grid trains until it converges (its experiment's own rules)
  rvm1_passive: {family: passive, up_front: [stopping.max_seconds=900], seconds: 75}
  # no teacher (docs/METHOD.md §12): the lessons are the arm's own movements, a query is a movement
  # and the per-query table compares them at equal movements (a wasted movement costs a query)
  # quick: a real input code has one unit a coordinate, not the quick budget's 4
  # the IK teacher with the movement methods' creation and learner (real genes, the converged net)
  rvm1_realgenes: {family: self-teaching, quick: [task.input_code.units=1]}
  rvm1_movement: {family: movement, quick: [task.input_code.units=1]}
  rvm1_movement_shrink: {family: movement, quick: [task.input_code.units=1]}
  rvm1_random_goals: {family: movement, quick: [task.input_code.units=1]}
  rvm1_goal_babbling: {family: movement, quick: [task.input_code.units=1]}
  rvm1_goal_babbling_paths: {family: movement, quick: [task.input_code.units=1]}
  rvm1_motor_babbling: {family: movement, quick: [task.input_code.units=1]}

  # growth in depth (docs/METHOD.md §13) on rvm1_reach: a second layer of 20 inserted at 20 units, both capped at 100
  rvm1_reach_deep:
    family: self-teaching
    experiment: rvm1_reach
    overrides: [development.max_layers=2, development.deepen_at=20, development.new_layer=20, network.max_hidden=100]
    description: "rvm1_reach growing in depth: a second layer of 20 inserted at 20 units"
    seconds: 40
# The references beside our methods regress this task's angles: scikit-activeml's strategies with
# scikit-learn's MLP and the Gaussian processes (selfteach/analysis/peers.py, gp.py; pip install -e
# '.[peers]'). `--peers` alone runs these; `--peers all` every one; a peer's name in --methods runs it.
peers: [skactiveml_random, skactiveml_gsi]
