# Task: inverse kinematics of the Mitsubishi RV-M1, position (p_x, p_y, p_z) -> angles (θ1..θ4)
# (METHOD.md §4, §6). The teacher labels a position with the joint angles; the codes map values
# to units (30 input = 3 x 10, 24 output = 4 x 6 in the paper; METHOD.md §5.3).
defaults:
  - base_task

name: rvm1
teacher:
  urdf: urdf/rvm1.urdf  # relative paths are tried against the working dir, then the project
  end_link: tool0
  root_link: ""
  joints: [waist, shoulder, elbow, wrist_pitch]
  home: [0.0, 0.6, -1.2, -0.9707963267948966, 0.0]  # radians; wrist pitch -π/2 + 0.6
  tolerance: 1.0e-3  # metres: a target missed by more is unreachable
  rotation_tolerance: 1.0e-2  # radians: how far the hand may tilt from straight down
  hand_down: true  # fixes θ2 + θ3 + θ4 = -90°, which makes the solution unique (METHOD.md §5.7)
  max_iterations: 60
  step_size: 1.0
  patience: 3
workspace_low: [0.12, -0.24, 0.0]  # metres
workspace_high: [0.36, 0.24, 0.36]
input_code:
  kind: thermometer  # binary | gray | thermometer | real
  units: 10  # per coordinate
  levels: null  # null: what the code's units allow (thermometer: units + 1)
output_code:
  kind: thermometer
  units: 6  # per angle
  levels: null
offgrid_targets: 500  # random reachable off-grid targets for the off-grid errors
offgrid_seed: 20231
