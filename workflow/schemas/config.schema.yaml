$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  demcal study configuration (config/config.yaml). Every section rejects unknown keys so that a
  typo stops the workflow before any job; defaults given here are filled in by
  snakemake.utils.validate (and by demcal.config for the CLI). Profile knobs carry theirs as
  `x-run-default`: applied when a run's parameters are resolved, not filled into the config, so
  an unchanged profile keeps its physics hash. Cross-field rules (pairs, factor references,
  ranges) live in workflow/demcal/config/checks.py. Every key is documented in config/README.md.
type: object
additionalProperties: false
required: [study, materials, particles, mix, contact, factors, repose_test, profiles]

$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonneg: {type: number, minimum: 0}
  factor_id:
    description: >-
      any identifier (X9, mu_s_RRS, fs); not a concatenation of X-numbered names such as X1X2,
      which would read as the legacy interaction notation
    type: string
    pattern: "^[A-Za-z][A-Za-z0-9_]*$"
    not: {pattern: "^(X[0-9]+){2,}$"}
  factor_list:
    type: array
    items: {$ref: "#/$defs/factor_id"}
    uniqueItems: true
  seed: {type: integer, minimum: 0}
  range:
    type: object
    additionalProperties: false
    required: [low, high]
    properties:
      low: {type: number}
      high: {type: number}

  # Candidate mechanisms of the mismatch diagnosis (docs/mechanisms.md): off unless listed in
  # contact.mechanisms. Values are at lab scale (particle_scale 1, real stiffness): the venv
  # scales them to a profile (demcal.sim.scaling.mechanism_entry). `x-range` is the documented
  # range a diagnosis may explore; the schema's limits are only what is physically possible.
  mechanism_capillary_bridges:
    type: object
    additionalProperties: false
    properties:
      name: {const: capillary_bridges}
      law: {enum: [willett, rabinovich], default: willett, description: "bridge force: Willett et al. 2000 or Rabinovich et al. 2005"}
      moisture_content: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.06, x-range: [0.05, 0.07], description: "wet-basis mass fraction of water"}
      mobile_liquid_share: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05, x-range: [0.01, 0.3], description: "share of the water free to form bridges (the rest is absorbed)"}
      bridges_per_particle: {$ref: "#/$defs/positive", default: 6.0, x-range: [4, 8], description: "bridges the free water of one particle is spread over"}
      bridge_volume: {anyOf: [{$ref: "#/$defs/positive"}, {type: "null"}], default: null, description: "m3 per bridge; null = from the moisture"}
      surface_tension: {$ref: "#/$defs/positive", default: 0.072, x-range: [0.05, 0.073], description: "N/m (water 0.072)"}
      contact_angle_deg: {type: number, minimum: 0, exclusiveMaximum: 90, default: 40.0, x-range: [0, 70], description: "deg, liquid on the solid"}
      formation_period: {type: integer, minimum: 1, default: 10, description: "steps between scans for new contacts (a bridge forms at most this late)"}
  mechanism_consolidation_adhesion:
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name: {const: consolidation_adhesion}
      growth: {$ref: "#/$defs/nonneg", default: 20.0, x-range: [0, 200], description: "N/m: extra pull-off per metre of the largest past overlap"}
      cap: {$ref: "#/$defs/positive", default: 0.01, x-range: [0.001, 0.05], description: "N: the extra pull-off saturates here"}
      period: {type: integer, minimum: 1, default: 1, description: "steps between updates"}
  mechanism_hold_relaxation:
    type: object
    additionalProperties: false
    properties:
      name: {const: hold_relaxation}
      alpha: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.3, x-range: [0, 0.6], description: "relaxed share of the normal stiffness"}
      tau: {$ref: "#/$defs/positive", default: 10.0, x-range: [1, 60], description: "s, relaxation time (lab time; the mat test runs the clock on lab time during its hold)"}
      start_time: {$ref: "#/$defs/nonneg", default: 0.0, description: "s simulated: contacts relax from the later of their birth and this"}
      period: {type: integer, minimum: 1, default: 10, description: "steps between updates"}
  mechanism_particle_shape:
    type: object
    additionalProperties: false
    properties:
      name: {const: particle_shape}
      aspect_ratio:
        description: "length/width per particle material (>= 1; RHB's template is 2.4); materials not listed keep their shape"
        type: object
        default: {}
        x-range: [1.0, 3.0]
        additionalProperties: {type: number, minimum: 1}
  mechanism_agglomerates:
    type: object
    additionalProperties: false
    properties:
      name: {const: agglomerates}
      lump_size: {type: integer, minimum: 2, default: 4, x-range: [2, 10], description: "spheres per lump"}
      lump_fraction: {type: number, minimum: 0, maximum: 1, default: 0.1, x-range: [0, 0.4], description: "share of the lumping materials' particles in lumps"}
      bond_strength: {$ref: "#/$defs/positive", default: 0.01, x-range: [0.001, 0.1], description: "N, tensile strength of an intra-lump bond"}
      shear_ratio: {$ref: "#/$defs/nonneg", default: 1.0, description: "shear strength / tensile strength"}
      bond_overlap: {type: number, exclusiveMinimum: 0, maximum: 0.05, default: 0.001, description: "overlap of lump members at construction, x their radii"}
      materials: {anyOf: [{type: array, items: {type: string}}, {type: "null"}], default: null, description: "materials that lump (sphere materials only); null = every sphere particle material"}
  mechanism_compaction_bonds:
    type: object
    additionalProperties: false
    properties:
      name: {const: compaction_bonds}
      strength_scale: {$ref: "#/$defs/positive", default: 1.0, x-range: [0.25, 4.0], description: "multiplies the bending_test.bonds strength rule (mat test only)"}

  repose_profile:
    type: object
    additionalProperties: false
    required: [dt_safety, settle_max_time, rest_max_time]
    properties:
      particle_scale: {$ref: "#/$defs/positive", x-run-default: 1.0, description: "every particle length x s (coarse graining); surface energy x s^2"}
      geometry_scale: {$ref: "#/$defs/positive", x-run-default: 1.0, description: "cylinder diameter, height and fill x g"}
      stiffness_reduction: {type: number, minimum: 1, x-run-default: 1.0, description: "particle Young's moduli / k"}
      lift_speed_factor: {$ref: "#/$defs/positive", x-run-default: 1.0, description: "lift speed x f"}
      adhesion_under_stiffness_reduction:
        description: >-
          what the profile's stiffness_reduction k keeps of the JKR adhesion: keep_pull_off
          (surface energy unchanged: the pull-off force and Bond number stay, the separation work
          grows as k^(2/3)) or keep_separation_work (surface energy x k^(-2/5), Washino et al. 2018)
        enum: [keep_pull_off, keep_separation_work]
        x-run-default: keep_pull_off
      dt_safety: {type: number, exclusiveMinimum: 0, maximum: 1, description: "time step as a fraction of the P-wave step"}
      settle_max_time: {$ref: "#/$defs/positive", description: "s simulated, at most, for the poured sample to come to rest"}
      rest_max_time: {$ref: "#/$defs/positive", description: "s simulated, at most, for the pile to come to rest after the lift"}
      settle_min_time: {$ref: "#/$defs/nonneg", x-run-default: 0.05, description: s simulated before rest is tested}
      rest_min_time: {$ref: "#/$defs/nonneg", x-run-default: 0.05, description: s simulated before rest is tested}
      rest_speed_fraction: {$ref: "#/$defs/positive", x-run-default: 0.05, description: "at rest: slower than this x sqrt(g d)"}
      rest_moving_fraction: {type: number, minimum: 0, maximum: 1, x-run-default: 0.01, description: "at rest: at most this share of particles faster"}
      check_every: {type: integer, minimum: 1, x-run-default: 200, description: steps between watchdog and rest checks}
      progress_log_every_s: {$ref: "#/$defs/positive", x-run-default: 60.0, description: wall seconds between progress lines of a long phase}
      generation_solid_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.74, x-run-default: 0.3, description: solid fraction of the loose generated column}
      clump_discretization: {type: integer, minimum: 0, x-run-default: 12, description: "YADE appendClumped discretization (mass of overlapping members)"}
      domain_radius_factor: {$ref: "#/$defs/positive", x-run-default: 20.0, description: "a particle beyond this x cylinder radius has left the domain"}
      blowup_factor: {$ref: "#/$defs/positive", x-run-default: 2.0, description: "kinetic energy above this x the potential energy released is a blow-up"}
  bending_profile:
    type: object
    additionalProperties: false
    required: [hold_time, eject_time, settle_time, unload_rest_time, dt_safety, newton_damping]
    properties:
      particle_scale: {$ref: "#/$defs/positive", description: "overrides profiles.NAME.particle_scale for the mat"}
      stiffness_reduction: {type: number, minimum: 1, description: "overrides profiles.NAME.stiffness_reduction for the mat"}
      adhesion_under_stiffness_reduction: {enum: [keep_pull_off, keep_separation_work]}
      bonded_stiffness_reduction: {type: number, minimum: 1, description: "particle moduli / this from the bonding on (absent: the compaction's k)"}
      geometry_scale: {$ref: "#/$defs/positive", x-run-default: 1.0, description: "mould, fill, span and pin radii x g"}
      ram_speed_factor: {$ref: "#/$defs/positive", x-run-default: 1.0}
      loading_speed_factor: {$ref: "#/$defs/positive", x-run-default: 1.0}
      hold_time: {$ref: "#/$defs/nonneg", description: s simulated}
      eject_time: {$ref: "#/$defs/positive", description: s simulated}
      settle_time: {$ref: "#/$defs/positive", description: s simulated}
      unload_rest_time: {$ref: "#/$defs/nonneg", description: s simulated}
      dt_safety: {type: number, exclusiveMinimum: 0, maximum: 1}
      newton_damping: {type: number, minimum: 0, exclusiveMaximum: 1}
      check_every: {type: integer, minimum: 1, x-run-default: 20}
      record_every: {type: integer, minimum: 1, x-run-default: 20}
      smoothing_window: {type: integer, minimum: 1, x-run-default: 5}
      generation_solid_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.74, x-run-default: 0.3}
      clump_discretization: {type: integer, minimum: 0, x-run-default: 12}
      domain_radius_factor: {$ref: "#/$defs/positive", x-run-default: 3.0, description: "x half the mould diagonal"}
      blowup_factor: {$ref: "#/$defs/positive", x-run-default: 2.0}
      unload_free_force_fraction: {$ref: "#/$defs/positive", x-run-default: 1.0e-3, description: "the ram is free below this x max force"}

