# The RV-M1 learning without a teacher (selfteach-compare task=rvm1_lessons): its movement lessons, the critic
# and the IK teacher beside them at equal lessons, a movement or a teacher query each (docs/METHOD.md §12).
# Each budget is a run of its own, stopped there and fitted there on every lesson; the report gives the
# off-grid position error and the share of reference targets reached within 5 mm at each, the share of
# lessons wasted and the movements spent per example learned. Read by selfteach.analysis.methods; each
# method is an experiment (configs/experiment/<experiment>.yaml) under its overrides, named by the
# experiment and its first override's value.

# The budgets, in movements (a teacher's query counts as one): each a run of its own.
budget_key: stopping.max_movements
runs_per_budget: true
label_budgets: [51, 101, 251, 501]
# What every run runs under besides: no stop on G, a wall-clock cap far above any run, a final fit on
# every lesson, no query budget, the reference targets reached within 5 mm measured, no TensorBoard.
budget: [stopping.target_g=1.1, stopping.max_seconds=900, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# The off-grid position errors (mm) of the convergence-speed table (the last budget's runs).
speed_levels: [25.0, 10.0, 5.0]
# What the report adds to its tables (selfteach.analysis.lessons.COLUMNS).
columns: [wasted_share, movements_per_example]
# --quick: a few steps of each method at 21 movements (a real input code: one unit per coordinate).
quick: [task.offgrid_targets=50, adaptation.max_iterations=200, stopping.max_steps=12, stopping.max_seconds=60,
  stopping.target_g=1.1, stopping.max_movements=21, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# family: the figures' colour (movement: no teacher; self-teaching: the IK teacher asked on our creation;
# pool: the IK teacher on random targets of the box); description: the row's line in the report.
methods:
  rvm1_movement:
    family: movement
    description: "movement (bred goals, own answers, no IK)"
  rvm1_movement_teacher:
    family: self-teaching
    experiment: rvm1_movement
    overrides: [lessons=teacher]
    description: "the IK teacher, same creation and learner"
  rvm1_random_box:
    family: pool
    pool: box
    description: "the IK teacher, random box targets"
  rvm1_random_goals:
    family: movement
    description: "goals at random in the box, no creation"
  rvm1_goal_babbling:
    family: movement
    description: "goal babbling's w_dir x w_eff, random goals"
  rvm1_goal_babbling_paths:
    family: movement
    description: "goal babbling as published: paths from home, w_dir x w_eff"
  rvm1_motor_babbling:
    family: movement
    description: "motor babbling"
  rvm1_movement_frontier:
    family: movement
    description: "movement, frontier goals, 0.15 rad"
  rvm1_movement_frontier_0.3:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [exploration.noise=0.3]
    description: "movement, frontier goals, 0.3 rad"
  rvm1_movement_frontier_0.2:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [exploration.noise=0.2]
    description: "movement, frontier goals, 0.2 rad"
  rvm1_movement_frontier_0.1:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [exploration.noise=0.1]
    description: "movement, frontier goals, 0.1 rad"
  rvm1_movement_frontier_0.06:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [exploration.frontier_step=0.06]
    description: "movement, frontier goals, 60 mm steps"
  rvm1_movement_frontier_0.12:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [exploration.frontier_step=0.12]
    description: "movement, frontier goals, 120 mm steps"
  rvm1_movement_frontier_far:
    family: movement
    description: "movement, frontier goals, 240 mm steps"
  rvm1_movement_frontier_far_200:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [exploration.frontier_shrink=200, exploration.frontier_end=0.03]
    description: "movement, frontier goals, 240 mm steps shrinking to 30 mm by 200 examples"
  rvm1_movement_frontier_far_400:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [exploration.frontier_shrink=400, exploration.frontier_end=0.03]
    description: "movement, frontier goals, 240 mm steps shrinking to 30 mm by 400 examples"
  rvm1_movement_shrink:
    family: movement
    description: "movement, frontier goals and noise shrinking as D grows (240 to 30 mm by 200 examples, 0.15 to 0.05 rad by 400)"
  rvm1_movement_frontier_far_0.05:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [exploration.noise_end=0.05, exploration.noise_shrink=400]
    description: "movement, frontier goals, 240 mm steps, 0.15 rad shrinking to 0.05 by 400 examples"
  rvm1_movement_frontier_far_0.03:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [exploration.frontier_end=0.03, exploration.frontier_shrink=200, exploration.noise_end=0.05, exploration.noise_shrink=400]
    description: "movement, frontier goals, 240 mm steps shrinking to 30 mm by 200 examples, 0.15 rad to 0.05 by 400"
  rvm1_movement_frontier_far_0.1:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [exploration.noise=0.1]
    description: "movement, frontier goals, 240 mm steps, 0.1 rad"
  rvm1_movement_frontier_far_5:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [creation.offspring=5]
    description: "movement, frontier goals, 240 mm steps, 5 a round"
  rvm1_movement_frontier_far_0:
    family: movement
    experiment: rvm1_movement_frontier_far
    overrides: [creation.brood=0]
    description: "movement, frontier goals, 240 mm steps, 20 a round as drawn"
  rvm1_movement_frontier_5:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [creation.offspring=5, exploration.frontier_step=0.12]
    description: "movement, frontier goals, 120 mm steps, 5 a round"
  rvm1_movement_frontier_0:
    family: movement
    experiment: rvm1_movement_frontier
    overrides: [creation.brood=0, exploration.noise=0.3]
    description: "movement, frontier goals, 0.3 rad, 20 a round as drawn"
  rvm1_critic:
    family: movement
    description: "critic (told only the distance, frontier goals, directed search, 2 mm)"
  rvm1_critic_checked:
    family: movement
    experiment: rvm1_critic
    overrides: [exploration.estimates=checked]
    description: "critic, also the trials' hands located by trilateration (2 mm bound)"
  rvm1_critic_bred:
    family: movement
    experiment: rvm1_critic
    overrides: [exploration.goals=bred, creation.brood=200, creation.reachability.enabled=false, exploration.newton=stalled]
    description: "critic, bred goals"
  rvm1_critic_1e-3:
    family: movement
    experiment: rvm1_critic
    overrides: [exploration.tolerance=1e-3, exploration.goals=bred, creation.brood=200, creation.reachability.enabled=false, exploration.newton=stalled]
    description: "critic, bred goals, 1 mm"
  rvm1_critic_genetic:
    family: movement
    experiment: rvm1_critic
    overrides: [exploration.search=genetic, exploration.trials=200, exploration.tolerance=1e-3, exploration.give_up=retry, exploration.goals=bred, creation.brood=200, creation.reachability.enabled=false, exploration.newton=stalled]
    description: "critic, bred goals, the genetic search in joint space (1 mm, 200 trials)"
