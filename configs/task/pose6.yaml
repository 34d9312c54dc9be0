# Task: a six-joint arm's pose (selfteach/tasks/pose.py) on the UR5 of urdf/ur5.urdf (Universal Robots'
# DH parameters; limits that leave one IK branch): 6 inputs, the flange position (x, y, z) and a
# rotation vector (r_x, r_y, r_z) of the orientation about the nominal one (home's: the tool straight
# down), R = exp([r]x) R_nominal; outputs the 6 joint angles. A rotation vector longer than
# params.max_rotation_deg (30°) is not asked. The teacher solves the whole pose from home (within 1 mm
# and 1°). Measured (2,000 random points of the box, probes/probe_pose_rule.py): 28.2 % answered
# (49.8 % lie in the 30° ball, 56.7 % of those reached). No grid: G and the grid/ metrics are read on
# the 500 reference poses, drawn uniformly in the box and answered.
defaults:
  - base_task

name: pose6
kind: pose
teacher:
  urdf: urdf/ur5.urdf
  end_link: tool0
  root_link: ""
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  home: [0.0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966, 0.0]
  tolerance: 1.0e-3  # metres: a position missed by more is unreachable
  rotation_tolerance: 1.7453292519943295e-2  # radians (1°): an orientation missed by more is unreachable
  hand_down: false  # the pose task asks the whole orientation itself
  max_iterations: 100
  step_size: 1.0
  patience: 5
params:
  max_rotation_deg: 30.0
workspace_low: [-0.9, -0.45, 0.0, -0.5235987755982988, -0.5235987755982988, -0.5235987755982988]  # m, m, m, rad x 3
workspace_high: [0.0, 0.45, 0.5, 0.5235987755982988, 0.5235987755982988, 0.5235987755982988]
grid: false
input_code:
  kind: binary
  units: 5  # per coordinate: 32 levels
  levels: null
output_code:
  kind: thermometer
  units: 12  # per joint
  levels: null
offgrid_targets: 500
offgrid_seed: 20231
