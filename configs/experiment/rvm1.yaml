# @package _global_
# The paper's RV-M1 run (METHOD.md §4): one seed example, a 30-1-24 net, ν = 5.
# Written out even where equal to the defaults, to document the run.
# Use: python scripts/train.py +experiment=rvm1
name: rvm1
seed_examples: 1
network:
  hidden: [1]  # h0 = 1
development:
  nu: 5  # ν
task:
  input_code:  # 30 input units: 10 per coordinate
    kind: thermometer
    units: 10
  output_code:  # 24 output units: 6 per angle
    kind: thermometer
    units: 6
