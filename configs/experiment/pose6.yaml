# @package _global_
# description: self-teaching on the UR5's pose (6 inputs: position and a rotation vector within 30°)
# Self-teaching on a six-joint arm's full pose (configs/task/pose6.yaml) with rvm1_real's converged
# learner (L-BFGS, the decoded coordinates centred in, z-scored targets, λ = 5, every phase to
# convergence) and rvm1_reach's creation, changed where the pose needs it:
# - real genes, one per coordinate, the breeder GA's mutation with μ = 1/6 (each of the 6 genes with
#   probability 1/n);
# - a brood of 200 and 1,000 random immigrants a round (rvm1_reach: 200), the 20 most novel asked;
# - the logistic reachability rule on the monomials of the coordinates up to degree 4, every answer
#   weighted the same (so that P(unreachable) is calibrated and the threshold means what it says), a
#   light penalty, children skipped above P(unreachable) = 0.1, novelty weighted by P(reachable)^2, the
#   rule refitted after every 5 queries;
# - a start region (docs/METHOD.md §5.8): the brood starts in half of each coordinate's range about the
#   labelled poses' centroid and widens to the whole box by 300 queries.
# Budget: stopping.max_queries = 5,000 and max_seconds = 1,800; pose6_5000 is a cheaper schedule for it.
# Why each choice: docs/REPRODUCTION.md §8.
# Use: selfteach-train +experiment=pose6
defaults:
  - /experiment/rvm1_real
  - override /task: pose6
  - _self_

name: pose6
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
  mu: 0.16666666666666666
  brood: 200  # as rvm1_reach
  immigrants: 1000
  reachability:
    enabled: true
    method: logistic
    degree: 4  # monomials up to degree 4: 210 features
    balanced: false  # every answer weighted the same
    l2: 1.0e-5
    threshold: 0.1  # skip a child above P(unreachable) = 0.1
    weight: 2  # novelty x P(reachable)^2
    batch: 5  # refitted after every 5 queries
  start: 0.5  # the brood's first region: half of each coordinate's range about D's centroid ...
  widen: 300  # ... widened linearly to the whole box by 300 queries
stopping:
  target_g: 1.1  # no stop on G: the budget decides
  max_queries: 5000
  max_seconds: 1800.0
