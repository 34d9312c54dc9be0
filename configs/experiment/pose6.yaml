# @package _global_
# description: self-teaching on the UR5's pose (6 inputs: position and a rotation vector within 30°)
# Self-teaching on a six-joint arm's full pose (configs/task/pose6.yaml): the creation of rvm1_reach
# (broods of 200, the 20 most novel asked, random immigrants, the reachability rule) with real genes
# (one per coordinate, the breeder GA's mutation, μ = 1/6: each of the 6 genes with probability 1/n)
# and the logistic rule (calibrated, on monomials up to degree 4), the converged
# learner of rvm1_real (L-BFGS, the decoded coordinates centred in, z-scored targets, λ = 5, every
# phase to convergence). Budget: 5,000 queries, 30 minutes: on this schedule 1,001 queries take some
# 5 minutes and 5,000 far more than 30; pose6_5000 is the schedule that fits them.
# Use: selfteach-train +experiment=pose6
defaults:
  - /experiment/rvm1_reach
  - override /task: pose6
  - _self_

name: pose6
task:
  input_code:  # one real unit per coordinate: real genes breed where they lie (1,001 levels: the immigrants')
    kind: real
    units: 1
    levels: 1001
  output_code:  # one real unit per joint; G asks every decoded angle within half a level (0.5°)
    kind: real
    units: 1
    levels: 361
creation:
  genes: real
  mu: 0.16666666666666666
  # 1,000 random immigrants a round (rvm1_reach: 200): novelty picks among more uniform candidates, and D
  # lies nearer the reference poses than random reachable poses do at equal size (seed 0, 1,001
  # queries: 4.0 mm against 5.2 with 200), for more queries wasted (23 % against 15 %)
  immigrants: 1000
  reachability:
    method: logistic
    # The rule on the monomials up to degree 4 (210 features; on uniform box samples a quadric misjudges
    # 14 % even from 4,000 of them, degree 4 6 %), every answer weighted the same, so that P(unreachable)
    # is calibrated and the threshold means what it says; a light penalty, so that it is sharp where the
    # answers are (the 30° ball's wall: the outer shell of rotation vectors holds 44 % of the reference
    # poses), and novelty weighted by P(reachable)^2, so that of two children as novel the safer is asked.
    # Classes weighted to equal mass inflate P(unreachable) near every rejection (at 0.3 that rule
    # skipped 84 % of the reachable reference poses; at 0.5 it wasted 20-25 % of 1,001 queries, novelty
    # asking just inside its line). Stricter (l2 1e-3, the threshold 0.075, no weight) wastes 8-9 %
    # but keeps D out of the shell, and the net's error rises. Measured: probes/probe_pose_waste.py,
    # docs/TASKS.md ("The reachability rule").
    degree: 4
    balanced: false
    l2: 1.0e-5
    threshold: 0.1
    weight: 2
    batch: 5  # the rule refitted after every 5 queries: fewer wasted in the first rounds
  # A start region: the brood starts in half of each coordinate's range about the labelled poses' centroid
  # and widens to the whole box by 300 queries, so the first rounds' most novel candidates are not the
  # box's corners. Seeds 0-4, 1,001 queries: 11.0-13.8 % wasted (the whole box from the start: 13.8-16.2 %),
  # 14.6 ± 0.7 mm at 251 queries (19.2 ± 3.9), 3.8 ± 0.5 at 1,001 (4.0 ± 0.3). Widened by 600 queries from
  # 0.3 it wastes 9.9-11.5 % but keeps D out of the shell: 10.5 ± 2.6 mm at 501 queries (docs/TASKS.md,
  # "Where the first candidates come from").
  start: 0.5
  widen: 300
stopping:
  target_g: 1.1  # no stop on G: the budget decides
  max_queries: 5000
  max_seconds: 1800.0
