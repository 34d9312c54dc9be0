# @package _global_
# description: self-teaching on the UR5's position (3 inputs, the orientation held at the nominal one)
# The control of pose6 for the effect of dimension (configs/task/pose6_position.yaml): pose6's learner
# and creation (rvm1_reach's broods of 200, the 20 most novel asked, 1,000 random immigrants a round,
# the logistic reachability rule on monomials up to degree 4 at the threshold 0.1, novelty weighted by
# P(reachable)^2, refitted every 5 queries), so that the two differ only in their inputs, with real genes
# (one per coordinate, the breeder GA's mutation, μ = 1/3: each of the 3 genes with probability 1/n).
# It keeps the whole box from the first query (no start region). Budget: 5,000 queries or 30 minutes.
# Use: selfteach-train +experiment=pose6_position
defaults:
  - /experiment/rvm1_real
  - override /task: pose6_position
  - _self_

name: pose6_position
task:
  input_code:  # one real unit per coordinate: real genes breed where they lie (1,001 levels: the immigrants')
    kind: real
    units: 1
    levels: 1001
  output_code:  # one real unit per joint; G asks every decoded angle within half a level (half a degree)
    kind: real
    units: 1
    levels: 361
creation:
  genes: real
  mu: 0.3333333333333333
  brood: 200  # as rvm1_reach
  immigrants: 1000  # as pose6, so that the two differ only in their inputs
  reachability:  # as pose6: the calibrated rule on monomials up to degree 4, novelty x P(reachable)^2
    enabled: true
    method: logistic
    degree: 4
    balanced: false
    l2: 1.0e-5
    threshold: 0.1
    weight: 2
    batch: 5
stopping:
  target_g: 1.1  # no stop on G: the budget decides
  max_queries: 5000
  max_seconds: 1800.0
