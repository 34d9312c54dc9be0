# Development: grow ν hidden units when training stalls, tested every Δt epochs (eq. 9).
# Grows when ΔE_avg falls below the tolerance (METHOD.md §5.1).
defaults:
  - base_development

enabled: true
nu: 5  # ν: units added per development stage
interval: 100  # Δt: epochs between development tests
tolerance: 1.0e-6  # grow when ΔE_avg falls below this
layer: 0  # which hidden layer grows
max_stages_per_step: null  # cap on growths in one adaptation phase; null: no cap
after_budget: false  # lbfgs, lm: a phase that spent its iterations above the precision grows too
# Growth in depth (lbfgs, lm): the top layer widens to deepen_at units (null: network.max_hidden), then a new
# top layer of nu units is inserted, function preserving, up to max_layers hidden layers. null: one layer grows.
max_layers: null
deepen_at: null
new_layer: null  # units of an inserted layer; null: nu
