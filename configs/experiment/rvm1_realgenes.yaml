# @package _global_
# description: rvm1_real with real-valued genomes and inputs (breeder-GA mutation, docs/METHOD.md §5.3)
# rvm1_real with real-valued genomes (docs/METHOD.md §5.3): one real input unit per coordinate, its
# gene the coordinate scaled into [0, 1] over the box. Creation crosses whole coordinates (two-point
# crossover on three genes) and mutates by the breeder GA (Mühlenbein & Schlierkamp-Voosen 1993):
# each gene with probability μ = 1/3 (1/n for n = 3 genes, their rule) moves by up to 0.1 of the box side
# times Σ α_i 2^-i, children clipped at the box's walls; the teacher labels every child where it lies,
# on the grid or off it. levels: 11 sets the grid of G and of the seed example (the 11 levels of the
# bit-coded run's 10 thermometer units), not where children may go.
# Use: selfteach-train +experiment=rvm1_realgenes
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_realgenes
task:
  input_code:
    kind: real
    units: 1
    levels: 11
creation:
  mu: 0.3333333333333333  # breeder GA: each of the n = 3 genes mutates with probability 1/n
