# Development off: the hidden layer keeps its h0 units (ν and Δt unused).
defaults:
  - base_development

enabled: false
nu: 5  # ν
interval: 50  # Δt
tolerance: 1.0e-4
layer: 0
