# Task: inverse kinematics of the planar three-link arm (urdf/planar3.urdf) with its end yaw free: position
# (p_x, p_y) -> angles (θ1, θ2, θ3), three joints for two coordinates, so every reachable position inside
# the outer circle has a one-parameter family of solutions (the end effector's angle in the plane). No
# orientation rule: a movement only clamps each joint to its limits, and the teacher's IK (position
# only, the damped pseudo-inverse from home) answers with the solution its path from home ends on,
# which is neither the only one nor chosen for consistency between targets. The box, codes and
# reference targets are planar3's; the reference targets are those the teacher answered.
defaults:
  - base_task

name: planar3_free
teacher:
  urdf: urdf/planar3.urdf
  end_link: tool0
  root_link: ""
  joints: [shoulder, elbow, wrist]
  home: [0.9, -1.6, -0.8707963267948966]  # radians: planar3's home pose (the end effector along -y)
  tolerance: 1.0e-3  # metres
  rotation_tolerance: 1.0e-2  # radians; unused: no orientation rule
  hand_down: false
  end_yaw: null  # no orientation rule: the end yaw is free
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
