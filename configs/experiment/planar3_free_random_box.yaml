# @package _global_
# description: the redundant planar arm: the IK teacher's answers for random targets of a fine grid of the box
# planar3_random_box on task=planar3_free, with the learner of planar3_free_movement (α = 0.01): random
# picks from the box's grid, labelled by the teacher (position-only IK from home), an unreachable pick a
# wasted query. The grid is 51 x 51 (50 thermometer units a coordinate) so that a
# thousand picks do not exhaust it; the net reads the coordinates, not the units.
# Use: selfteach-train +experiment=planar3_free_random_box stopping.max_movements=1001
defaults:
  - /experiment/planar3
  - override /task: planar3_free
  - _self_

name: planar3_free_random_box
task:
  input_code:
    kind: thermometer
    units: 50
creation:
  source: pool  # as planar3_random_box
  pool: box
selection:
  strategy: random
adaptation:
  weight_decay: 0.01
