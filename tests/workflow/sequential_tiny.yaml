# The sequential calibration at CI size (tests/workflow/test_sequential_resume.py): config/tiny.yaml
# with calibration.method: sequential on two factors, a start of 2 settings x 2 seeds, one round of
# 2 more runs, then the hand-over (by the stop rule, or else by max_runs: the next round would pass
# 6) and a refine stage of one 2-seed round. threshold 0.999: the test kills the search in its
# second round, so the stop rule must not hand over after the start (on 2026-12-24 the start's
# hit probability was 0.969, over the default 0.9, and the search ended before round 1). Every step of
# the path runs (start, emulator, acquisition, stop rule, hand-over, refine, posterior); the verified
# sequential calibrations are docs/calibration.md's.
extends: config/tiny.yaml
study:
  name: gentiana_substrate_tiny_sequential
  description: CI-sized sequential calibration (tiny profile, 2 factors, 6 search runs)
calibration:
  method: sequential
  refine: true
  tolerance_deg: 5.0
  max_runs: 2
  first_seeds: 2
  max_seeds: 2
  sequential:
    factors: [X9, X10]
    start_settings: 2
    start_seeds: 2
    batch: 2
    threshold: 0.999
    max_runs: 6
verification:
  bending:
    enabled: false
