source: 'simulated, not measured: the default study at the calibrated levels (tiny
  profile) with capillary_bridges switched on (docs/measurements/2026-12-16-locate/capillary.yaml),
  seeds 201-203'
notes: front-view renders of simulated piles, azimuth 0 (demcal.diagnose.photograph);
  the angle repeats are each run's geometric angle (result.json angle_deg), the angle
  the calibration targets
pile:
  photos:
  - file: pile_201.png
    mm_per_px: 0.25
    floor_row: 283
  - file: pile_202.png
    mm_per_px: 0.25
    floor_row: 282
  - file: pile_203.png
    mm_per_px: 0.25
    floor_row: 260
  angle_deg:
    repeats:
    - 86.914
    - 84.3371
    - 78.1672
