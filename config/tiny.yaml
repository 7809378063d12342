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
  factors: [X4, X6, X9, X10]
response_surface:
  factors: [X6, X9, X10]
  center_points: 2                # 12 edge + 2 centre = 14 runs (2 centres give 1 pure-error df)
  reduction: backward
  drop: null
verification:
  seeds: [3001, 3002]
