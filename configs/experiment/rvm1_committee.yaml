# @package _global_
# Self-teaching with label-free criticality and reachability-aware creation (issue 11): rvm1_plus,
# but a committee of 8 networks, each fitted to a bootstrap of D from its own initial weights and
# trained together as one batched model, estimates every bred child's criticality before the
# teacher is asked; the 20 children asked are picked farthest-first on (distance to the known
# inputs) x (estimated criticality). Children whose nearest labelled neighbours were mostly
# unreachable are skipped unasked. Eq. 10 still picks the λ labelled candidates that join D.
# Use: selfteach-train +experiment=rvm1_committee
defaults:
  - /experiment/rvm1_plus
  - _self_

name: rvm1_committee
creation:
  committee:
    size: 8
  reachability:
    enabled: true
