# The Panda's whole pose learned without a teacher (selfteach-compare task=panda_pose_lessons; task=panda_pose: 6 inputs, the
# flange position and a rotation vector within 30°): its movement lessons against the IK teacher at equal
# lessons. Each budget is a run of its own, stopped and fitted there; besides the error, coverage, waste and
# movements per example the report gives, per run at the last budget, the median joint-space disagreement of
# D's examples within 50 mm and 10° of each other and the median miss of the mean posture of D's examples within
# 80 mm and 15° of a reference pose from their own mean position (what a net that averaged its lessons' postures
# would miss by; wider than the planar arm's 20 mm, since a 6-D D is sparse).

# The budgets, in movements (a teacher's query counts as one): each a run of its own.
budget_key: stopping.max_movements
runs_per_budget: true
label_budgets: [1001, 5001]
# What every run runs under besides: no stop on G, a wall-clock cap far above any run, a final fit on every
# lesson, no query budget of its own (the movements' is the budget), the reference poses reached within 5 mm
# measured, no TensorBoard.
budget: [stopping.target_g=1.1, stopping.max_seconds=3600, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# The reference poses' position errors (mm) of the convergence-speed table (the last budget's runs).
speed_levels: [50.0, 25.0, 10.0]
# The task's other metric the report gives (PoseTask.metric_names).
metrics: [orientation_error_deg]
# What the report adds to its tables (selfteach.analysis.lessons.COLUMNS).
columns: [wasted_share, movements_per_example, pose_posture_disagreement, mean_posture_miss]
# --quick: a few steps of each method at 21 movements (a real input code: one unit per coordinate).
quick: [task.offgrid_targets=50, adaptation.max_iterations=200, stopping.max_steps=12, stopping.max_seconds=60,
  stopping.target_g=1.1, stopping.max_movements=21, stopping.final_fit=true, stopping.max_queries=100000,
  logging.coverage_mm=5, logging.tensorboard=false]
# The default set: the arm's own movements (bred goals), goal babbling, motor babbling, and the IK teacher on
# random targets of the box (a query counted as a movement).
default: [panda_pose_movement, panda_pose_goal_babbling, panda_pose_motor_babbling, panda_pose_random_box]
# family: the figures' colour (movement: no teacher; pool: the IK teacher on random targets of the box);
# description: the row's line in the report.
methods:
  panda_pose_movement:
    family: movement
    description: "movement (bred goal poses, own answers, no IK), the home posture rule"
  panda_pose_movement_free:
    family: movement
    experiment: panda_pose_movement
    overrides: [exploration.posture=free]
    description: "movement without a posture rule (noise in every joint)"
  panda_pose_movement_lean:
    family: movement
    experiment: panda_pose_movement
    overrides: [network.max_hidden=64, development.deepen_at=60]  # pose6_deep_5000_lean's cap: 60 units, then 64
    description: "movement, the home posture rule, with a 60 + 64 net (a cap chosen for a 5,000-movement run within one core's 30 minutes)"
  panda_pose_goal_babbling:
    family: movement
    description: "goal babbling's w_dir x w_eff, random goal poses"
  panda_pose_motor_babbling:
    family: movement
    description: "motor babbling (joint angles uniform in their limits)"
  panda_pose_random_box:
    family: pool
    pool: box
    description: "the IK teacher, random box targets"
  panda_pose:
    family: self-teaching
    description: "the IK teacher on self-teaching's bred goals"
