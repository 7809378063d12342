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
  # Table 4's ranges (X9 0.5-1.5, X10 1-3 J/m2) make tiny piles cohesive columns that stand where
  # the cylinder was: all 14 BBD runs measured 82-90 deg on 2026-12-13 and no setting reached the
  # 37.36 deg target. The CI study keeps the Table 1 ranges, where tiny piles do slump (X9 0.1 ->
  # 12 deg, 0.7 -> 51 deg in tests/physics/test_repose.py).
  ranges:
    X6:  {low: 0.02, high: 0.06}
    X9:  {low: 0.1,  high: 0.7}
    X10: {low: 0.2,  high: 0.8}
  center_points: 2                # 12 edge + 2 centre = 14 runs (2 centres give 1 pure-error df)
  reduction: backward
  drop: null
# No refine stage here: this box does not calibrate at CI size. Measured 2026-12-15 (this config,
# tolerance 4 deg, refine seeds 5001-): the seed spread grows with the angle, sd 3.3 deg at 25 deg,
# 7.8 deg (24 seeds) at 39 deg where standing columns mix with heaps, so after 41 runs the best
# round was 39.53 +- 3.43 deg (23 seeds) and +-4 deg needed ~35 seeds at a setting closer to target:
# more than 60 runs, ~25 min of 2 cores on top of this study's ~10 (docs/calibration.md). The
# default study (config.yaml) is the verified calibration; the CI test runs this study with a
# reduced refine stage to exercise every step.
calibration:
  refine: false
verification:
  seeds: [3001, 3002]
  bending:
    enabled: true
    seeds: [1, 2]                 # seed 1 is the one the bond rule's force_factor was fitted on
