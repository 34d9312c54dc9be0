# Task: inverse kinematics of a planar three-link arm (urdf/planar3.urdf, docs/METHOD.md §7), position
# (p_x, p_y) in the plane -> angles (θ1, θ2, θ3). The end effector's angle in the plane is fixed (it
# points along -y: θ1 + θ2 + θ3 = -90°), and the elbow bends one way only, so every reachable position
# has one solution. The box is flat in z (low == high): z is a fixed axis and no input, so the input
# code covers x and y only (2 x 10 thermometer units, an 11 x 11 grid).
defaults:
  - base_task

name: planar3
teacher:
  urdf: urdf/planar3.urdf
  end_link: tool0
  root_link: ""
  joints: [shoulder, elbow, wrist]
  home: [0.9, -1.6, -0.8707963267948966]  # radians; θ3 = -π/2 - θ1 - θ2: the home pose points along -y
  tolerance: 1.0e-3  # metres
  rotation_tolerance: 1.0e-2  # radians: how far the end effector may turn from its fixed yaw
  hand_down: false
  end_yaw: -1.5707963267948966  # the end link's x axis along -y
  max_iterations: 60
  step_size: 1.0
  patience: 3
workspace_low: [0.0, -0.35, 0.0]  # metres; z low == high: a fixed axis, no input
workspace_high: [0.5, 0.35, 0.0]
input_code:
  kind: thermometer
  units: 10  # per coordinate
  levels: null
output_code:
  kind: thermometer
  units: 6  # per angle
  levels: null
offgrid_targets: 500
offgrid_seed: 20231
