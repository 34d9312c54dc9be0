# @package _global_
# description: self-teaching on the Panda's pose (6 inputs: position and a rotation vector within 30°, 7 joints)
# pose6 on a redundant seven-joint arm (configs/task/panda_pose.yaml: the Franka Emika Panda, its flange
# pose in a box in front of it, the IK teacher solving from the ready posture): pose6's creation (real genes with μ = 1/6, broods of 200, 1,000 random
# immigrants a round, the 20 most novel asked, the logistic reachability rule on monomials up to
# degree 4 at the threshold 0.1, novelty weighted by P(reachable)^2, the start region widened to the
# whole box by 300 queries) and its output code, one real unit per joint (361 levels), for 7 joints.
# Its learner and schedule: configs/learner/deep_5000.yaml (growth in depth to two layers, λ = 20, phases
# between steps capped at 500 iterations), for budgets up to 5,000 lessons.
# Budget: pose6's (stopping.max_queries, max_seconds). Use: selfteach-train +experiment=panda_pose
defaults:
  - /experiment/pose6
  - /learner: deep_5000  # growth in depth, on a schedule that fits 5,000 lessons
  - override /task: panda_pose
  - _self_

name: panda_pose
