# Creation as in genetic.yaml (eq. 12, 13, 15; μ mutation rate), but a round every selection step.
defaults:
  - base_creation

source: genetic
mu: 0.05  # μ
offspring: 20
schedule: every_step
reproductivity: general
max_rounds: 20
brood: 0
