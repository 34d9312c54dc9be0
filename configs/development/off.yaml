# Development off: the hidden layer keeps its h0 units (ν and Δt unused).
defaults:
  - base_development

enabled: false
nu: 5  # ν
interval: 100  # Δt
tolerance: 1.0e-6
layer: 0
max_stages_per_step: null
