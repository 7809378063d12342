extends: config/tiny.yaml
screening:
  seed_base: 21000
response_surface:
  seed_base: 22000
  replicates: 2
verification:
  seeds:
  - 23001
  - 23002
  bending:
    enabled: false
calibration:
  refine: true
  seed_base: 25000
  method: pb_bbd
