# The redundant planar arm's learning without a teacher (selfteach-compare task=planar3_free_lessons; task=
# planar3_free: three joints for (x, y), the end yaw free): its movement lessons against the IK teacher at
# equal lessons. Each budget is a run of its own, stopped and fitted there; besides the error, coverage,
# waste and movements per example the report gives, per run at the last budget, the median end-yaw
# disagreement of D's examples within 20 mm of each other and the median miss of the mean posture of D's
# examples within 30 mm of a reference target (what a net that averaged its lessons' postures would reach).

# The budgets, in movements (a teacher's query counts as one): each a run of its own.
budget_key: stopping.max_movements
runs_per_budget: true
label_budgets: [101, 251, 501, 1001]
# What every run runs under besides: no stop on G, a wall-clock cap far above any run, a final fit on
# every lesson, no query budget, the reference targets reached within 5 mm measured, no TensorBoard.
budget: [stopping.target_g=1.1, stopping.max_seconds=900, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# The off-grid position errors (mm) of the convergence-speed table (the last budget's runs).
speed_levels: [25.0, 10.0, 5.0]
# What the report adds to its tables (selfteach.analysis.lessons.COLUMNS).
columns: [wasted_share, movements_per_example, posture_disagreement, averaging_miss]
# --quick: a few steps of each method at 21 movements (a real input code: one unit per coordinate).
quick: [task.offgrid_targets=50, adaptation.max_iterations=200, stopping.max_steps=12, stopping.max_seconds=60,
  stopping.target_g=1.1, stopping.max_movements=21, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# family: the figures' colour (movement: no teacher; self-teaching: the IK teacher asked on our creation;
# pool: the IK teacher on random targets of the box); description: the row's line in the report.
methods:
  planar3_free_movement:
    family: movement
    description: "movement (bred goals, own answers, no IK)"
  planar3_free_random_box:
    family: pool
    pool: box
    description: "the IK teacher, random box targets"
  planar3_free_movement_shrink:
    family: movement
    description: "movement, frontier goals whose step shrinks as D grows (430 to 30 mm by 400 examples)"
  planar3_free_movement_frontier:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.goals=frontier, exploration.frontier_step=0.43]
    description: "movement, frontier goals, 430 mm steps (the box's half-diagonal)"
  planar3_free_movement_400:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.frontier_shrink=400, exploration.goals=frontier, exploration.frontier_step=0.43, exploration.frontier_end=0.03]
    description: "movement, frontier goals, 430 mm steps shrinking to 30 mm by 400 examples"
  planar3_free_movement_0.43:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.frontier_step=0.43, exploration.goals=frontier, exploration.noise_end=0.03, exploration.frontier_shrink=400, exploration.frontier_end=0.03, exploration.noise_shrink=400]
    description: "movement, frontier goals, 430 mm steps shrinking to 30 mm and 0.1 rad to 0.03 by 400 examples"
  planar3_free_movement_0.03:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.noise_end=0.03, exploration.noise_shrink=400]
    description: "movement, 0.1 rad shrinking to 0.03 by 400 examples"
  planar3_free_movement_home:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.posture=home]
    description: "movement, the home posture rule (noise only where it moves the hand, the answer pulled home)"
  planar3_free_movement_home_1e-4:
    family: movement
    experiment: planar3_free_movement
    overrides: [exploration.posture=home, adaptation.weight_decay=0.0001]
    description: "movement, the home posture rule, weight decay 1e-4 (the row's own: 0.01)"
  planar3_free_goal_babbling_home:
    family: movement
    experiment: planar3_free_goal_babbling
    overrides: [exploration.posture=home]
    description: "goal babbling's w_dir x w_eff, random goals, the home posture rule"
  planar3_free_random_goals:
    family: movement
    description: "goals at random in the box, no creation"
  planar3_free_goal_babbling:
    family: movement
    description: "goal babbling's w_dir x w_eff, random goals"
  planar3_free_motor_babbling:
    family: movement
    description: "motor babbling"
