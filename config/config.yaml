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

# The default study runs at `tiny` so that `make reproduce` ends with a verified calibration on 2
# cores in under 2 h (docs/calibration.md, "Choosing the default"): the seed-to-seed spread, not the
# design, sets the price of a verified mean, and a `standard` run costs 14x a `tiny` one. No profile
# is converged (docs/profiles-and-convergence.md): the calibrated parameters hold for the model at
# this profile, not for the real material. PROFILE=standard (make) or --config profile=... switches.
profile: tiny

# Fidelity profiles. particle_scale s multiplies every particle length (coarse graining); the
# surface energy is multiplied by s^2 so the Bond number (adhesion / weight) stays the paper's.
# geometry_scale multiplies the cylinder and fill; stiffness_reduction divides particle Young's
# moduli (the time step grows with its square root); lift_speed_factor multiplies the lift speed.
# adhesion_under_stiffness_reduction: keep_pull_off (absent = this: surface energy unchanged) or
# keep_separation_work (x k^-0.4). Measured (docs/measurements/2026-12-13-stiffness-adhesion.md): at tiny,
# Table 1 centre, keep_pull_off at k = 100 is 17.6 deg steeper than the real stiffness;
# keep_separation_work at k = 10 matches it within 0.11 deg on 4 of 5 seeds.
# progress_log_every_s (default 60): wall seconds between progress lines of a long phase in the run's log.
profiles:
  tiny:     {particle_scale: 1.0, geometry_scale: 0.7, stiffness_reduction: 100, lift_speed_factor: 100,
             dt_safety: 0.3, settle_max_time: 1.5, rest_max_time: 2.0, rest_speed_fraction: 0.1, rest_moving_fraction: 0.02}
  quick:    {particle_scale: 1.0, geometry_scale: 0.85, stiffness_reduction: 100, lift_speed_factor: 50,
             dt_safety: 0.3, settle_max_time: 2.0, rest_max_time: 3.0, rest_speed_fraction: 0.1, rest_moving_fraction: 0.02}
  standard: {particle_scale: 1.0, geometry_scale: 1.0, stiffness_reduction: 100, lift_speed_factor: 20,
             dt_safety: 0.3, settle_max_time: 2.0, rest_max_time: 3.0, rest_speed_fraction: 0.1, rest_moving_fraction: 0.02}
  paper:    {particle_scale: 1.0, geometry_scale: 1.0, stiffness_reduction: 1, lift_speed_factor: 1,
             dt_safety: 0.3, settle_max_time: 3.0, rest_max_time: 10.0, rest_speed_fraction: 0.02, rest_moving_fraction: 0.01}

# Wall-clock limit of one simulation job (minutes) per profile: resources.runtime of the repose and
# bending rules, which profiles/slurm passes as the job's time limit (a profile not listed: 60).
# Measured on an idle core (docs/performance.md): repose tiny 0.5 min, quick
# 1.6, standard 7 (bending at standard 13); paper is estimated at ~16 h (docs/profiles-and-convergence.md).
job_runtime_min: {tiny: 10, quick: 30, standard: 60, paper: 1440}

# Convergence study (`snakemake -j2 convergence`, not part of the default target): each knob of a
# base profile is refined by the factor below (one at a time), every variant runs the same
# seeds, and a refinement whose mean-angle shift stays within +-tolerance_deg (95 % interval,
# seed spread included) leaves that knob converged. A list of factors is a ladder: every level
# is also judged against the finest, which says from which value on a knob is converged.
# Table: results/convergence/table.md (ladders: results/convergence/ladders.csv).
convergence:
  profiles: [tiny]
  seeds: [101, 102, 103, 104, 105]
  tolerance_deg: 1.0
  refine_by:                      # a factor, or a ladder of factors (coarse to fine)
    particle_scale: 0.8           # 20 % smaller particles: ~1.95x as many
    dt_safety: 0.5                # half the time step
    stiffness_reduction: [0.3, 0.1, 0.01]   # 3.3x, 10x stiffer, and real stiffness (k = 1 at tiny)
    lift_speed_factor: [0.3, 0.1, 0.03]     # cylinder lifted 3.3x, 10x, 33x slower

