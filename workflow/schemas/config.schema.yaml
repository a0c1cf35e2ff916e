$schema: "https://json-schema.org/draft/2020-12/schema"
title: leadercells workflow configuration
description: >
  config/config.yaml (documented key by key in config/README.md). Units: um, h. The Snakefile
  checks the config against this schema before planning any job, then asks
  leadercells.experiments.validate_experiments for what a schema cannot see (parameter names
  against leadercells.params.MODEL_KEYS, parameter types per substrate x grid combination).
type: object
additionalProperties: false
required: [substrates, analysis, experiments]

properties:
  model:
    description: "Model knobs shared by every substrate; a substrate block, set: or grid: may override them."
    type: object
    $ref: "#/$defs/model_keys"
    unevaluatedProperties: false

  substrates:
    description: One block of Table 1 seeding and Table 2 parameters per substrate.
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      allOf:
        - $ref: "#/$defs/substrate_keys"
        - $ref: "#/$defs/model_keys"
      required: [diameter, n_cells, U0, A0, U1, A1, U2, A2, U3, A3, alpha, tau, beta, T0, kappa,
                 Fcable, Fmax, Hmax, sigma0, sigma1, rho0, sigma_G]
      unevaluatedProperties: false

  analysis:
    description: Measurements (docs/model.md section 9).
    type: object
    additionalProperties: false
    required: [measure_time, band, piv_interval, piv_grid]
    properties:
      measure_time: {type: number, exclusiveMinimum: 0, description: "h, time of the measurements"}
      band:
        description: "um behind the border: [inner, outer] distance of the velocity band"
        type: array
        items: {type: number, minimum: 0}
        minItems: 2
        maxItems: 2
      piv_interval: {type: number, exclusiveMinimum: 0, description: "h, displacement interval of the PIV field"}
      piv_grid: {type: number, exclusiveMinimum: 0, description: "um, PIV bin size"}

  experiments:
    description: "Each block fans out over substrate x grid x seeds (leadercells.experiments)."
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/experiment"}

  numerics:
    description: "The numerics study (docs/numerics.md; leadercells.numerics.study_plan). Time steps in h: numbers or fractions 'a/b'."
    type: object
    additionalProperties: false
    required: [pathwise, statistical]
    properties:
      schemes:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/scheme"}
      reference_scheme: {$ref: "#/$defs/scheme"}
      pathwise:
        description: Shared-noise runs over a short window, division off, against the finest dt.
        type: object
        additionalProperties: false
        required: [substrates, seeds, window, dt]
        properties:
          substrates:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/name"}
          seeds: {type: integer, minimum: 1}
          window: {$ref: "#/$defs/timestep"}
          dt:
            description: "One list for every scheme, or scheme -> list."
            oneOf:
              - {type: array, minItems: 1, items: {$ref: "#/$defs/timestep"}}
              - type: object
                minProperties: 1
                propertyNames: {$ref: "#/$defs/scheme"}
                additionalProperties: {type: array, items: {$ref: "#/$defs/timestep"}}
          full_scene: {$ref: "#/$defs/shortcut"}
          jump_um: {$ref: "#/$defs/positive"}
          shortcuts: {type: array, items: {$ref: "#/$defs/shortcut"}}
      statistical:
        description: Measurements over seeds against a reference ensemble.
        type: object
        additionalProperties: false
        required: [substrate, seeds, reference_dt]
        properties:
          substrate: {$ref: "#/$defs/name"}
          seeds: {type: integer, minimum: 2}
          seeds_per_job: {type: integer, minimum: 1}
          hours: {$ref: "#/$defs/positive"}
          reference_dt: {$ref: "#/$defs/timestep"}
          dt:
            description: "One list for every scheme, or scheme -> list (may be empty)."
            oneOf:
              - {type: array, items: {$ref: "#/$defs/timestep"}}
              - type: object
                propertyNames: {$ref: "#/$defs/scheme"}
                additionalProperties:
                  oneOf:
                    - type: "null"
                    - {type: array, items: {$ref: "#/$defs/timestep"}}
          shortcuts: {type: array, items: {$ref: "#/$defs/shortcut"}}
          measurements:
            type: array
            minItems: 1
            items: {enum: [leader_pct_border, leader_pct_all, normalised_area, radial_velocity,
                           piv_velocity, n_cells, n_detached, detached_pct, n_border, n_leaders]}
          significance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      order_fit:
        type: object
        additionalProperties: false
        properties:
          min_ratio: {$ref: "#/$defs/positive"}
          max_dt: {$ref: "#/$defs/timestep"}
      step_cost:
        type: object
        additionalProperties: false
        properties:
          sizes: {type: array, minItems: 1, items: {type: integer, minimum: 2}}
          repeats: {type: integer, minimum: 1}
          steps: {type: integer, minimum: 1}

  videos:
    description: "The supplementary videos (leadercells.figures.video_plan): name -> one run of the substrates experiment and what to draw."
    type: object
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [substrate, quantity]
      properties:
        substrate: {$ref: "#/$defs/name"}
        quantity: {enum: [vorticity, divergence, order, density_rel, speed]}
        seed: {type: integer, minimum: 0, description: "default: the substrates experiment's first seed"}
        fps: {type: integer, minimum: 1, description: "frames per second of the video (one frame per record_interval of the run)"}
        arrows: {type: boolean, description: "PIV velocity arrows over the field"}
        leaders: {type: boolean, description: "leader cells marked in magenta"}

