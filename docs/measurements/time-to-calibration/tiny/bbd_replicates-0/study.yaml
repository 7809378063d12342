extends: config/tiny.yaml
screening:
  seed_base: 1000
response_surface:
  seed_base: 2000
  replicates: 2
verification:
  seeds:
  - 3001
  - 3002
  bending:
    enabled: false
calibration:
  refine: true
  seed_base: 5000
  method: pb_bbd
