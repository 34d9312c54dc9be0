# Task: a seven-joint arm's pose (selfteach/tasks/pose.py) on the Franka Emika Panda of urdf/panda.urdf
# (Franka's modified DH parameters and joint limits): 6 inputs, the flange position (x, y, z) and a
# rotation vector (r_x, r_y, r_z) of the orientation about the nominal one (the ready posture's: the
# tool straight down), R = exp([r]x) R_nominal; outputs the 7 joint angles. A rotation vector longer
# than params.max_rotation_deg (30°) is not asked. Redundant: 7 joints for a 6-coordinate pose, the
# teacher answers with the posture its solver reaches from home, the ready posture (within 1 mm and
# 1°). Measured (2,000 random points of the box, probes/probe_pose_share.py): 48.2 % answered (49.8 %
# lie in the 30° ball, 96.8 % of those reached). No grid: G and the grid/ metrics are read on the 500
# reference poses, drawn uniformly in the box and answered.
defaults:
  - base_task

name: panda_pose
kind: pose
teacher:
  urdf: urdf/panda.urdf
  end_link: panda_link8
  root_link: ""
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  home: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
  tolerance: 1.0e-3  # metres: a position missed by more is unreachable
  rotation_tolerance: 1.7453292519943295e-2  # radians (1°): an orientation missed by more is unreachable
  hand_down: false  # the pose task asks the whole orientation itself
  max_iterations: 100
  step_size: 1.0
  patience: 5
params:
  max_rotation_deg: 30.0
workspace_low: [0.2, -0.3, 0.2, -0.5235987755982988, -0.5235987755982988, -0.5235987755982988]  # m, m, m, rad x 3
workspace_high: [0.6, 0.3, 0.65, 0.5235987755982988, 0.5235987755982988, 0.5235987755982988]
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
