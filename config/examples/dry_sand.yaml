# Calibrate your own material: a dry, non-cohesive quartz sand, by config only.
#   snakemake -j2 --configfile config/examples/dry_sand.yaml
# One particle material (spheres), one wall material, no adhesion; six contact factors screened
# by a PB-8, a Box-Behnken on the three that matter most for a dry pile, target 33.0 deg.
# Density, stiffness and friction ranges are typical literature values for dry silica sand; the low
# restitution, the rolling floor and the lift speed were chosen so that the box brackets 33 deg at
# the tiny profile (measured, below). All are assumptions, not a measurement of a sand: replace
# materials, ranges and optimisation.target_deg with your own.
study:
  name: dry_sand_example
  description: dry quartz sand, coarse-grained spheres, Hertz-Mindlin + rolling resistance, no cohesion
  response: repose_angle_deg

materials:
  sand:  {role: particle, density: 2650.0, young_modulus: 5.0e+7, poisson_ratio: 0.25}
  steel: {role: wall, density: 7850.0, shear_modulus: 7.9e+10, poisson_ratio: 0.3}

particles:
  sand: {shape: sphere, radius_min: 1.5e-3, radius_max: 2.0e-3}   # coarse-grained (real d50 ~ 0.5 mm)

mix:
  volume_ratio: {sand: 1}

contact:
  mechanisms: [hertz_mindlin, rolling_constant_torque]   # dry: no adhesion mechanism
  default_pair: sand-sand
  pairs:
    # restitution 0.1 and a rolling floor (sand-steel rolling 0.5): with the first baseline (0.5, 0.10)
    # no setting of the box piled above 28 deg at tiny (docs/calibration.md, "The sand example")
    sand-sand:  {restitution: 0.1, static_friction: 0.6, rolling_friction: 0.25, surface_energy: 0.0}
    sand-steel: {restitution: 0.1, static_friction: 0.55, rolling_friction: 0.5, surface_energy: 0.0}

factors:
# The box of the Box-Behnken factors (X2, X3, X5) brackets 33 deg at tiny: seed 11, X1 = X4 = 0.1,
# X6 = 0.5, measured 2026-12-15: low corner (0.3, 0.05, 0.3) 21.7 deg, centre 32.8, (0.5, 0.2, 0.4)
# 32.2, (0.9, 0.6, 0.8) 42.9. The screen checks it again before the design (screening.check_target).
  X1: {parameter: restitution,      pair: sand-sand,  low: 0.1,  high: 0.5}
  X2: {parameter: static_friction,  pair: sand-sand,  low: 0.3,  high: 0.9}
  X3: {parameter: rolling_friction, pair: sand-sand,  low: 0.05, high: 0.45}
  X4: {parameter: restitution,      pair: sand-steel, low: 0.1,  high: 0.5}
  X5: {parameter: static_friction,  pair: sand-steel, low: 0.3,  high: 0.8}
  X6: {parameter: rolling_friction, pair: sand-steel, low: 0.1,  high: 0.5}

repose_test:
  cylinder_inner_diameter: 0.040
  cylinder_height: 0.080
  fill_height: 0.040
  lift_speed: 1.6667e-3
  wall_material: steel
  settled_solid_fraction: 0.58

profile: tiny
# lift 10x the lab's speed: at 100x every pile was a collapsed layer (2-14 deg in the whole first box),
# at 10x the same grains heap (14 -> 28 deg at the first box's high corner; 117-180 s a run).
# at rest: at most rest_moving_fraction of the grains faster than rest_speed_fraction x sqrt(g d)
# (config/README.md, profiles); the values the example always ran with, now stated
profiles:
  tiny:     {particle_scale: 1.0, geometry_scale: 0.75, stiffness_reduction: 10, lift_speed_factor: 10,
             dt_safety: 0.3, settle_max_time: 1.5, rest_max_time: 2.0,
             rest_speed_fraction: 0.05, rest_moving_fraction: 0.01}
  standard: {particle_scale: 1.0, geometry_scale: 1.5, stiffness_reduction: 10, lift_speed_factor: 10,
             dt_safety: 0.3, settle_max_time: 2.0, rest_max_time: 3.0,
             rest_speed_fraction: 0.05, rest_moving_fraction: 0.01}

screening:
  runs: 8
  factors: [X1, X2, X3, X4, X5, X6]
  p_threshold: 0.1

response_surface:
  from_screening: false          # with method pb_bbd, true lets the screen pick the factors (p < p_threshold)
  factors: [X2, X3, X5]
  center_points: 3
  reduction: backward

optimisation:
  target_deg: 33.0               # replace with your measured angle of repose
  measured_repeats: 5

# the verification seeds spread by 2.0 deg (3 seeds, 2026-12-15): +-1 deg would need ~36 seeds at
# ~150 s each, +-2 deg ~9
# Calibrates by the sequential search (docs/calibration.md, "Sequential calibration"): a Gaussian-
# process emulator over X2, X3, X5 chooses 2 runs a round from an 8-run Sobol start (4 settings x 2
# seeds: the sand's seed spread, ~2 deg, is small against its factors' effects) until its best
# setting is likely within 33 +- 2 deg, then the refine stage verifies it. `method: pb_bbd` runs the
# paper's path instead (PB-8 -> BBD-15 -> optimum -> verification; calibrated 2026-12-15 in 48 runs).
calibration:
  method: sequential
  refine: true
  tolerance_deg: 2.0
  max_runs: 40
  first_seeds: 4
  max_seeds: 24
  sequential:
    start_settings: 4
    batch: 2
    max_runs: 30

verification:
  seeds: [3001, 3002, 3003]
  bending: {enabled: false}      # a dry, non-cohesive sand forms no compressed mat to bend

paper: {}                        # no published study to compare with
