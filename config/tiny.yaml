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
  # the cylinder was (all 14 BBD runs 82-90 deg, 2026-12-13). Table 1's ranges (X9 0.1-0.7, X10
  # 0.2-0.8) put the target at the box's edge of heaps: the model's optimum verified at 23.9 deg
  # (2026-12-15). This box is centred on where the default study (config.yaml, same profile and
  # physics) verified 37.48 deg over 74 seeds: X6 0.044, X9 0.544, X10 0.479 (docs/measurements/
  # 2026-12-15-default-study-tiny.md), so the small design is fitted where the target lies.
  ranges:
    X6:  {low: 0.02, high: 0.06}
    X9:  {low: 0.4,  high: 0.7}
    X10: {low: 0.3,  high: 0.7}
  center_points: 2                # 12 edge + 2 centre = 14 runs (2 centres give 1 pure-error df)
  reduction: backward
  drop: null
# The refine stage at a tolerance a CI-sized study can reach: at tiny the seed-to-seed spread at
# the target is 6.1 deg (74 seeds, default study) to 7.8 deg (24 seeds, 2026-12-15), so a 95 %
# interval of +-0.7 x 5 deg needs ~14-30 seeds, +-2 deg ~75-100. Measured 2026-12-16: calibrated,
# 35.23 deg [32.80, 37.66] over 30 seeds after 41 refine runs (docs/calibration.md, "Measured at
# tiny"). +-5 deg checks the stage's verdict end to end within the CI budget; the verified
# calibration is the default study's (+-2 deg).
calibration:
  refine: true
  tolerance_deg: 5.0
  max_runs: 50
  first_seeds: 6
  max_seeds: 30
  seed_base: 5000
  # the CI study keeps the one-setting rule (its rounds, seeds and verdict are what
  # tests/workflow/test_tiny_e2e.py checks); the default study uses pooled_line
  rule: one_setting
verification:
  seeds: [3001, 3002]
  bending:
    enabled: true
    seeds: [1, 2]                 # seed 1 is the one the bond rule's force_factor was fitted on