# Compressed-mat bending verification (paper: pressed at 100 mm/min to 20 kN, held 60 s; bending
# strength simulated 50,300 Pa vs measured 51,009 Pa, R2 0.976 between the curves). The paper
# prints neither the mould nor the bending rig; the defaults below are stated assumptions:
#  - the 20 kN act on a 100 x 100 mm seedling-tray mould (lab_mould_*): 2.0 MPa. The simulated
#    specimen mould (mould_*) is pressed at that same pressure, so max force = 2.0 MPa x its area.
#  - a 100 x 40 mm specimen, span 80 mm, 5 mm radius supports and loading pin (a small 3-point rig),
#    loading at 10 mm/min (common for soft mats; the paper gives no speed).
#  - fill_height: settled loose substrate before pressing; with 2-3 mm RRS spheres and ~10 mm RHB
#    husks it gives a mat 4-6 particle diameters thick.
bending_test:
  lab_mould_length: 0.100        # m
  lab_mould_width: 0.100         # m
  max_force: 20000.0             # N on the lab mould (the paper's 20 kN)
  ram_speed: 1.6667e-3           # m/s (100 mm/min); unloading at the same speed
  hold_time: 60.0                # s in the lab (simulated hold: bending_profiles.*.hold_time)
  pressure_follows_stiffness: true   # press at lab pressure / stiffness_reduction (same p/E*)
  mould_length: 0.100            # m, specimen mould along the span
  mould_width: 0.040             # m
  fill_height: 0.040             # m, settled loose fill before pressing
  settled_solid_fraction: 0.5    # solid volume = fraction x mould area x fill_height
  wall_material: steel
  span: 0.080                    # m, between the support pin axes
  support_radius: 0.005          # m
  pin_radius: 0.005              # m, loading pin
  pin_segments: 24               # facets around each pin
  pin_gap_factor: 0.05           # gap mould floor-supports and pin-mat at start, x mean diameter
  floor_clearance_factor: 1.0    # catch floor below the supports, x mat thickness under load
  loading_speed: 1.6667e-4       # m/s (10 mm/min)
  stop_drop_fraction: 0.6        # failure: the load stays below this fraction of the peak ...
  post_peak_travel_factor: 0.1   # ... over this x mat thickness of further pin travel
  max_deflection_factor: 0.6     # ... or when the pin travelled this x mat thickness
  bonds:                         # compaction bonds, contact mechanism `compaction_bonds`:
    bond_factor: 1.0             # F_n,max = bond_factor (1.5 pi gamma R* + force_factor F_hold)
    force_factor: 0.033          # share of the end-of-hold contact force (lab scale); set so tiny seed 1 gives ~51 kPa
    shear_ratio: 1.0             # F_s,max / F_n,max
    plastic_fraction: 0.9        # share of each contact's end-of-hold overlap made permanent
    reach: 1.0                   # bond contacts (1.0) or also gaps up to (reach-1) x radii
  measured_strength_Pa: 51009.0  # paper, measured
  paper_simulated_strength_Pa: 50300.0
  paper_r2: 0.97609             # paper: R2 between measured and simulated curves
  measured_curve_csv: null       # optional CSV (displacement_m, stress_Pa) for R2

