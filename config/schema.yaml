$schema: "http://json-schema.org/draft-07/schema#"
description: Configuration of the brittle-fracture workflow (config/config.yaml and its variants).
type: object
required: [results_dir, reference_dir, scenes, yade, resources, packings]
additionalProperties: false
definitions:
  fraction01: {type: number, exclusiveMinimum: 0, maximum: 1}
  positive: {type: number, exclusiveMinimum: 0}
  resources:
    type: object
    properties:
      runtime: {type: integer, minimum: 1, description: minutes}
      mem_mb: {type: integer, minimum: 100}
      slurm_partition: {type: string}
      slurm_account: {type: string}
    additionalProperties: false
  packing:
    type: object
    required: [shape, dims, radius_range, seed]
    additionalProperties: false
    properties:
      shape: {enum: [cylinder, box]}
      dims:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 3
        description: cylinder [radius, height]; box [lx, ly, lz] (m)
      radius_range:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
        description: "[rmin, rmax] in m, 0 < rmin <= rmax"
      seed: {type: integer, minimum: 0}
properties:
  results_dir: {type: string}
  reference_dir: {type: string}
  scenes:
    type: array
    items: {enum: [uniaxial_compression, brazilian, stretching, calving]}
    uniqueItems: true
  yade:
    type: object
    required: [executable, threads]
    properties:
      executable: {type: string}
      threads: {type: integer, minimum: 1, maximum: 256}
    additionalProperties: false
  resources:
    type: object
    required: [default]
    additionalProperties: {$ref: "#/definitions/resources"}
  packings:
    type: object
    additionalProperties: {$ref: "#/definitions/packing"}
  uniaxial_compression:
    type: object
    additionalProperties: false
    required: [packing, parameter_sets, sets, units, friction, damping, dt_fraction, allow_dt_above_bound,
               velocity_over_c, ramp_transits, record_every, strain_cap, stop_drop_fraction,
               bond_detection_factor, criterion, eq17_every, max_steps]
    properties:
      packing: {type: string}
      parameter_sets: {type: string, description: CSV with one row per parameter set}
      sets:
        oneOf:
          - {const: all}
          - {type: array, items: {type: string}, minItems: 1}
      units:
        type: object
        required: [young_to_Pa, cohesion_to_Pa]
        additionalProperties: false
        properties:
          young_to_Pa: {$ref: "#/definitions/positive"}
          cohesion_to_Pa: {$ref: "#/definitions/positive"}
      friction: {type: number, minimum: 0, maximum: 10}
      damping: {type: number, minimum: 0, exclusiveMaximum: 1}
      dt_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      allow_dt_above_bound: {type: boolean}
      velocity_over_c: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      ramp_transits: {type: number, minimum: 0}
      record_every: {type: integer, minimum: 1}
      strain_cap: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      stop_drop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      bond_detection_factor: {type: number, minimum: 1, maximum: 1.5}
      criterion: {enum: [yade, eq17]}
      eq17_every: {type: integer, minimum: 1}
      max_steps: {type: integer, minimum: 1}
