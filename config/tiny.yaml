# CI-sized study: the whole DAG at the `tiny` profile with a small design.
#   snakemake -j2 --configfile config/tiny.yaml
# Everything not given here comes from config/config.yaml (`extends`, key by key).
extends: config/config.yaml
study:
  name: gentiana_substrate_tiny
  description: CI-sized run of the default study (tiny profile, PB-8 on 4 factors, BBD-3)
profile: tiny
screening:
  runs: 8                         # PB-8: 4 factors + 3 dummy columns for the error estimate
  # Factors whose corners keep a measurable pile at the tiny profile: with X6, X9 and X10 all low
  # (Table 1 ranges) tiny piles spread out of the domain or are too flat to fit (measured
  # 2026-12-13: exit 3 "particles left the domain", and a flank with 2 surface points).
  factors: [X1, X3, X4, X7]
response_surface:
  factors: [X6, X9, X10]
  center_points: 2                # 12 edge + 2 centre = 14 runs (2 centres give 1 pure-error df)
  reduction: backward
  drop: null
verification:
  seeds: [3001, 3002]
  bending:
    enabled: true
    seeds: [1, 2]                 # seed 1 is the one the bond rule's force_factor was fitted on
