# Task: a smooth function of five inputs on a ball (selfteach/tasks/ball.py): a point x of [-1, 1]^5
# -> (mean_i sin(π x_i / 2), |x|² / r²), answered only inside the ball |x| <= r (41 % of the box for
# r = 1.2; a query outside it is unanswered, as an unreachable target is). No grid: 32 levels per
# coordinate would be 33 million points, so G and the grid/ metrics are read on the reference set.
defaults:
  - base_task

name: ball5
kind: ball
params:
  radius: 1.2
workspace_low: [-1.0, -1.0, -1.0, -1.0, -1.0]
workspace_high: [1.0, 1.0, 1.0, 1.0, 1.0]
grid: false
input_code:
  kind: binary
  units: 5  # per coordinate: 32 levels
  levels: null
output_code:
  kind: thermometer
  units: 6  # per value
  levels: null
offgrid_targets: 300  # the reference set: G's set, and the seed examples' pool
offgrid_seed: 20231
