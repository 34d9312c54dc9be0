# Task: the control of panda_pose for the effect of dimension (selfteach/tasks/pose.py): the same Panda
# (urdf/panda.urdf) and box of positions, the orientation held at the nominal one (the ready posture's:
# the tool straight down), 3 inputs (x, y, z) -> the 7 joint angles. The teacher solves the whole pose
# from home, the ready posture (within 1 mm and 1°). Measured (2,000 random points of the box,
# probes/probe_pose_share.py): 97.0 % answered. No grid (as panda_pose, so that the two differ only in
# the inputs): G and the grid/ metrics are read on the 500 reference positions.
defaults:
  - base_task

name: panda_position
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
workspace_low: [0.2, -0.3, 0.2]  # metres: in front of the arm (it faces +x at the ready posture)
workspace_high: [0.6, 0.3, 0.65]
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
