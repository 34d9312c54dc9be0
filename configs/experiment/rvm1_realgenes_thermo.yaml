# @package _global_
# description: rvm1_real with real-valued genomes, thermometer inputs
# Real genes, thermometer inputs: rvm1_real's 3 x 10 thermometer input units, but creation breeds one
# real gene per coordinate (creation.genes: real: whole-coordinate crossover, breeder mutation with
# μ = 1/3, children clipped at the box's walls and labelled where they lie; the net reads a position
# between levels as a fractional thermometer unit). Beside rvm1_real (bit genes, thermometer inputs)
# and rvm1_realgenes (real genes, real inputs) it separates the genes' effect from the input code's
# (docs/REPRODUCTION.md §6).
# Use: selfteach-train +experiment=rvm1_realgenes_thermo
defaults:
  - /experiment/rvm1_real
  - _self_

name: rvm1_realgenes_thermo
creation:
  genes: real
  mu: 0.3333333333333333  # breeder GA: each of the n = 3 genes mutates with probability 1/n
