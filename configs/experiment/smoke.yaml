# @package _global_
# description: a tiny budget for tests and quick checks: a 5 x 5 x 5 grid, three selection steps
# A tiny budget for tests and quick checks: a 5 x 5 x 5 grid (125 points), three selection steps.
# Use: selfteach-train +experiment=smoke
name: smoke
task:
  input_code:  # 4 units per coordinate -> 5 levels
    kind: thermometer
    units: 4
  offgrid_targets: 50
adaptation:
  max_iterations: 200
stopping:
  max_steps: 3
  max_seconds: 60
logging:
  console: false
