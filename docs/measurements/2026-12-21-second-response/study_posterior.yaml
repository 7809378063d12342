extends: config/config.yaml
screening:
  seed_base: 1000
response_surface:
  seed_base: 2000
verification:
  seeds:
  - 3001
  - 3002
  - 3003
  - 3004
  - 3005
  bending:
    enabled: false
calibration:
  refine: true
  seed_base: 5000
  method: sequential
  sequential:
    seed_base: 7000
    seed: 0
    batch: 2
  posterior:
    bending:
      enabled: true
      settings: 6
      seeds: 2
      measured_sd_Pa: 2550.0
