# The planar three-link arm's comparison (selfteach-compare task=planar3): the paper's self-teaching
# and rvm1_reach's creation against random picks, from the reachable grid and from the box. Read by
# selfteach.analysis.methods; each method is configs/experiment/<name>.yaml.

# The tables' label budgets; the last is every method's label budget.
label_budgets: [11, 25, 51, 101]
budget: [stopping.target_g=1.1, stopping.max_seconds=900, stopping.final_fit=true]
# The off-grid position errors (mm) of the convergence-speed table.
speed_levels: [25.0, 10.0, 5.0, 3.0]
# Four short runs a seed: all of them by default.
default: [planar3, planar3_reach, planar3_random, planar3_random_box]
methods:
  planar3: {family: self-teaching}
  planar3_reach: {family: self-teaching}
  planar3_random: {family: pool}
  planar3_random_box: {family: pool, pool: box}
  # growth in depth (docs/METHOD.md §13) on planar3_reach: a second layer of 20 inserted at 20 units
  planar3_reach_deep:
    family: self-teaching
    experiment: planar3_reach
    overrides: [development.max_layers=2, development.deepen_at=20, development.new_layer=20, network.max_hidden=100]
    description: "planar3_reach growing in depth: a second layer of 20 inserted at 20 units"
