# The planar arm with its end yaw fixed (selfteach-compare task=planar3_lessons; task=planar3: one posture
# per position, planar3_free's learner): its movement lessons against the IK teacher at equal lessons,
# each budget a run of its own, stopped and fitted there.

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
columns: [wasted_share, movements_per_example]
# --quick: a few steps of each method at 21 movements (a real input code: one unit per coordinate).
quick: [task.offgrid_targets=50, adaptation.max_iterations=200, stopping.max_steps=12, stopping.max_seconds=60,
  stopping.target_g=1.1, stopping.max_movements=21, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# family: the figures' colour (movement: no teacher; self-teaching: the IK teacher asked on our creation;
# pool: the IK teacher on random targets of the box); description: the row's line in the report.
methods:
  planar3_movement:
    family: movement
    description: "movement (bred goals, own answers, no IK)"
  planar3_movement_random_box:
    family: pool
    pool: box
    description: "the IK teacher, random box targets"
  planar3_random_goals:
    family: movement
    description: "goals at random in the box, no creation"
  planar3_goal_babbling:
    family: movement
    description: "goal babbling's w_dir x w_eff, random goals"
  planar3_motor_babbling:
    family: movement
    description: "motor babbling"
