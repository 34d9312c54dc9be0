# @package _global_
# description: the planar arm (end yaw fixed): the IK teacher's answers for random targets of a fine grid of the box
# planar3_free_random_box on task=planar3 with the learner of planar3_movement (α = 1e-4): random picks
# from the box's 51 x 51 grid, labelled by the teacher, an unreachable pick a wasted query.
# planar3_random_box keeps planar3's own learner and 11 x 11 grid, which a few hundred picks exhaust.
# Use: selfteach-train +experiment=planar3_movement_random_box stopping.max_movements=501
defaults:
  - /experiment/planar3
  - _self_

name: planar3_movement_random_box
task:
  input_code:  # as planar3_free_random_box: a 51 x 51 grid
    kind: thermometer
    units: 50
creation:
  source: pool
  pool: box
selection:
  strategy: random
