extends: config/tiny.yaml
profile: tiny_lift30
profiles:
  tiny_lift30:
    particle_scale: 1.0
    geometry_scale: 0.7
    stiffness_reduction: 100
    lift_speed_factor: 30.0
    dt_safety: 0.3
    settle_max_time: 1.5
    rest_max_time: 2.0
    rest_speed_fraction: 0.1
    rest_moving_fraction: 0.02
job_runtime_min:
  tiny_lift30: 33
screening:
  seed_base: 1000
response_surface:
  seed_base: 2000
verification:
  seeds:
  - 3001
  - 3002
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
