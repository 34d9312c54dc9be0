# The two spirals' comparison (selfteach-compare task=spirals): self-teaching with class-balanced
# reproductivity, with and without broods and random immigrants, against random picks. The report
# reads the task's own metric, the error rate. Read by selfteach.analysis.methods; each method is
# configs/experiment/<name>.yaml.

# The tables' label budgets; the last is every method's label budget.
label_budgets: [51, 101, 201, 301, 401]
budget: [stopping.target_g=1.1, stopping.max_seconds=900, stopping.final_fit=true]
# The off-grid error rates of the convergence-speed table.
speed_levels: [0.4, 0.3, 0.2, 0.15]
default: [spirals, spirals_plus, spirals_random]
methods:
  spirals: {family: self-teaching}
  spirals_plus: {family: self-teaching}
  # every point of the plane is answered: the grid is the box's
  spirals_random: {family: pool}
  # growth in depth (docs/METHOD.md §13) on spirals_plus: a second layer of 20 inserted at 20 units (cap 60)
  spirals_plus_deep:
    family: self-teaching
    experiment: spirals_plus
    overrides: [development.max_layers=2, development.deepen_at=20, development.new_layer=20]
    description: "spirals_plus growing in depth: a second layer of 20 inserted at 20 units"
