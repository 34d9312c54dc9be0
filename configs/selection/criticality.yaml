# Selection: move the λ most critical candidates from C into D (criticality, eq. 10).
defaults:
  - base_selection

lam: 5  # λ
strategy: criticality  # criticality (eq. 10) | random | igs (greedy sampling, Wu et al. 2019)
