# demcal study: the Gentiana seedling substrate of the reference paper (rotten rice straw RRS +
# rice husk biochar RHB, Hertz-Mindlin + JKR, PB screen then Box-Behnken on the repose angle).
# Numbers are SI unless a key says otherwise. Validated against workflow/schemas/config.schema.yaml.
study:
  name: gentiana_substrate
  description: RRS + RHB substrate, 35 % moisture, mixed 7:1 by volume (paper, Tables 1-7)
  response: repose_angle_deg

materials:            # per material: density kg/m3, Young's modulus Pa (or shear modulus), Poisson
  RRS: {role: particle, density: 1130.0, young_modulus: 30.0e+6, poisson_ratio: 0.3}
  RHB: {role: particle, density: 500.0, young_modulus: 140.0e+6, poisson_ratio: 0.4}
  # the paper prints "7.9e9 MPa"; 7.9e10 Pa (79 GPa) is steel's shear modulus: E = 2G(1+v)
  steel: {role: wall, density: 7850.0, shear_modulus: 7.9e+10, poisson_ratio: 0.3}

# DEM particle sizes. The paper prints none (only that RRS was sieved to 2 mm). The surface
# energies of Table 1 hold at the DEM particle size they were calibrated with, because the
# adhesion/weight ratio (Bond number) goes as gamma/R^2; we take coarse-grained spheres of
# 2-3 mm radius, the usual EDEM practice for mm-sized biomass, and state it as an assumption.
particles:
  RRS:                # single spheres, radii uniform in [min, max]
    shape: sphere
    radius_min: 2.0e-3
    radius_max: 3.0e-3
  RHB:                # "modified straight four-sphere" husk: ~9.6 x 4 mm, thicker middle (x, y, z, r in m)
    shape: clump
    spheres:
      - [-3.0e-3, 0.0, 0.0, 1.8e-3]
      - [-1.0e-3, 0.0, 0.0, 2.0e-3]
      - [ 1.0e-3, 0.0, 0.0, 2.0e-3]
      - [ 3.0e-3, 0.0, 0.0, 1.8e-3]

mix:
  volume_ratio: {RRS: 7, RHB: 1}
  basis: solid        # 'solid' (particle volume) or 'bulk' (poured volume; needs packing_fraction)

contact:
  mechanisms: [hertz_mindlin, jkr_adhesion, rolling_constant_torque]
  default_pair: RRS-RRS          # exact from the first step of each contact (most frequent pair)
  pair_update_period: 10         # steps between per-pair corrections of the other pairs
  # baseline of every pair property; a factor (below) replaces its own property by its level.
  # Factor-controlled values here are the centres of Table 1 ranges (the paper's "intermediate level").
  pairs:
    RRS-RRS:   {restitution: 0.2,  static_friction: 0.4, rolling_friction: 0.04, surface_energy: 0.4}
    RHB-RRS:   {restitution: 0.2,  static_friction: 0.5, rolling_friction: 0.10, surface_energy: 0.5}
    RHB-RHB:   {restitution: 0.2,  static_friction: 0.5, rolling_friction: 0.10, surface_energy: 0.0}
    RRS-steel: {restitution: 0.5,  static_friction: 0.4, rolling_friction: 0.10, surface_energy: 0.0}
    RHB-steel: {restitution: 0.5,  static_friction: 0.4, rolling_friction: 0.10, surface_energy: 0.0}

factors:              # Table 1 of the paper: factor id -> one property of one pair, and its range
  X1:  {parameter: restitution,      pair: RHB-RRS,   low: 0.1,  high: 0.3}
  X2:  {parameter: static_friction,  pair: RHB-RRS,   low: 0.3,  high: 0.7}
  X3:  {parameter: rolling_friction, pair: RHB-RRS,   low: 0.05, high: 0.15}
  X4:  {parameter: restitution,      pair: RRS-RRS,   low: 0.1,  high: 0.3}
  X5:  {parameter: static_friction,  pair: RRS-RRS,   low: 0.2,  high: 0.6}
  X6:  {parameter: rolling_friction, pair: RRS-RRS,   low: 0.02, high: 0.06}
  X7:  {parameter: static_friction,  pair: RRS-steel, low: 0.3,  high: 0.5}
  X8:  {parameter: rolling_friction, pair: RRS-steel, low: 0.05, high: 0.15}
  X9:  {parameter: surface_energy,   pair: RRS-RRS,   low: 0.1,  high: 0.7, unit: J/m2}
  X10: {parameter: surface_energy,   pair: RHB-RRS,   low: 0.2,  high: 0.8, unit: J/m2}

