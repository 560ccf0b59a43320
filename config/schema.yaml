$schema: "http://json-schema.org/draft-07/schema#"
description: Configuration of the brittle-fracture workflow (config/config.yaml and its variants).
type: object
required: [results_dir, reference_dir, scenes, tier, engine_model, esys_rule, yade, gengeo, resources, packings]
additionalProperties: false
definitions:
  fraction01: {type: number, exclusiveMinimum: 0, maximum: 1}
  positive: {type: number, exclusiveMinimum: 0}
  ladder_scene:
    type: object
    required: [run, radius_scales, dt_fractions, rate_factors]
    additionalProperties: false
    properties:
      run: {type: string, description: the base run (compression set_id, Brazilian packing, stretching <model>_v<mm/s>, calving h<H>_L<L>)}
      radius_scales:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0.3, maximum: 3, description: factor on every radius of the packing}
      dt_fractions:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      rate_factors:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0.05, maximum: 20, description: factor on the loading velocity}
      seeds:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 0, description: packing seeds of extra base rungs (scatter between realizations)}
      overrides: {type: object, description: run parameters set for every rung (e.g. after_impact_s)}
  resources:
    type: object
    properties:
      runtime: {type: integer, minimum: 1, description: minutes}
      mem_mb: {type: integer, minimum: 100}
      threads: {type: integer, minimum: 1, maximum: 256, description: "a YADE run's threads (Snakemake, Slurm's cpus per task, YADE -j); default yade.threads"}
      retries: {type: integer, minimum: 0, description: "resubmissions of a failed or timed-out job of this rule (a run that checkpoints resumes; default: the profile's retries)"}
      slurm_partition: {type: string}
      slurm_account: {type: string}
      slurm_extra: {type: string, description: "more sbatch options; replaces the default --signal=TERM@<300 s or runtime/4> (keep a --signal)"}
    additionalProperties: false
  packing:
    type: object
    required: [shape, dims, radius_range, seed]
    additionalProperties: false
    properties:
      shape: {enum: [cylinder, box, slab]}
      dims:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 3
        description: cylinder [radius, height]; box [lx, ly, lz]; slab [lx, ly, lz] (one layer at z = lz/2) (m)
      radius_range:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
        description: "[rmin, rmax] in m, 0 < rmin <= rmax"
      seed: {type: integer, minimum: 0}
      packer: {enum: [gengeo, grown], description: "gengeo (default: the study's insertion packer) or grown (packing/make_packing.py)"}
      gengeo: {$ref: "#/definitions/gengeo_settings"}
  gengeo_settings:
    type: object
    additionalProperties: false
    description: GenGeo's packer and bonding settings; lengths in units of length_unit
    properties:
      insert_fails: {type: integer, minimum: 1, description: consecutive failed insertions before the packer stops}
      max_iter: {type: integer, minimum: 1, description: iterations of the sphere fitting}
      tolerance: {type: number, exclusiveMinimum: 0, description: packing overlap tolerance (length units)}
      bond_tolerance: {type: number, exclusiveMinimum: 0, description: largest gap of a bonded pair (length units)}
      length_unit: {type: number, exclusiveMinimum: 0, description: m per GenGeo model unit (1e-3 = the study's mm)}
properties:
  results_dir: {type: string}
  reference_dir: {type: string}
  tables_only: {type: boolean, description: "true: the rule files define no rule that packs or simulates, so that `snakemake tables` rebuilds every table and figure from the records on disk (make tables sets it; on the command line --config tables_only=True, as Snakemake reads booleans there; rules/common.smk)"}
  scenes:
    type: array
    items: {enum: [uniaxial_compression, brazilian, stretching, calving]}
    uniqueItems: true
  tier:
    type: string
    pattern: "^[a-z][a-z0-9_]*$"
    description: "the packing scale a config runs at (laptop: config.yaml, study: paper.yaml, smoke: the tests'; a name of lower-case letters, digits and _), stamped with engine_model on every table under results/tables"
  engine_model: {enum: [esys, yade], description: "the DEM model of every YADE scene: ESyS-Particle's (the study's engine) or YADE's own conventions"}
  esys_rule:
    type: object
    required: [check, margin, index_growth, index_growth_intact, index_growth_near, near_steps, safety, max_interval]
    additionalProperties: false
    properties:
      check: {enum: [scheduled, every_step]}
      index_growth: {type: number, exclusiveMinimum: 0, maximum: 1, description: "failure-index growth per step a bond's refresh interval allows for"}
      index_growth_intact: {type: number, exclusiveMinimum: 0, maximum: 1, description: "the same before the first bond breaks"}
      index_growth_near: {type: number, exclusiveMinimum: 0, maximum: 1, description: "the same for the bonds beside a broken one"}
      near_steps: {type: integer, minimum: 1, maximum: 100000, description: "steps a broken bond's neighbours keep index_growth_near"}
      safety: {type: number, minimum: 1, maximum: 100, description: "factor on the measured index growth of bonds away from breaks"}
      margin: {type: number, minimum: 0, maximum: 1, description: "bonds with a failure index above 1 - margin are refreshed every step"}
      max_interval: {type: integer, minimum: 1, maximum: 10000, description: steps between refreshes of every bond, at most}
  yade:
    type: object
    required: [executable, threads]
    properties:
      executable: {type: string}
      threads: {type: integer, minimum: 1, maximum: 256}
      checkpoint_minutes: {type: number, minimum: 0, description: "wall-clock minutes between checkpoints, 0 = off"}
    additionalProperties: false
  gengeo:
    type: object
    required: [python, defaults]
    additionalProperties: false
    properties:
      python: {type: string, description: the interpreter that imports gengeo (Debian's python3-gengeo)}
      defaults:
        allOf:
          - {$ref: "#/definitions/gengeo_settings"}
          - {required: [insert_fails, max_iter, tolerance, bond_tolerance, length_unit]}
  resources:
    type: object
    required: [default]
    additionalProperties: {$ref: "#/definitions/resources"}
  packings:
    type: object
    additionalProperties: {$ref: "#/definitions/packing"}
  stretching:
    type: object
    additionalProperties: false
    required: [packing, models, run_models, units, density_kg_m3, shearK, calibration_velocity, velocities,
               break_distance, friction, viscosity, drag_bins, bond_detection_factor, clamp_gap, dt_fraction,
               allow_dt_above_bound, max_strain_per_step, ramp_time_s, record_strain, tail_fraction,
               zero_stress_fraction, zero_stress_strain, calibration_drop_fraction, strain_cap, max_steps,
               young_fit, classifier]
    properties:
      packing: {type: string}
      models:
        type: object
        minProperties: 1
        description: model name -> NRotBondPrms normalK in the study's units (Table 10)
        additionalProperties: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
      run_models:
        oneOf:
          - {const: all}
          - {type: array, items: {type: string}, minItems: 1, uniqueItems: true}
      units:
        type: object
        required: [modulus_to_Pa]
        additionalProperties: false
        properties:
          modulus_to_Pa: {type: number, exclusiveMinimum: 0, description: "factor from normalK and shearK to Pa"}
      density_kg_m3: {type: number, exclusiveMinimum: 0, maximum: 1.0e+15}
      shearK: {type: number, minimum: 0, maximum: 1.0e+9, description: NRotFrictionPrms shearK, study units}
      calibration_velocity: {type: number, exclusiveMinimum: 0, maximum: 10, description: m/s each clamp}
      velocities:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 10, description: m/s each clamp}
      break_distance: {type: number, exclusiveMinimum: 0, maximum: 10}
      friction: {type: number, minimum: 0, maximum: 10}
      viscosity: {type: number, minimum: 0, maximum: 1.0e+6, description: "1/s, drag force -viscosity m v"}
      drag_bins: {type: integer, minimum: 1, maximum: 1000}
      bond_detection_factor: {type: number, minimum: 1, maximum: 1.5}
      clamp_gap: {type: number, exclusiveMinimum: 0, maximum: 10, description: "clamp layer: gap to the face < clamp_gap x rmin"}
      dt_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      allow_dt_above_bound: {type: boolean}
      max_strain_per_step: {type: number, exclusiveMinimum: 0, maximum: 0.01}
      ramp_time_s: {type: number, minimum: 0, maximum: 100}
      record_strain: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      tail_fraction: {type: number, minimum: 0, maximum: 10}
      zero_stress_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      zero_stress_strain: {type: number, exclusiveMinimum: 0, maximum: 10}
      calibration_drop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      strain_cap: {type: number, exclusiveMinimum: 0, maximum: 100}
      max_steps: {type: integer, minimum: 1}
      young_fit:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 2
        maxItems: 2
        description: "[low, high] fractions of the peak stress between which the calibration curve is fitted"
      classifier:
        type: object
        additionalProperties: false
        required: [window, main_drop, burst, pre_peak, noise]
        properties:
          window: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          main_drop: {type: number, exclusiveMinimum: 0, maximum: 1}
          burst: {type: number, exclusiveMinimum: 0, maximum: 1}
          pre_peak: {type: number, exclusiveMinimum: 0, maximum: 1}
          noise: {type: number, exclusiveMinimum: 0, maximum: 10}
  brazilian:
    type: object
    additionalProperties: false
    required: [packings, study_rmax, units, young, poisson, cohesion, tan_angle, friction, density, damping,
               plate_young_factor, dt_fraction, allow_dt_above_bound, velocity_over_c, ramp_transits,
               records_per_transit, displacement_cap, stop_drop_fraction, bond_detection_factor, criterion,
               eq17_every, esys_every, esys_beta1, esys_beta2, esys_truncated, max_steps]
    properties:
      packings: {type: array, items: {type: string}, minItems: 1, uniqueItems: true,
                 description: "names under packings: (cylinders), one run each"}
      study_rmax: {type: number, exclusiveMinimum: 0, maximum: 1, description: "the study's Rmax (m)"}
      units:
        type: object
        required: [young_to_Pa, cohesion_to_Pa]
        additionalProperties: false
        properties:
          young_to_Pa: {$ref: "#/definitions/positive"}
          cohesion_to_Pa: {$ref: "#/definitions/positive"}
      young: {type: number, exclusiveMinimum: 0, description: "bond Young's modulus in units.young_to_Pa"}
      poisson: {type: number, exclusiveMinimum: -1, maximum: 0.5}
      cohesion: {type: number, exclusiveMinimum: 0, description: "bond cohesion in units.cohesion_to_Pa"}
      tan_angle: {type: number, minimum: 0, maximum: 10}
      friction: {type: number, minimum: 0, maximum: 10}
      density: {type: number, exclusiveMinimum: 0, maximum: 100000}
      damping: {type: number, minimum: 0, exclusiveMaximum: 1}
      plate_young_factor: {type: number, exclusiveMinimum: 0, maximum: 1000}
      dt_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      allow_dt_above_bound: {type: boolean}
      velocity_over_c: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      ramp_transits: {type: number, minimum: 0, maximum: 1000}
      records_per_transit: {type: number, exclusiveMinimum: 0, maximum: 1000}
      displacement_cap: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "plate travel / D"}
      stop_drop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      bond_detection_factor: {type: number, minimum: 1, maximum: 1.5}
      criterion: {enum: [yade, eq17, esys]}
      eq17_every: {type: integer, minimum: 1}
      esys_every: {type: integer, minimum: 1, maximum: 100000}
      esys_beta1: {type: number, minimum: 0, maximum: 10, description: "ESyS beta1, weight of |Mb|/Mb0"}
      esys_beta2: {type: number, minimum: 0, maximum: 10, description: "ESyS beta2, weight of |Mt|/Mt0"}
      esys_truncated: {type: number, exclusiveMinimum: 0, maximum: 1, description: "ESyS truncated; above 1 it changes nothing"}
      max_steps: {type: integer, minimum: 1}
  uniaxial_compression:
    type: object
    additionalProperties: false
    required: [packing, parameter_sets, sets, units, friction, damping, dt_fraction, allow_dt_above_bound,
               velocity_over_c, velocity_per_strength, ramp_transits, records_per_transit, strain_cap, stop_drop_fraction,
               bond_detection_factor, criterion, eq17_every, esys_every, esys_beta1, esys_beta2, esys_truncated,
               max_steps]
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
      velocity_per_strength: {type: number, exclusiveMinimum: 0, maximum: 100}
      ramp_transits: {type: number, minimum: 0}
      records_per_transit: {type: number, exclusiveMinimum: 0, maximum: 1000}
      strain_cap: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      stop_drop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      bond_detection_factor: {type: number, minimum: 1, maximum: 1.5}
      criterion: {enum: [yade, eq17, esys]}
      eq17_every: {type: integer, minimum: 1}
      esys_every: {type: integer, minimum: 1, maximum: 100000}
      esys_beta1: {type: number, minimum: 0, maximum: 10, description: "ESyS beta1, weight of |Mb|/Mb0"}
      esys_beta2: {type: number, minimum: 0, maximum: 10, description: "ESyS beta2, weight of |Mt|/Mt0"}
      esys_truncated: {type: number, exclusiveMinimum: 0, maximum: 1, description: "ESyS truncated; above 1 it changes nothing"}
      max_steps: {type: integer, minimum: 1}
  calving:
    type: object
    additionalProperties: false
    required: [ice_packing, water_packing, heights_m, overhangs_m, geometry, gravity, ice, water, wall_young_Pa,
               damping, dt_fraction, allow_dt_above_bound, bond_detection_factor, settle, preload, sample_rate_hz, receivers,
               detach_fraction, after_impact_s, detach_timeout_s, max_time_s, max_steps, speed_cap_factor,
               main_body_margin_m, analysis]
    properties:
      ice_packing: {type: string, description: key of packings (shape box, 3-D; or slab, planar)}
      water_packing: {type: string, description: key of packings (the ice's shape)}
      heights_m:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 100}
        minItems: 1
        uniqueItems: true
      overhangs_m:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 100}
        minItems: 1
        uniqueItems: true
      geometry:
        type: object
        additionalProperties: false
        required: [ledge_edge_x, right_wall_x, left_wall_x, tank_bottom_y]
        properties:
          ledge_edge_x: {type: number, minimum: -1000, maximum: 1000}
          right_wall_x: {type: number, minimum: -1000, maximum: 1000}
          left_wall_x: {type: number, minimum: -1000, maximum: 1000}
          tank_bottom_y: {type: number, minimum: -1000, maximum: 0}
      gravity: {type: number, exclusiveMinimum: 0, maximum: 100}
      ice:
        type: object
        additionalProperties: false
        required: [density, young_Pa, poisson, cohesion_Pa, tan_angle, friction]
        properties:
          density: {type: number, minimum: 100, maximum: 10000}
          young_Pa: {type: number, minimum: 1.0e+3, maximum: 1.0e+12}
          poisson: {type: number, exclusiveMinimum: -1, maximum: 0.5}
          cohesion_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+10}
          tan_angle: {type: number, minimum: 0, maximum: 10}
          friction: {type: number, minimum: 0, maximum: 10}
      water:
        type: object
        additionalProperties: false
        required: [density, young_Pa, ks_over_kn, friction]
        properties:
          density: {type: number, minimum: 100, maximum: 10000}
          young_Pa: {type: number, minimum: 1.0e+3, maximum: 1.0e+12}
          ks_over_kn: {type: number, minimum: 0, maximum: 1}
          friction: {type: number, minimum: 0, maximum: 10}
      wall_young_Pa: {type: number, minimum: 1.0e+3, maximum: 1.0e+12}
      damping: {type: number, minimum: 0, exclusiveMaximum: 1}
      dt_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      allow_dt_above_bound: {type: boolean}
      bond_detection_factor: {type: number, minimum: 1, maximum: 1.5}
      settle:
        type: object
        additionalProperties: false
        required: [damping, kinetic_tolerance, min_time_s, max_time_s, check_interval_s]
        properties:
          damping: {type: number, minimum: 0, exclusiveMaximum: 1}
          kinetic_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.01}
          min_time_s: {type: number, minimum: 0, maximum: 100}
          max_time_s: {type: number, exclusiveMinimum: 0, maximum: 1000}
          check_interval_s: {type: number, exclusiveMinimum: 0, maximum: 10}
      preload:
        type: object
        additionalProperties: false
        required: [damping, kinetic_tolerance, min_time_s, max_time_s]
        properties:
          damping: {type: number, minimum: 0, exclusiveMaximum: 1}
          kinetic_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.01}
          min_time_s: {type: number, minimum: 0, maximum: 100}
          max_time_s: {type: number, exclusiveMinimum: 0, maximum: 1000}
      sample_rate_hz: {type: number, minimum: 1, maximum: 100000, description: receiver sampling rate (Hz)}
      receivers:
        type: object
        additionalProperties: false
        required: [radius_m, water, ice]
        properties:
          radius_m: {type: number, exclusiveMinimum: 0, maximum: 100, description: a receiver averages the particles within this radius of its point (m)}
          water:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [name, x]  # and one of depth, above_bottom (plan/checks.py calving_problems)
              properties:
                name: {type: string}
                x: {type: number, minimum: -1000, maximum: 1000}
                depth: {type: number, minimum: 0, maximum: 1000, description: below the settled surface (m)}
                above_bottom: {type: number, exclusiveMinimum: 0, maximum: 1000, description: above the tank bottom (m)}
          ice:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [name, x, height]
              properties:
                name: {type: string}
                x: {type: number, minimum: -1000, maximum: 1000}
                height: {type: number, minimum: 0, maximum: 1000, description: above the ledge (m)}
      detach_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      after_impact_s: {type: number, exclusiveMinimum: 0, maximum: 1000}
      detach_timeout_s: {type: number, exclusiveMinimum: 0, maximum: 1000}
      max_time_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
      max_steps: {type: integer, minimum: 1}
      speed_cap_factor: {type: number, minimum: 1, maximum: 1000}
      main_body_margin_m: {type: number, minimum: 0, maximum: 100}
      analysis:
        type: object
        additionalProperties: false
        required: [main_event_fraction, onset_fraction]
        properties:
          main_event_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          onset_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, description: "onset: |a| >= this x the receiver's peak after its trigger"}
  calving_cohesion:
    # The cohesion search of the design goals (rules/calving_cohesion.smk; `snakemake calving_cohesion`,
    # docs/calving_cohesion.md). Scenarios are checked against the calving section when its target is requested.
    type: object
    additionalProperties: false
    required: [scenarios, cohesions_Pa, after_impact_s]
    properties:
      scenarios: {type: array, minItems: 1, uniqueItems: true, items: {type: string, pattern: "^h[0-9.]+_L[0-9.]+$"}, description: "scenarios h<height>_L<overhang> of the calving section"}
      cohesions_Pa: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+10}, description: "ice cohesions searched (Pa), each > 0"}
      after_impact_s: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "a run stops this long after the impact (s)"}
  ladder:
    type: object
    required: [scenes, tolerance]
    additionalProperties: false
    properties:
      scenes:
        type: array
        uniqueItems: true
        items: {enum: [uniaxial_compression, brazilian, stretching, calving]}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 1}
      uniaxial_compression: {$ref: "#/definitions/ladder_scene"}
      brazilian: {$ref: "#/definitions/ladder_scene"}
      stretching: {$ref: "#/definitions/ladder_scene"}
      calving: {$ref: "#/definitions/ladder_scene"}
  engine_comparison:
    # ESyS-Particle beside YADE (rules/engine_comparison.smk; `snakemake engine_comparison`). Names are checked
    # against `packings`, the parameter sets, brazilian.packings and the stretching models when its target is requested.
    type: object
    additionalProperties: false
    required: [esys]
    properties:
      compression:
        type: array
        description: "[packing, set_id] pairs: GenGeo cylinders in packings, sets of uniaxial_compression"
        items: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
      brazilian: {type: array, items: {type: string}, uniqueItems: true, description: GenGeo discs of brazilian.packings}
      stretching:
        type: object
        additionalProperties: false
        required: [models, velocities]
        properties:
          models: {type: array, items: {type: string}, uniqueItems: true, description: Table 10 model names}
          velocities: {type: array, items: {type: number, exclusiveMinimum: 0}, uniqueItems: true, description: m/s each clamp}
      calving: {type: array, uniqueItems: true, items: {type: string, pattern: "^h[0-9.]+_L[0-9.]+$"}, description: "calving scenarios h<height>_L<overhang> of the calving section (ESyS beside rule calving_run)"}
      scatter:
        type: object
        additionalProperties: false
        required: [seeds, packings]
        properties:
          seeds: {type: array, uniqueItems: true, items: {type: integer, minimum: 0}, description: "GenGeo seeds of ESyS's extra runs (the scatter between realizations)"}
          packings: {type: array, uniqueItems: true, items: {type: string}, description: "the cases on these packings get the extra seeds"}
      esys:
        type: object
        additionalProperties: false
        required: [workers, viscosity, static_mu, timeout_minutes]
        properties:
          workers: {type: integer, minimum: 1, maximum: 64}
          viscosity: {type: number, minimum: 0}
          static_mu: {type: number, minimum: 0}
          timeout_minutes: {type: number, exclusiveMinimum: 0}
          stretching:
            type: object
            additionalProperties: false
            required: [bond_scaling, mass, clamp_k_factor]
            properties:
              bond_scaling: {type: boolean}
              mass: {type: string, enum: [density, geo]}
              clamp_k_factor: {type: number, exclusiveMinimum: 0}
              bond_tolerance: {type: [number, "null"], exclusiveMinimum: 0, description: "model units; null: the .geo's bonds"}
  claims:
    # The claims across scenes (rules/claims.smk, plan/claims.py): further tiers whose verdicts stand beside ours, and
    # the config files that price a design at the study's scale.
    type: object
    additionalProperties: false
    properties:
      tiers:
        type: object
        description: "tier name -> the tables folder of a finished run of that tier (its <scene>_claims.csv beside ours)"
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties: {type: string, minLength: 1}
      study_scale:
        type: array
        items: {type: string, minLength: 1}
        description: "config files over config/config.yaml that give the study's scale (claims_power's second cost column)"
  uncertainty:
    # The seed scatter (rules/uncertainty.smk; in the default target): cases of the default study rerun on GenGeo
    # packings of other seeds. Cases are checked against each scene's runs before any job starts.
    type: object
    additionalProperties: false
    required: [seeds]
    properties:
      seeds: {type: array, uniqueItems: true, items: {type: integer, minimum: 0}, description: "GenGeo seeds besides the packings' own"}
      uniaxial_compression: {type: array, uniqueItems: true, items: {type: string}, description: set_id values}
      brazilian: {type: array, uniqueItems: true, items: {type: string}, description: discs of brazilian.packings}
      stretching: {type: array, uniqueItems: true, items: {type: string, pattern: "^[A-Za-z0-9]+_v[0-9.]+$"}, description: "stretching run ids, <model>_v<mm/s>"}
      calving: {type: array, uniqueItems: true, items: {type: string, pattern: "^h[0-9.]+_L[0-9.]+$"}, description: "calving scenarios h<height>_L<overhang>"}
  radius_ratio:
    # Compression sets on GenGeo cylinders of several Rmax/Rmin (rules/radius_ratio.smk; `snakemake radius_ratio`).
    # Names are checked against `packings` and the parameter sets when its target is requested.
    type: object
    additionalProperties: false
    required: [packings, sets]
    properties:
      packings: {type: array, items: {type: string}, minItems: 1, uniqueItems: true, description: names in packings}
      sets: {type: array, items: {type: string}, minItems: 1, uniqueItems: true, description: set_id values}
  sample_size:
    # The headline at the study's resolution (rules/sample_size.smk; `snakemake sample_size`, docs/sample_size.md).
    # set_id is checked against the parameter sets when its target is requested.
    type: object
    additionalProperties: false
    required: [set_id, radius_range, sizes, height_over_radius, seed, engines, study_radius_over_rmax, tolerance]
    properties:
      set_id: {type: string, description: a set_id of uniaxial_compression.parameter_sets}
      overrides: {type: object, description: "compression run keys replaced in every run (e.g. strain_cap)"}
      radius_range: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2, description: "[rmin, rmax] in m"}
      sizes: {type: array, items: {type: number, exclusiveMinimum: 0.5, maximum: 100}, minItems: 1, uniqueItems: true, description: cylinder radius / Rmax}
      yade_sizes: {type: array, items: {type: number, exclusiveMinimum: 0.5, maximum: 100}, uniqueItems: true, description: "YADE's sizes (default: sizes)"}
      esys_sizes: {type: array, items: {type: number, exclusiveMinimum: 0.5, maximum: 100}, uniqueItems: true, description: "ESyS's sizes (default: sizes)"}
      height_over_radius: {type: number, exclusiveMinimum: 0, maximum: 100}
      seed: {type: integer, minimum: 0}
      engines: {type: array, items: {enum: [yade, esys]}, uniqueItems: true}
      study_radius_over_rmax: {type: number, exclusiveMinimum: 0}
      tolerance: {type: number, minimum: 0, maximum: 1, description: "relative tolerance of the verdict (besides the 95 % half-width)"}
      gengeo_counts:
        type: object
        additionalProperties: false
        required: [size, insert_fails, old_seeding, study_dims, study_radius_range, study_count]
        properties:
          size: {type: number, exclusiveMinimum: 0.5, maximum: 100, description: cylinder radius / Rmax of the packed cylinder}
          insert_fails: {type: array, items: {type: integer, minimum: 1}, minItems: 1, uniqueItems: true}
          old_seeding: {type: array, items: {enum: [0, 1]}, minItems: 1, uniqueItems: true}
          study_dims: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2, description: "the study's cylinder radius, height (m)"}
          study_radius_range: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
          study_count: {type: number, exclusiveMinimum: 0}
          study_insert_fails: {type: array, items: {type: integer, minimum: 1}, uniqueItems: true, description: "insert_fails at which the study's own cylinder is packed too"}
      count_test:
        type: object
        additionalProperties: false
        properties:
          insert_fails: {type: array, items: {type: integer, minimum: 1}, uniqueItems: true, description: "GenGeo insert_fails of YADE's extra runs at the smallest size"}
  stability:
    # Numerical-stability sweep (rules/stability.smk, docs/stability.md): short compression runs per case
    # at each dt factor. Parameter ranges of base and cases: definitions.params below.
    type: object
    additionalProperties: false
    required: [packing, max_steps, records_per_transit, dt_factors, allow_dt_above_bound, imbalance_tolerance, base, cases,
               run_cases]
    definitions:
      params:
        type: object
        additionalProperties: false
        properties:
          density: {type: number, exclusiveMinimum: 0, maximum: 100000, description: kg/m3}
          young_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13, description: bond Young's modulus (Pa)}
          poisson: {type: number, exclusiveMinimum: -1, maximum: 0.5}
          cohesion_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
          tan_angle: {type: number, minimum: 0, maximum: 10}
          damping: {type: number, minimum: 0, exclusiveMaximum: 1}
          velocity_over_c: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          velocity_per_strength: {type: number, exclusiveMinimum: 0, maximum: 100}
    properties:
      packing: {type: string, description: a key of packings (a cylinder; the compression scene)}
      max_steps: {type: integer, minimum: 100, maximum: 1000000, description: planned steps of each run}
      records_per_transit: {type: number, exclusiveMinimum: 0, maximum: 1000}
      dt_factors:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 10, description: "dt / min(Eq. 21, P-wave)"}
      allow_dt_above_bound: {type: boolean, description: "the override: dt factors above 1 are refused without it"}
      imbalance_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, description: "|energy imbalance| that flags a run"}
      base:
        allOf:
          - {$ref: "#/properties/stability/definitions/params"}
          - required: [density, young_Pa, poisson, cohesion_Pa, tan_angle, damping, velocity_over_c, velocity_per_strength]
      cases:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9.]+$"}
        additionalProperties: {$ref: "#/properties/stability/definitions/params"}
      run_cases:
        oneOf:
          - {const: all}
          - {type: array, items: {type: string}, minItems: 1, uniqueItems: true, description: names under stability.cases}
  container:
    # The Snakefile's global `container:` (docs/container.md): every job in this image when `image` is not empty.
    type: object
    additionalProperties: false
    properties:
      image: {type: string, description: "Apptainer image every job runs in (a .sif path or docker:// URI); empty = none"}
      python: {type: string, description: "the analysis interpreter inside the image, used instead of Snakemake's own when image is set"}
  grainlearning:
    # GrainLearning 2.0.5 needs numpy < 2; the workflow's venv has numpy 2 (its Slurm executor plugin needs it), so the
    # calibration's GrainLearning steps run in a venv of their own (.venv-gl, requirements-calibration.txt, make install).
    type: object
    required: [python]
    additionalProperties: false
    properties:
      python: {type: string, description: "interpreter that imports grainlearning 2.0.5 (relative paths: to the workflow's directory)"}
  calibration:
    # Named calibrations (rules/calibration.smk, `snakemake calibrate`, docs/calibration.md): micro parameters from
    # target macro properties, GrainLearning proposing each iteration's samples. Target names and the cross-key rules
    # (prior min < max, a value for every target unless truth, fixed values of what is not calibrated) are checked by
    # analysis/config_check.py (calibration_problems).
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [targets, parameters, samples, max_iterations]
      definitions:
        target:
          type: object
          additionalProperties: false
          properties:
            value: {type: number, exclusiveMinimum: 0, description: "measured value, SI (Pa for moduli and stresses)"}
            uncertainty: {type: number, exclusiveMinimum: 0, description: "one standard deviation, SI"}
            relative_uncertainty: {type: number, exclusiveMinimum: 0, maximum: 10, description: "one standard deviation / value"}
      properties:
        description: {type: string}
        targets:
          type: object
          minProperties: 1
          description: "macro_young_Pa, macro_poisson, peak_stress_Pa (compression), tensile_strength_Pa (Brazilian)"
          additionalProperties: {$ref: "#/properties/calibration/additionalProperties/definitions/target"}
        truth:
          type: object
          additionalProperties: false
          required: [set]
          properties:
            set: {type: string, description: "set_id of uniaxial_compression.parameter_sets: the targets are this set's own macro values"}
        parameters:
          type: object
          minProperties: 1
          additionalProperties: false
          description: micro parameters to find, each with a uniform prior [min, max]
          properties:
            young_Pa:
              type: object
              additionalProperties: false
              required: [min, max]
              properties:
                min: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
                max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
            poisson:
              type: object
              additionalProperties: false
              required: [min, max]
              properties:
                min: {type: number, exclusiveMinimum: -1, maximum: 0.5}
                max: {type: number, exclusiveMinimum: -1, maximum: 0.5}
            cohesion_Pa:
              type: object
              additionalProperties: false
              required: [min, max]
              properties:
                min: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
                max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
            tan_angle:
              type: object
              additionalProperties: false
              required: [min, max]
              properties:
                min: {type: number, minimum: 0, maximum: 10}
                max: {type: number, minimum: 0, maximum: 10}
        fixed:
          type: object
          additionalProperties: false
          description: values of the micro parameters that are not calibrated (with truth, the set's own by default)
          properties:
            density: {type: number, exclusiveMinimum: 0, maximum: 100000, description: kg/m3}
            young_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
            poisson: {type: number, exclusiveMinimum: -1, maximum: 0.5}
            cohesion_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13}
            tan_angle: {type: number, minimum: 0, maximum: 10}
        samples: {type: integer, minimum: 2, maximum: 10000, description: "runs per iteration (GrainLearning's num_samples)"}
        max_iterations: {type: integer, minimum: 1, maximum: 100}
        ess_target: {type: number, exclusiveMinimum: 0, maximum: 1, description: "GrainLearning's target effective sample size / samples (default 0.3)"}
        posterior_change_tol: {type: number, exclusiveMinimum: 0, maximum: 1, description: "also stop when no posterior mean moved by more than this x its prior range (default: off)"}
        gmm_components: {type: integer, minimum: 1, maximum: 20, description: "GrainLearning GaussianMixtureModel max_num_components (default 2)"}
        seed: {type: integer, minimum: 0, description: "random_state of GrainLearning's mixture model (iteration k uses seed + k; default 0)"}
        compression_packing: {type: string, description: "cylinder of packings (default: uniaxial_compression.packing)"}
        brazilian_packing: {type: string, description: "disc of packings (default: the first of brazilian.packings)"}
