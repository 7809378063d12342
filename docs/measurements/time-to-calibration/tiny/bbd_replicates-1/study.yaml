extends: config/tiny.yaml
screening:
  seed_base: 11000
response_surface:
  seed_base: 12000
  replicates: 2
verification:
  seeds:
  - 13001
  - 13002
  bending:
    enabled: false
calibration:
  refine: true
  seed_base: 15000
  method: pb_bbd
