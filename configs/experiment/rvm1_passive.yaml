# @package _global_
# Baseline, conventional backprop (the paper's Figure 7a): every reachable grid example at once, a
# fixed network of the size self-teaching ended with, no development. The rvm1 run grows to the cap
# network.max_hidden = 200 before it reaches G >= 0.9 (seed 0: h = 200 at step 117, docs/REPRODUCTION.md),
# so the fixed net has 200 hidden units.
# Use: selfteach-train +experiment=rvm1_passive
defaults:
  - /experiment/rvm1
  - _self_

name: rvm1_passive
method: passive
network:
  hidden: [200]
development:
  enabled: false
adaptation:
  # One recorded step per 200 epochs: the resolution of its curves against T, not a budget (the
  # optimizer and its momentum carry over from chunk to chunk).
  max_epochs: 200
stopping:
  # The whole grid (1331 queries) is labelled before training: a query budget would stop it after
  # its first chunk, so time and G end it instead.
  max_queries: 1000000
  max_steps: 100000  # steps are 200-epoch chunks here: time and G end it
