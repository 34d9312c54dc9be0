# @package _global_
# description: pose6 with the label-free committee (8 nets pick the children to ask)
# Self-teaching on the UR5's pose (6 inputs), creation as pose6, the children asked picked by a committee of 8
# nets' disagreement (creation.committee) weighted by novelty.
# Use: selfteach-train +experiment=pose6_committee
defaults:
  - /experiment/pose6
  - _self_

name: pose6_committee
creation:
  committee:
    size: 8