repose_test:                      # the paper prints no cylinder size: 60 mm is ~12 particle diameters
  cylinder_inner_diameter: 0.060
  cylinder_height: 0.120
  fill_height: 0.060
  lift_speed: 1.6667e-3           # 100 mm/min, as in the lab
  cylinder_segments: 24
  wall_material: steel
  settled_solid_fraction: 0.55    # to size the sample: solid volume = fraction x filled volume

profile: standard

# Fidelity profiles. particle_scale s multiplies every particle length (coarse graining); the
# surface energy is multiplied by s^2 so the Bond number (adhesion / weight) stays the paper's.
# geometry_scale multiplies the cylinder and fill; stiffness_reduction divides particle Young's
# moduli (the time step grows with its square root); lift_speed_factor multiplies the lift speed.
profiles:
  tiny:     {particle_scale: 1.0, geometry_scale: 0.7, stiffness_reduction: 100, lift_speed_factor: 100,
             dt_safety: 0.3, settle_max_time: 1.5, rest_max_time: 2.0, rest_kinetic_ratio: 1.0e-3}
  quick:    {particle_scale: 2.5, geometry_scale: 1.25, stiffness_reduction: 100, lift_speed_factor: 20,
             dt_safety: 0.3, settle_max_time: 2.0, rest_max_time: 3.0, rest_kinetic_ratio: 1.0e-3}
  standard: {particle_scale: 2.0, geometry_scale: 1.25, stiffness_reduction: 100, lift_speed_factor: 10,
             dt_safety: 0.3, settle_max_time: 2.0, rest_max_time: 3.0, rest_kinetic_ratio: 1.0e-3}
  paper:    {particle_scale: 1.0, geometry_scale: 1.0, stiffness_reduction: 1, lift_speed_factor: 1,
             dt_safety: 0.3, settle_max_time: 3.0, rest_max_time: 10.0, rest_kinetic_ratio: 1.0e-4}

# ---------------------------------------------------------------- the study's stages (issue 4)
# Plackett-Burman screen on Table 1 ranges; every other factor stays at its contact.pairs baseline.
screening:
  runs: 12                        # PB-12, as the paper (10 factors + 1 dummy column)
  factors: [X1, X2, X3, X4, X5, X6, X7, X8, X9, X10]
  p_threshold: 0.05               # used when response_surface.from_screening is true
  seed_base: 1000                 # run i uses seed seed_base + i

# Box-Behnken on the factors the paper kept (X8 was also significant but dropped as imperceptible
# in the real test); factors outside the BBD stay at their baseline (the Table 1 centre).
response_surface:
  from_screening: false           # true: the factors with p < screening.p_threshold (checkpoint)
  factors: [X4, X6, X9, X10]
  center_points: 5                # 24 edge + 5 centre = 29 runs (paper, Table 5)
  ranges:                         # Table 4 replaces the screening range of these factors
    X4:  {low: 0.1,  high: 0.3}
    X6:  {low: 0.02, high: 0.06}
    X9:  {low: 0.5,  high: 1.5}
    X10: {low: 1.0,  high: 3.0}
  reduction: drop                 # the paper's Eq. 3; 'backward' = backward elimination at alpha_out
  drop: [X4, X4X6, X4X9, X4X10, "X4^2", "X6^2"]
  alpha_out: 0.1
  seed_base: 2000

optimisation:
  target_deg: 37.36               # measured angle of repose, mean of 5 repeats
  measured_repeats: 5
  choose: nearest_center          # several optima hit one target: verify the one nearest the centre
  starts: 64
  seed: 0

verification:
  seeds: [3001, 3002, 3003, 3004, 3005]

reanalysis:                       # `snakemake reanalysis`: the paper's own tables, no simulation
  pb_runs: tests/data/paper/table2_pb_runs.csv
  pb_factors: tests/data/paper/table1_pb_factors.csv
  bbd_runs: tests/data/paper/table5_bbd_runs.csv
  bbd_factors: tests/data/paper/table4_bbd_factors.csv
  drop: [X4, X4X6, X4X9, X4X10, "X4^2", "X6^2"]
  target_deg: 37.36

paper:
  dir: tests/data/paper           # published tables for the report's side-by-side