# Fidelity profiles of the mat sequence (the particle_scale and stiffness_reduction of `profiles`
# apply unless overridden here; bonded_stiffness_reduction divides the particle moduli from the
# bonding on: the mat's deflection at failure grows with 1/E). geometry_scale multiplies mould, fill, span and pin radii; the
# speed factors multiply ram and loading-pin speeds; times are simulated seconds. A mat is only
# 4-6 particles thick, so quick and standard keep particle_scale 1 (no coarse graining).
bending_profiles:
  tiny:     {geometry_scale: 0.6, bonded_stiffness_reduction: 10, ram_speed_factor: 100,
             loading_speed_factor: 300,
             hold_time: 0.05, settle_time: 0.15, unload_rest_time: 0.02, eject_time: 0.03,
             dt_safety: 0.3, newton_damping: 0.3, record_every: 20, check_every: 20, smoothing_window: 5}
  quick:    {particle_scale: 1.0, geometry_scale: 0.8, bonded_stiffness_reduction: 10, ram_speed_factor: 50, loading_speed_factor: 200,
             hold_time: 0.1, settle_time: 0.2, unload_rest_time: 0.05, eject_time: 0.08,
             dt_safety: 0.3, newton_damping: 0.3, record_every: 20, check_every: 20, smoothing_window: 5}
  standard: {particle_scale: 1.0, geometry_scale: 1.0, bonded_stiffness_reduction: 5, ram_speed_factor: 20, loading_speed_factor: 100,
             hold_time: 0.2, settle_time: 0.3, unload_rest_time: 0.08, eject_time: 0.1,
             dt_safety: 0.3, newton_damping: 0.3, record_every: 20, check_every: 20, smoothing_window: 7}
  paper:    {geometry_scale: 1.0, bonded_stiffness_reduction: 1, ram_speed_factor: 1, loading_speed_factor: 1,
             hold_time: 1.0, settle_time: 0.5, unload_rest_time: 0.2, eject_time: 0.2,
             dt_safety: 0.3, newton_damping: 0.3, record_every: 50, check_every: 50, smoothing_window: 9}

# ---------------------------------------------------------------- the study's stages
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
  # The paper moved its Box-Behnken box from Table 1 to Table 4 by what its own EDEM model did; we
  # choose ours by what our model does. At Table 4's surface energies (X9 0.5-1.5, X10 1-3 J/m2) our
  # 2-3 mm RRS spheres stand as columns: the default study at `quick` on 2026-12-13 measured 23 of
  # the 29 runs at 88-90 deg (every run with X9 >= 1.0), the quadratic could not reach 37.36 deg
  # and the optimum stage stopped. The Bond number decides it (docs/measurements/2026-12-13-standing-columns.md), so the
  # box keeps Table 1's ranges for X9 and X10, which bracket the target in our model. Table 4 as
  # printed: X9 {low: 0.5, high: 1.5}, X10 {low: 1.0, high: 3.0}.
  ranges:
    X4:  {low: 0.1,  high: 0.3}   # Table 4 = Table 1
    X6:  {low: 0.02, high: 0.06}  # Table 4 = Table 1
    X9:  {low: 0.1,  high: 0.7}   # Table 1 (Table 4: 0.5-1.5)
    X10: {low: 0.2,  high: 0.8}   # Table 1 (Table 4: 1.0-3.0)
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

# Refine stage (docs/calibration.md): correct the optimum until the 95 % interval of the simulated
# mean angle lies inside target +- tolerance_deg. At tiny the seed spread is sd ~7-8.5 deg, so a
# +-1 deg interval needs ~400-600 seeds at one setting (2-3 h of 2 cores for that round alone);
# +-2 deg needs ~100-150, which fits the 2 h the default study may take.
calibration:
  refine: true
  tolerance_deg: 2.0
  max_runs: 300                   # refine runs; at tiny ~35 s each on a loaded core: ~90 min on 2 cores
  first_seeds: 8
  max_seeds: 250
  seed_base: 5000
  # every refine run counts: the interval is a line through all of them (the model's slope its
  # prior), read at the last setting. On this study at tiny (2026-12-21) it calibrated after 68
  # refine runs, where `one_setting` took 148 (docs/calibration.md, "The pooled-line rule")
  rule: pooled_line

verification:
  seeds: [3001, 3002, 3003, 3004, 3005]
  bending:                        # the mat bending test (bending_test) at the optimum, one run per seed
    enabled: true
    seeds: [1, 2, 3, 4, 5]        # the paper gives one simulated strength; 5 seeds show the spread

reanalysis:                       # `snakemake reanalysis`: the paper's own tables, no simulation
  pb_runs: config/paper/table2_pb_runs.csv
  pb_factors: config/paper/table1_pb_factors.csv
  bbd_runs: config/paper/table5_bbd_runs.csv
  bbd_factors: config/paper/table4_bbd_factors.csv
  drop: [X4, X4X6, X4X9, X4X10, "X4^2", "X6^2"]
  target_deg: 37.36

paper:
  dir: config/paper           # published tables for the report's side-by-side
