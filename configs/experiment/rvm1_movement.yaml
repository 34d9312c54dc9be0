# @package _global_
# description: the arm teaches itself (no IK teacher): bred goals, the net's own answer plus noise, the movement's own example
# Type 6 of Zhang's learning types (docs/METHOD.md §12): creation breeds goals as rvm1_realgenes does
# (a brood of 200, the 20 farthest from every known position moved towards), the arm moves by the
# net's answer for each goal plus Gaussian noise of 0.3 rad per joint, the wrist pitch set by the
# hand-down rule, and the example is where the hand went with the angles that took it there
# (forward kinematics only). A movement that leaves the box is a wasted lesson. Criticality (eq. 10)
# picks the λ movements that join D. Runs end at a budget: stopping.max_movements (or max_labels).
# Criticality on a movement's example is the net's error at the reached position, its competence there
# (the miss |goal - reached| is the noise's, ~0.1 m). Immigrants, smaller broods, 5 goals a round, a
# uniform brood and goals at D's frontier with less noise (rvm1_movement_frontier, _far) were measured
# against these defaults and goal babbling (docs/TASKS.md "Learning without a teacher"): none is below
# goal babbling at every budget from 51 to 501. Goals and noise that shrink as D grows
# (rvm1_movement_shrink) are below it from 51 to 501 movements and level at 1,001 (seeds 0-4).
# Use: selfteach-train +experiment=rvm1_movement stopping.max_movements=251
defaults:
  - /experiment/rvm1_realgenes
  - _self_

name: rvm1_movement
lessons: movement
exploration:
  noise: 0.3
creation:
  brood: 200
stopping:
  final_fit: true
