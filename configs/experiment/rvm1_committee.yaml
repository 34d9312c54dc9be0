# @package _global_
# description: rvm1_reach with label-free criticality (a batched committee)
# Self-teaching with label-free criticality and reachability-aware creation: rvm1_plus,
# plus
# - 200 random immigrants per round (random grid codes beside the 200 children bred from D), so the
#   brood is not confined to D's neighbourhood (bred children move one level per mutation);
# - a committee of 8 networks, each fitted to a bootstrap of D from its own initial weights and
#   trained together as one batched model, that estimates every child's criticality before the
#   teacher is asked; the 20 children asked are picked farthest-first on (distance to the known
#   inputs) x (estimated criticality);
# - children whose 3 nearest labelled positions were more than 30 % unreachable are skipped unasked.
# Eq. 10 still picks the λ labelled candidates that join D.
# Measured (3 seeds, stopping.max_labels=251 stopping.target_g=1.1, mean off-grid mm at the
# last step within 51 / 101 / 251 labels): 8.8 / 3.2 / 1.5 (rvm1_reach 9.2 / 3.4 / 1.5, rvm1_plus
# 95 / 64 / 23, rvm1_random 7.4 / 3.2 / 1.5 on the same seeds); 16 % of queries unreachable
# (rvm1_plus 19 %); Spearman of the estimate with eq. 10 on the children asked 0.13.
# Use: selfteach-train +experiment=rvm1_committee
defaults:
  - /experiment/rvm1_reach
  - _self_

name: rvm1_committee
creation:
  committee:
    size: 8
