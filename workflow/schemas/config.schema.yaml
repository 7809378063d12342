$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  demcal study configuration (config/config.yaml). Every section rejects unknown keys so that a
  typo stops the workflow before any job; defaults given here are filled in by
  snakemake.utils.validate. Cross-field rules (pairs, factor references, ranges) live in
  workflow/demcal/config_checks.py.
type: object
additionalProperties: false
required: [study, materials, particles, mix, contact, factors, repose_test, profiles]

$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonneg: {type: number, minimum: 0}
  factor_id: {type: string, pattern: "^X[0-9]+$"}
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
            - enum: [hertz_mindlin, jkr_adhesion, rolling_constant_torque]
            - type: object
              required: [name]
              properties:
                name: {enum: [hertz_mindlin, jkr_adhesion, rolling_constant_torque]}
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
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      description: fidelity profile; the keys below are checked, further numeric knobs pass to the YADE script
      properties:
        particle_scale: {$ref: "#/$defs/positive"}
        geometry_scale: {$ref: "#/$defs/positive"}
        stiffness_reduction: {type: number, minimum: 1}
        lift_speed_factor: {$ref: "#/$defs/positive"}
        dt_safety: {type: number, exclusiveMinimum: 0, maximum: 1}
        settle_max_time: {$ref: "#/$defs/positive"}
        rest_max_time: {$ref: "#/$defs/positive"}
        rest_kinetic_ratio: {$ref: "#/$defs/positive"}
        adhesion_under_stiffness_reduction:
          description: >-
            what the profile's stiffness_reduction k keeps of the JKR adhesion: keep_pull_off
            (surface energy unchanged: the pull-off force and Bond number stay, the separation work
            grows as k^(2/3)) or keep_separation_work (surface energy x k^(-2/5), Washino et al.
            2018). Absent means keep_pull_off (demcal.sim.params; no schema default, so that
            profiles written before the option keep their physics hash and their finished runs)
          enum: [keep_pull_off, keep_separation_work]
      additionalProperties: {type: [number, integer, boolean, string]}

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
    description: compressed-mat three-point bending verification (keys documented in docs/bending.md)
    type: object
    properties:
      max_force: {$ref: "#/$defs/positive"}
      ram_speed: {$ref: "#/$defs/positive"}
      hold_time: {type: number, minimum: 0}
      span: {$ref: "#/$defs/positive"}
      loading_speed: {$ref: "#/$defs/positive"}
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
      bonds: {type: object}
  bending_profiles:
    description: per-profile numerics of the bending sequence (docs/bending.md)
    type: object
    additionalProperties: {type: object}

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
        items: {type: string, pattern: "^X[0-9]+(X[0-9]+|\\^2)?$"}
      alpha_out: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1}
      seed_base: {$ref: "#/$defs/seed", default: 2000}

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
      pb_runs: {type: string, default: tests/data/paper/table2_pb_runs.csv}
      pb_factors: {type: string, default: tests/data/paper/table1_pb_factors.csv}
      bbd_runs: {type: string, default: tests/data/paper/table5_bbd_runs.csv}
      bbd_factors: {type: string, default: tests/data/paper/table4_bbd_factors.csv}
      drop:
        type: array
        items: {type: string}
        default: [X4, X4X6, X4X9, X4X10, "X4^2", "X6^2"]
      target_deg: {type: number, default: 37.36}

  paper:
    description: published numbers to compare with in the report (tests/data/paper layout)
    type: object
    additionalProperties: false
    default: {}
    properties:
      dir: {type: string}
