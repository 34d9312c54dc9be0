# Task: the two-spirals problem (Lang & Witbrock 1988; selfteach/tasks/spirals.py), a point (x, y) -> its
# class, 0 or 1: the class of the nearer of two interleaved spirals (three turns each, radius 6.5).
# The teacher answers every point. Inputs are coded as for an arm: a thermometer per coordinate over
# the box (z fixed, no input); one output unit holds the class. The reference set of the `offgrid/`
# metrics is a dense grid of 100 x 100 cell centres over the box.
defaults:
  - base_task

name: spirals
kind: spirals
params:
  radius: 6.5  # of the spirals' outer ends
  turns: 3.0  # per spiral: Lang & Witbrock's 97 points per spiral span three turns
  curve_points: 2000  # points per spiral curve on which the teacher finds the nearer one
  reference_levels: 100  # the reference grid: 100 x 100 cell centres
workspace_low: [-6.5, -6.5, 0.0]  # z low == high: a fixed axis, no input
workspace_high: [6.5, 6.5, 0.0]
input_code:
  kind: thermometer
  units: 32  # per coordinate: a 33 x 33 grid, 0.41 apart (the bands are about 1 wide)
  levels: null
output_code:
  kind: real
  units: 1
  levels: 2  # 0 or 1: G is the fraction classified right
offgrid_targets: 0  # unused: the reference set is the dense grid
offgrid_seed: 0
