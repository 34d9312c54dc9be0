# @package _global_
# description: pose6_position with the label-free committee (8 nets pick the children to ask)
# Self-teaching on the UR5's position (3 inputs), creation as pose6_position, the children asked picked by a committee of 8
# nets' disagreement (creation.committee) weighted by novelty.
# Use: selfteach-train +experiment=pose6_position_committee
defaults:
  - /experiment/pose6_position
  - _self_

name: pose6_position_committee
creation:
  committee:
    size: 8