properties:
  extends:
    description: a base config (path relative to the repository root) that this file overrides, key by key
    type: string
  gravity: {$ref: "#/$defs/positive", default: 9.81}

  study:
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
      description: {type: string, default: ""}
      response: {type: string, default: repose_angle_deg}
      measure:
        description: which angle of result.json is the response (geometric planes or rendered image)
        enum: [angle_deg, angle_image_deg]
        default: angle_deg

  materials:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [density, poisson_ratio]
      properties:
        role: {enum: [particle, wall], default: particle}
        density: {$ref: "#/$defs/positive"}
        young_modulus: {$ref: "#/$defs/positive"}
        shear_modulus: {$ref: "#/$defs/positive"}
        poisson_ratio: {type: number, minimum: 0, exclusiveMaximum: 0.5}

  particles:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [shape]
      properties:
        shape: {enum: [sphere, clump]}
        radius_min: {$ref: "#/$defs/positive"}
        radius_max: {$ref: "#/$defs/positive"}
        spheres:
          type: array
          minItems: 1
          items:
            type: array
            minItems: 4
            maxItems: 4
            items: {type: number}

  mix:
    type: object
    additionalProperties: false
    required: [volume_ratio]
    properties:
      volume_ratio:
        type: object
        minProperties: 1
        additionalProperties: {$ref: "#/$defs/positive"}
      basis: {enum: [solid, bulk], default: solid}
      packing_fraction:
        type: object
        additionalProperties: {type: number, exclusiveMinimum: 0, maximum: 1}

  contact:
    type: object
    additionalProperties: false
    required: [mechanisms, pairs]
    properties:
      mechanisms:
        type: array
        minItems: 1
        items:
          anyOf:
            - enum: &mechanism_names [hertz_mindlin, jkr_adhesion, rolling_constant_torque,
                                      capillary_bridges, consolidation_adhesion, compaction_bonds,
                                      hold_relaxation, particle_shape, agglomerates]
            - type: object
              required: [name]
              properties:
                name: {enum: *mechanism_names}
              # the candidates' settings: checked (and defaults filled) only for their own name
              allOf:
                - {if: {properties: {name: {const: capillary_bridges}}}, then: {$ref: "#/$defs/mechanism_capillary_bridges"}}
                - {if: {properties: {name: {const: consolidation_adhesion}}}, then: {$ref: "#/$defs/mechanism_consolidation_adhesion"}}
                - {if: {properties: {name: {const: hold_relaxation}}}, then: {$ref: "#/$defs/mechanism_hold_relaxation"}}
                - {if: {properties: {name: {const: particle_shape}}}, then: {$ref: "#/$defs/mechanism_particle_shape"}}
                - {if: {properties: {name: {const: agglomerates}}}, then: {$ref: "#/$defs/mechanism_agglomerates"}}
                - {if: {properties: {name: {const: compaction_bonds}}}, then: {$ref: "#/$defs/mechanism_compaction_bonds"}}
      default_pair: {type: string}
      pair_update_period: {type: integer, minimum: 1, default: 10}
      pairs:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [restitution, static_friction, rolling_friction]
          properties:
            restitution: {type: number, exclusiveMinimum: 0, maximum: 1}
            static_friction: {$ref: "#/$defs/nonneg"}
            rolling_friction: {$ref: "#/$defs/nonneg"}
            surface_energy: {$ref: "#/$defs/nonneg", default: 0.0}

  factors:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/factor_id"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [parameter, pair, low, high]
      properties:
        parameter: {enum: [restitution, static_friction, rolling_friction, surface_energy]}
        pair: {type: string}
        low: {type: number, minimum: 0}
        high: {type: number, minimum: 0}
        unit: {type: string, default: ""}

  repose_test:
    type: object
    additionalProperties: false
    required: [cylinder_inner_diameter, cylinder_height, fill_height, lift_speed]
    properties:
      cylinder_inner_diameter: {$ref: "#/$defs/positive"}
      cylinder_height: {$ref: "#/$defs/positive"}
      fill_height: {$ref: "#/$defs/positive"}
      lift_speed: {$ref: "#/$defs/positive"}
      cylinder_segments: {type: integer, minimum: 6, default: 24}
      wall_material: {type: string, default: steel}
      settled_solid_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.74, default: 0.55}

  profile: {type: string, default: standard}

  profiles:
    description: fidelity profiles of the repose test, by name (keys in $defs/repose_profile)
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/repose_profile"}

  job_runtime_min:
    description: >-
      wall-clock limit of one simulation job at a profile, in minutes (resources.runtime of the
      simulation rules: the SLURM profile passes it as the job's time limit; a convergence variant
      scales its profile's limit by demcal.convergence.cost_multiplier). A profile not listed gets
      60. Kept out of profiles so that changing a limit changes no physics hash
    type: object
    default: {}
    additionalProperties: {type: integer, minimum: 1}

  convergence:
    description: "`snakemake -j2 convergence`: refine one profile knob at a time, same seeds, judge the shift"
    type: object
    additionalProperties: false
    default: {}
    properties:
      profiles:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
        default: [tiny]
      seeds:
        type: array
        minItems: 2
        uniqueItems: true
        items: {$ref: "#/$defs/seed"}
        default: [101, 102, 103]
      tolerance_deg: {$ref: "#/$defs/positive", default: 1.0}
      refine_by:
        description: >-
          factor each knob is multiplied by in its refined variant, or a list of factors (a
          refinement ladder, coarse to fine: each level is then also judged against the finest)
        type: object
        minProperties: 1
        additionalProperties:
          oneOf:
            - {$ref: "#/$defs/positive"}
            - {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
        default: {particle_scale: 0.8, dt_safety: 0.5, stiffness_reduction: 0.3, lift_speed_factor: 0.3}

  bending_test:
    description: compressed-mat three-point bending verification (docs/bending.md)
    type: object
    additionalProperties: false
    required: [lab_mould_length, lab_mould_width, max_force, ram_speed, hold_time, mould_length,
               mould_width, fill_height, span, support_radius, pin_radius, loading_speed, bonds]
    properties:
      lab_mould_length: {$ref: "#/$defs/positive", description: "m, the lab mould the max_force acts on"}
      lab_mould_width: {$ref: "#/$defs/positive", description: m}
      max_force: {$ref: "#/$defs/positive", description: "N on the lab mould"}
      ram_speed: {$ref: "#/$defs/positive", description: "m/s; unloading at the same speed"}
      hold_time: {type: number, minimum: 0, description: "s in the lab (simulated: bending_profiles.*.hold_time)"}
      pressure_follows_stiffness:
        description: press at lab pressure / stiffness_reduction (the same p/E*, hence the same compaction strain)
        type: boolean
        default: true
      mould_length: {$ref: "#/$defs/positive", description: "m, specimen mould along the span"}
      mould_width: {$ref: "#/$defs/positive", description: m}
      fill_height: {$ref: "#/$defs/positive", description: "m, settled loose fill before pressing"}
      settled_solid_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.74, default: 0.5}
      wall_material: {type: string, default: steel}
      span: {$ref: "#/$defs/positive", description: "m, between the support pin axes"}
      support_radius: {$ref: "#/$defs/positive", description: m}
      pin_radius: {$ref: "#/$defs/positive", description: "m, loading pin"}
      pin_segments: {type: integer, minimum: 6, default: 24}
      pin_gap_factor: {$ref: "#/$defs/nonneg", default: 0.05, description: "start gap floor-supports and pin-mat, x mean diameter"}
      floor_clearance_factor: {$ref: "#/$defs/nonneg", default: 1.0, description: "catch floor below the supports, x mat thickness under load"}
      loading_speed: {$ref: "#/$defs/positive", description: m/s}
      stop_drop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.3}
      post_peak_travel_factor: {$ref: "#/$defs/positive", default: 0.1}
      max_deflection_factor: {$ref: "#/$defs/positive", default: 0.6}
      bonds:
        description: compaction bonds (contact mechanism compaction_bonds)
        type: object
        additionalProperties: false
        required: [bond_factor, force_factor, shear_ratio]
        properties:
          bond_factor: {$ref: "#/$defs/nonneg"}
          force_factor: {$ref: "#/$defs/nonneg"}
          shear_ratio: {$ref: "#/$defs/nonneg"}
          plastic_fraction: {type: number, minimum: 0, maximum: 1, default: 1.0}
          reach: {type: number, minimum: 1, default: 1.0}
      measured_strength_Pa:
        description: measured bending strength (Pa) the verification compares with; null = none
        anyOf: [{$ref: "#/$defs/positive"}, {type: "null"}]
      paper_simulated_strength_Pa:
        description: the paper's simulated strength, shown next to ours; null = none
        anyOf: [{$ref: "#/$defs/positive"}, {type: "null"}]
      paper_r2: {anyOf: [{type: number, maximum: 1}, {type: "null"}]}
      measured_curve_csv:
        description: CSV (displacement_m, stress_Pa) of a measured curve for R2; null = peak only
        type: [string, "null"]
        default: null
  bending_profiles:
    description: fidelity profiles of the mat sequence, by name (keys in $defs/bending_profile)
    type: object
    additionalProperties: {$ref: "#/$defs/bending_profile"}

  screening:
    type: object
    additionalProperties: false
    default: {}
    properties:
      design: {enum: [plackett_burman], default: plackett_burman}
      runs: {enum: [8, 12, 16, 20, 24], default: 12}
      factors:
        description: factors of the PB screen (default every factor in `factors`)
        allOf: [{$ref: "#/$defs/factor_list"}, {minItems: 1}]
      p_threshold: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05}
      seed_base: {$ref: "#/$defs/seed", default: 1000}
      replicates:
        description: >-
          runs per design point. 1 is the paper's layout (run i, seed seed_base + i); with more,
          replicate r of every point runs with seed seed_base + r and is the r-th block of the
          screening ANOVA (pure error from the replicates)
        type: integer
        minimum: 1
        default: 1
      check_target:
        description: >-
          before the response-surface design, stop when the screen's runs and first-order model show
          the target out of the response-surface box's reach (results/pb/target_reach.json)
        type: boolean
        default: true

  response_surface:
    type: object
    additionalProperties: false
    default: {}
    properties:
      design: {enum: [box_behnken], default: box_behnken}
      from_screening:
        description: true = take the factors with p < screening.p_threshold (a checkpoint); false = `factors`
        type: boolean
        default: false
      factors:
        allOf: [{$ref: "#/$defs/factor_list"}, {minItems: 3, maxItems: 7}]
      center_points: {type: integer, minimum: 0, default: 5}
      ranges:
        description: BBD ranges that replace the screening range of a factor (Table 4 of the paper)
        type: object
        default: {}
        additionalProperties: {$ref: "#/$defs/range"}
      reduction: {enum: [drop, backward], default: backward}
      drop:
        type: array
        minItems: 1
        items: {type: string}
        description: model terms to drop (a, a:b, a^2; X-numbered factors also X4X6), checked against the factors
      alpha_out: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1}
      seed_base: {$ref: "#/$defs/seed", default: 2000}
      replicates:
        description: >-
          runs per design point. 1 is the paper's layout (run i, seed seed_base + i); with more,
          replicate r of every point runs with seed seed_base + r and is the r-th block of the
          ANOVA (pure error from the replicates)
        type: integer
        minimum: 1
        default: 1

  optimisation:
    type: object
    additionalProperties: false
    default: {}
    required: [target_deg]
    properties:
      target_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}
      measured_repeats: {type: integer, minimum: 1, default: 1}
      target_half_width: {$ref: "#/$defs/positive"}
      choose:
        description: which of several target-hitting optima to verify
        enum: [nearest_center, highest_desirability]
        default: nearest_center
      starts: {type: integer, minimum: 1, default: 64}
      seed: {$ref: "#/$defs/seed", default: 0}

  calibration:
    description: >-
      the refine stage after verification (docs/calibration.md): correct the optimum (or the
      sequential search's best setting) along the model's steepest direction until the 95 % interval of the simulated mean angle lies inside
      target +- tolerance_deg, or stop with the reason (results/calibrated/calibration.json)
    type: object
    additionalProperties: false
    default: {}
    properties:
      refine: {type: boolean, default: false, description: run the refine stage (part of the default target)}
      tolerance_deg: {$ref: "#/$defs/positive", default: 2.0}
      max_runs: {type: integer, minimum: 2, default: 100, description: DEM runs the refine stage may spend}
      first_seeds: {type: integer, minimum: 2, default: 8, description: seeds of a searching round}
      max_seeds: {type: integer, minimum: 2, default: 60, description: seeds of one setting at most}
      seed_base: {$ref: "#/$defs/seed", default: 5000, description: "the refine seeds are seed_base + 1, + 2, ..."}
      rule:
        description: >-
          how a round's interval is formed (docs/calibration.md): `one_setting`, from the last round's
          own seeds (every round starts the seed list again: common random numbers); `pooled_line`,
          from a line through every refine run, read at the last round's setting (every round takes
          the next seeds of the list; about half the runs on a synthetic truth, fewer failures)
        enum: [one_setting, pooled_line]
        default: one_setting
      method:
        description: >-
          how the setting handed to the refine stage is found: `pb_bbd`, the paper's Plackett-Burman
          screen -> Box-Behnken model -> optimum -> verification; `sequential`, a Gaussian-process
          emulator and a sequential design (calibration.sequential; docs/calibration.md, "Sequential
          calibration"), rounds of `batch` runs until the emulator's best setting is likely on target
        enum: [pb_bbd, sequential]
        default: pb_bbd
      posterior:
        description: >-
          the posterior of the sequential search (results/calibrated/posterior.*); with `bending`
          enabled the mat's bending strength is a second response: bending runs at settings spread
          over the angle's posterior, a GP of the strength, and both likelihoods on the same box
          (docs/calibration.md, "A second response")
        type: object
        additionalProperties: false
        default: {}
        properties:
          bending:
            type: object
            additionalProperties: false
            default: {}
            properties:
              enabled: {type: boolean, default: false, description: "the bending strength (bending_test.measured_strength_Pa) as a second response"}
              settings: {type: integer, minimum: 3, default: 6, description: "settings drawn from the angle's posterior (maximin over its resample)"}
              seeds: {type: integer, minimum: 2, default: 2, description: "seeds per setting: the strength's seed noise is measured from them"}
              seed_base: {$ref: "#/$defs/seed", default: 9500, description: "the runs' seeds are seed_base + 1, + 2, ... (one per run)"}
              measured_sd_Pa: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "standard uncertainty of the measured strength, Pa; required when enabled (the paper prints no spread)"}
      fidelities:
        description: >-
          a two-level sequential search (method sequential; docs/calibration.md, "Multi-fidelity"):
          a Sobol start at a cheap profile maps the landscape, the study's own profile (the
          expensive fidelity) runs the nested start and every later round, a co-kriging emulator joins
          the two; the refine stage verifies at the study profile. `cheap: null` (the default) = one
          fidelity
        type: object
        additionalProperties: false
        default: {}
        properties:
          cheap: {type: [string, "null"], default: null, description: "the cheap profile (a key of profiles); null = one fidelity"}
          expensive: {type: [string, "null"], default: null, description: "the expensive profile: must be the study's `profile` (null = it)"}
          cheap_settings: {type: [integer, "null"], minimum: 2, default: null, description: "Sobol settings of the cheap start (null = 4 x the expensive start's)"}
          cheap_seeds: {type: integer, minimum: 2, default: 2, description: seeds per cheap setting}
      sequential:
        type: object
        additionalProperties: false
        default: {}
        properties:
          factors:
            type: [array, "null"]
            items: {type: string}
            minItems: 1
            uniqueItems: true
            default: null
            description: factors the emulator searches, in their response_surface.ranges (null = response_surface.factors)
          batch: {type: integer, minimum: 1, default: 2, description: "runs per round (the -j of the caller)"}
          start_settings: {type: [integer, "null"], minimum: 2, default: null, description: "Sobol start settings (null = 2 d rounded up to a power of 2)"}
          start_seeds: {type: integer, minimum: 2, default: 2, description: seeds per start setting (the seed noise is measured from them)}
          threshold: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: hit probability at which the emulator's best setting is handed to the refine stage}
          acquisition: {enum: [hit, ei], default: hit, description: "hit: probability of target +- tolerance; ei: expected improvement on the distance to target"}
          max_runs: {type: integer, minimum: 2, default: 60, description: "runs the search may spend before it hands over its best setting anyway"}
          min_spacing: {type: number, minimum: 0, default: 0.0, description: coded distance kept between one batch's picks}
          seed: {$ref: "#/$defs/seed", default: 0, description: "seed of the Sobol designs (round k: seed + k)"}
          seed_base: {$ref: "#/$defs/seed", default: 7000, description: "the search's run seeds are seed_base + 1, + 2, ... (one per run)"}
          target_sd_deg: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "standard uncertainty of the measured angle for the posterior (null = tolerance_deg / 2: the tolerance read as a 95 % band)"}

  diagnosis:
    description: >-
      the mismatch diagnosis (docs/diagnosis.md, "Diagnosing"): `snakemake -j2 diagnose` compares the
      calibrated model with the recordings folder named here and writes results/diagnosis/; part of
      the default target when `recordings` is set
    type: object
    additionalProperties: false
    default: {}
    properties:
      recordings: {type: [string, "null"], default: null, description: "recordings folder (recordings.yaml; docs/recordings.md), relative to the repository root"}
      seeds: {type: integer, minimum: 2, default: 3, description: simulated seeds per setting}
      seed_base: {$ref: "#/$defs/seed", default: 101, description: "the diagnosis' seeds are seed_base, + 1, ... (apart from the calibration's)"}
      mechanisms:
        type: [array, "null"]
        items: {enum: [particle_shape, agglomerates, consolidation_adhesion, capillary_bridges, hold_relaxation, compaction_bonds]}
        minItems: 1
        uniqueItems: true
        default: null
        description: candidate mechanisms (null = the whole library)
      parameters:
        type: [array, "null"]
        items: {type: string}
        minItems: 1
        default: null
        description: baseline parameters the diagnosis may re-tune (null = the response-surface factors and force_factor)
      refit_steps: {type: integer, minimum: 1, default: 2, description: re-simulated refit steps at most}

  verification:
    type: object
    additionalProperties: false
    default: {}
    properties:
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/seed"}
        default: [3001, 3002, 3003, 3004, 3005]
      bending:
        description: >
          the compressed-mat bending verification at the optimum (workflow/rules/bending.smk); it needs
          the bending_test section and bending_profiles.<profile>, and a cohesive material that forms a mat
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: false}
          seeds:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/seed"}
            default: [1, 2, 3]

  reanalysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      pb_runs: {type: string, default: config/paper/table2_pb_runs.csv}
      pb_factors: {type: string, default: config/paper/table1_pb_factors.csv}
      bbd_runs: {type: string, default: config/paper/table5_bbd_runs.csv}
      bbd_factors: {type: string, default: config/paper/table4_bbd_factors.csv}
      drop:
        type: array
        items: {type: string}
        default: [X4, X4X6, X4X9, X4X10, "X4^2", "X6^2"]
      target_deg: {type: number, default: 37.36}

  paper:
    description: published numbers to compare with in the report (config/paper layout)
    type: object
    additionalProperties: false
    default: {}
    properties:
      dir: {type: string}
