# @package _global_
# description: criticality selection from the labelled grid, no creation
# Baseline: selection without creation (Zhang & Veenker 1991a). The rvm1 loop and growth, the λ most
# critical examples (eq. 10) picked from a fixed pool, the whole reachable grid. Criticality needs
# every candidate's label, so the whole grid is labelled before the first step.
# Use: selfteach-train +experiment=rvm1_select_only
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_select_only
creation:
  source: pool
selection:
  strategy: criticality
stopping:
  # It asks the teacher about all 1331 grid points up front, past rvm1's 800: a query budget would
  # stop it after its first step, so time and G end it instead.
  max_queries: 1000000
