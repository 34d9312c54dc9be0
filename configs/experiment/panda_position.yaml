# @package _global_
# description: self-teaching on the Panda's position (3 inputs, the orientation held at the nominal one, 7 joints)
# The control of panda_pose for the effect of dimension (configs/task/panda_position.yaml): pose6_position
# on the Panda, its learner and creation (real genes with μ = 1/3, broods of 200, 1,000 random immigrants
# a round, the 20 most novel asked, the logistic reachability rule on monomials up to degree 4 at the
# threshold 0.1, novelty weighted by P(reachable)^2, refitted every 5 queries, the whole box from the
# first query) and its output code, one real unit per joint (361 levels), for 7 joints.
# Budget: 5,000 queries or 30 minutes. Use: selfteach-train +experiment=panda_position
defaults:
  - /experiment/pose6_position
  - override /task: panda_position
  - _self_

name: panda_position
