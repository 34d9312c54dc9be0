# Task: the control of pose6 for the effect of dimension (selfteach/tasks/pose.py): the same UR5 and box of
# positions, the orientation held at the nominal one (home's: the tool straight down), 3 inputs
# (x, y, z) -> the 6 joint angles. The teacher solves the whole pose from home (within 1 mm and 1°).
# Measured (2,000 random points of the box, probes/probe_pose_rule.py): 54.3 % answered. No grid (as
# pose6, so that the two differ only in the inputs): G and the grid/ metrics are read on the 500
# reference positions.
defaults:
  - base_task

name: pose6_position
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
workspace_low: [-0.9, -0.45, 0.0]  # metres: in front of the arm (it faces -x at home)
workspace_high: [0.0, 0.45, 0.5]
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
