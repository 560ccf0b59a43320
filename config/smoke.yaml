# Tiny variant of config.yaml for the integration tests: every implemented scene in minutes on 2 cores.
# Only the keys that differ are given; Snakemake merges this over config/config.yaml.
results_dir: results_smoke

packings:
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.01, 0.04]
    radius_range: [1.0e-3, 2.0e-3]
    seed: 7

uniaxial_compression:
  packing: uniaxial_cylinder
  parameter_sets: config/uniaxial_parameter_sets.csv
  sets: [d2260_t07, d2260_t13]
  units: {young_to_Pa: 1.0e+6, cohesion_to_Pa: 1.0e+6}
  friction: 0.4
  damping: 0.0
  dt_fraction: 0.5
  allow_dt_above_bound: false
  velocity_over_c: 4.0e-4
  ramp_transits: 5
  record_every: 50
  strain_cap: 0.05
  stop_drop_fraction: 0.3
  bond_detection_factor: 1.05
  criterion: yade
  eq17_every: 10
  max_steps: 200000
