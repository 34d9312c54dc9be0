# Creation: breed candidate inputs from D — reproductivity (eq. 15), two-point crossover (eq. 12),
# mutation with rate μ (eq. 13) — when C holds fewer than λ candidates.
defaults:
  - base_creation

source: genetic  # genetic: bred from D; pool: the candidates are the whole reachable grid
mu: 0.05  # μ: mutation rate per gene
offspring: 20  # children bred per creation round
schedule: when_needed  # when_needed (the paper: |C| < λ) | every_step
reproductivity: general  # general (eq. 15) | class_balanced (eq. 11/23)
max_rounds: 20  # rounds per creation phase before giving up on refilling C
brood: 0  # > offspring: breed this many, query only the offspring farthest from known inputs (beyond the paper)
# code: breed the input units (bits of a thermometer/binary/Gray code); real: one real gene per coordinate
# (breeder mutation) whatever the input code, children labelled where they lie
genes: code
