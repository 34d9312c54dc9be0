# @package _global_
# description: self-teaching with broods: 200 children a round, the 20 farthest from every known input asked
# Self-teaching, improved (docs/REPRODUCTION.md §3): the rvm1 run, but each creation
# round breeds a brood of 200 children from D and sends only the 20 (creation.offspring) farthest
# from every known input to the teacher. Genetic creation from one seed example otherwise spreads
# over the work space one mutation step at a time; criticality (eq. 10) still picks the λ of them
# that join D, and no pool of given data is needed.
# Use: selfteach-train +experiment=rvm1_plus
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_plus
creation:
  brood: 200