$defs:
  scheme: {enum: [exponential, euler_maruyama, heun]}
  timestep:
    description: "h: a number > 0 or a fraction such as '1/60'"
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - {type: string, pattern: "^[0-9]+(\\.[0-9]*)?/[0-9]+(\\.[0-9]*)?$"}
  shortcut:
    description: Step shortcuts (model knobs) of a numerics variant.
    type: object
    additionalProperties: false
    minProperties: 1
    properties:
      border_interval: {type: integer, minimum: 1}
      border_method: {enum: [band, full]}
      density_interval: {type: integer, minimum: 1}
      density_method: {enum: [grid, pairs]}
      density_grid: {$ref: "#/$defs/positive"}
      neighbour_skin: {$ref: "#/$defs/nonnegative"}
      bending: {type: boolean}

  name:
    description: Used in file and directory names.
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"

  number: {type: number}
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  level: {type: [number, string, boolean]}

  experiment:
    type: object
    additionalProperties: false
    required: [substrate, seeds, hours, record]
    properties:
      substrate:
        description: "A substrate name or a list of them (each under substrates:)."
        oneOf:
          - $ref: "#/$defs/name"
          - type: array
            items: {$ref: "#/$defs/name"}
            minItems: 1
            uniqueItems: true
      seeds: {type: integer, minimum: 1, description: "runs per condition, seeds 0 .. seeds-1"}
      hours: {type: number, exclusiveMinimum: 0, description: "h simulated; at least analysis.measure_time"}
      record:
        description: "full: every record_interval; snapshots: 0, measure_time - piv_interval, measure_time (and hours)"
        enum: [full, snapshots]
      set:
        description: Fixed parameter overrides for every run of the block (names from leadercells.params.MODEL_KEYS).
        type: object
        additionalProperties: {$ref: "#/$defs/level"}
      grid:
        description: Parameter -> non-empty list of levels; the block runs their cartesian product.
        type: object
        minProperties: 1
        additionalProperties:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/level"}

  substrate_keys:
    description: Table 1 seeding and Table 2 parameters (docs/model.md sections 6-7).
    properties:
      diameter: {$ref: "#/$defs/positive", description: "um, seeding disc diameter"}
      n_cells: {type: integer, minimum: 1, description: "seeded cells"}
      U0: {$ref: "#/$defs/number", description: "h^-2, short-range repulsion strength"}
      A0: {$ref: "#/$defs/positive", description: "um, short-range repulsion length"}
      U1: {$ref: "#/$defs/number", description: "h^-2, long-range attraction strength"}
      A1: {$ref: "#/$defs/number", description: "um, long-range attraction onset"}
      U2: {$ref: "#/$defs/number", description: "um h^-2, short-range repulsion strength"}
      A2: {$ref: "#/$defs/positive", description: "um, short-range repulsion length"}
      U3: {$ref: "#/$defs/number", description: "um^-1 h^-2, long-range attraction strength"}
      A3: {$ref: "#/$defs/number", description: "um, long-range attraction onset"}
      alpha: {$ref: "#/$defs/nonnegative", description: "h^-1, friction"}
      tau: {$ref: "#/$defs/positive", description: "h, noise persistence time"}
      beta: {$ref: "#/$defs/nonnegative", description: "h^-1, alignment"}
      T0: {$ref: "#/$defs/positive", description: "h, division time at zero density"}
      kappa: {$ref: "#/$defs/number", description: "um^4 h^-2, bending modulus"}
      Fcable: {$ref: "#/$defs/number", description: "um h^-2, cable force"}
      Fmax: {$ref: "#/$defs/number", description: "um h^-2, largest border (motility) force"}
      Hmax: {$ref: "#/$defs/positive", description: "um^-1, leader curvature threshold"}
      sigma0: {$ref: "#/$defs/number", description: "um h^-3/2, noise amplitude at rho = rho0"}
      sigma1: {$ref: "#/$defs/number", description: "um h^-3/2, noise amplitude at rho = 0"}
      rho0: {$ref: "#/$defs/positive", description: "um^-2, reference (seeding) density"}
      sigma_G: {$ref: "#/$defs/positive", description: "um, density kernel width"}

  model_keys:
    description: Model knobs (docs/model.md sections 2-8); config/README.md gives defaults and units.
    properties:
      neighbours: {enum: [sectors, delaunay]}
      r_cut: {$ref: "#/$defs/positive", description: "um, neighbour cutoff"}
      symmetric: {type: boolean}
      u1_sign: {enum: [-1, 1]}
      F0: {$ref: "#/$defs/number", description: "um h^-2, Eq 6 force on concave border cells"}
      cable_direction: {enum: [outward, inward]}
      cable_flat_eps: {$ref: "#/$defs/nonnegative", description: "um^-1"}
      curvature_method: {enum: [circle, tangent]}
      curvature_stencil: {type: integer, minimum: 1}
      curvature_smoothing: {type: integer, minimum: 0}
      bending: {type: boolean}
      border_edge_max: {$ref: "#/$defs/positive", description: "um"}
      division_distance: {$ref: "#/$defs/positive", description: "um"}
      division_clock: {enum: [poisson]}
      clip_density_ratio: {type: boolean}
      dt: {$ref: "#/$defs/timestep"}
      integrator: {enum: [exponential, euler_maruyama, heun]}
      record_interval: {$ref: "#/$defs/timestep"}
      max_step_fraction: {$ref: "#/$defs/positive"}
      density_method: {enum: [grid, pairs]}
      density_grid: {$ref: "#/$defs/positive", description: "um"}
      density_interval: {type: integer, minimum: 1}
      border_interval: {type: integer, minimum: 1}
      border_method: {enum: [band, full]}
      neighbour_skin: {$ref: "#/$defs/nonnegative", description: "um"}
      seed_min_distance: {$ref: "#/$defs/positive"}
      seed_relax_time: {$ref: "#/$defs/nonnegative", description: "h"}
