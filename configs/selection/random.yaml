# Selection baseline: move λ candidates drawn at random from C into D (no criticality).
defaults:
  - base_selection

lam: 5  # λ
strategy: random
