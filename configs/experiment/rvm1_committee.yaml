# @package _global_
# Self-teaching with label-free criticality and reachability-aware creation (issue 11): rvm1_plus,
# plus
# - 200 random immigrants per round (random grid codes beside the 200 children bred from D), so the
#   brood is not confined to D's neighbourhood (bred children move one level per mutation);
# - a committee of 8 networks, each fitted to a bootstrap of D from its own initial weights and
#   trained together as one batched model, that estimates every child's criticality before the
#   teacher is asked; the 20 children asked are picked farthest-first on (distance to the known
#   inputs) x (estimated criticality);
# - children whose 3 nearest labelled positions were more than 30 % unreachable are skipped unasked.
# Eq. 10 still picks the λ labelled candidates that join D.
# Use: selfteach-train +experiment=rvm1_committee
defaults:
  - /experiment/rvm1_reach
  - _self_

name: rvm1_committee
creation:
  committee:
    size: 8
