# Tiny variant of config.yaml for the integration tests: every implemented scene in minutes on 2 cores.
# Only the keys that differ are given; Snakemake merges this over config/config.yaml.
results_dir: results_smoke
tier: smoke                       # the tiny packings of the tests (every table's column `tier`)

packings:
  uniaxial_cylinder:
    packer: gengeo
    shape: cylinder
    dims: [0.01, 0.04]
    radius_range: [1.0e-3, 2.0e-3]  # GenGeo: 700 particles, 1,575 bonds, 0.7 s
    seed: 7
  # Brazilian: two tiny discs (radius 2.5 mm, thickness 2.5 mm; Rmax 0.5 mm as in config.yaml) at
  # Rmax/Rmin = 2 and 3.33: GenGeo 150 and 424 particles (328 and 1,193 bonds), under 2 s each.
  brazilian_g200: {packer: gengeo, shape: cylinder, dims: [0.0025, 0.0025], radius_range: [2.5e-4, 5.0e-4], seed: 1}
  brazilian_g333: {packer: gengeo, shape: cylinder, dims: [0.0025, 0.0025], radius_range: [1.5e-4, 5.0e-4], seed: 1}
  # Calving: the default scene scaled by 1/5 (ice 9.2 m x 2 m, tank 7 m x 4 m), radii 0.1-0.2 m:
  # GenGeo 2-D: 242 ice and 373 water particles, under 0.2 s each.
  # the calving blocks scaled by 1/5 (depth 0.4 m), 3-D as the default
  calving_ice: {packer: gengeo, shape: box, dims: [9.2, 2.0, 0.4], radius_range: [0.1, 0.2], seed: 1}
  calving_water: {packer: gengeo, shape: box, dims: [7.0, 4.0, 0.4], radius_range: [0.12, 0.24], seed: 2}
  # Stretching: a 4 mm x 4 mm x 1 mm plate of 0.15-0.3 mm spheres: GenGeo 248 particles, 514 bonds, 0.7 s
  # (insert_fails back to Appendix B's 1,000: config.yaml's plate setting is for the study's plate).
  stretching_plate: {packer: gengeo, shape: box, dims: [0.004, 0.004, 0.001], radius_range: [1.5e-4, 3.0e-4], seed: 1,
                     gengeo: {insert_fails: 1000}}

brazilian:                        # only what differs from config.yaml
  packings: [brazilian_g200, brazilian_g333]

uniaxial_compression:             # only what differs from config.yaml
  sets: [d2260_t07, d2260_t13]    # one moderately brittle and one very brittle set, both break
  max_steps: 200000

calving:                          # only what differs from config.yaml: the scene scaled by 1/5, one scenario
  heights_m: [1]
  overhangs_m: [2]
  geometry: {ledge_edge_x: -1.0, right_wall_x: 6.0, left_wall_x: -8.0, tank_bottom_y: -4.0}
  # E scales with the length (same E/(rho g L)). C from the smoke's own cohesion search (snakemake calving_cohesion
  # --configfile config/smoke.yaml, 3-D blocks, 22 Dec 2026): 1.4e5 Pa brings 5 % of the main body down, 2e5 and 3e5
  # meet all three design goals (main body kept 0.992 and 1.000): 3e5, the margin's side.
  ice: {young_Pa: 2.0e+8, cohesion_Pa: 3.0e+5}
  water: {young_Pa: 2.0e+8}
  wall_young_Pa: 2.0e+8
  settle: {max_time_s: 4.0}
  preload: {max_time_s: 0.5}
  receivers:
    radius_m: 0.4                 # the default's 1.5 m scaled by 1/5 would hold one surface particle here
    water:
      - {name: R1, x: -2.0, depth: 0.1}
      - {name: R2, x: -4.5, depth: 0.1}
      - {name: R3, x: -7.4, depth: 0.1}
      - {name: R4, x: -2.0, above_bottom: 0.4}
      - {name: R5, x: -4.5, above_bottom: 0.4}
      - {name: R6, x: -7.4, above_bottom: 0.4}
    ice:
      - {name: R1, x: -0.6, height: 1.0}
      - {name: R2, x: 0.6, height: 1.0}
      - {name: R3, x: 2.2, height: 1.0}
      - {name: R4, x: 4.2, height: 1.0}
  after_impact_s: 0.6
  detach_timeout_s: 1.5
  max_time_s: 3.0
  main_body_margin_m: 0.4

calving_cohesion:                 # the cohesion search on the smoke scenario: two cohesions (its mechanics, not a choice)
  scenarios: [h1_L2]
  cohesions_Pa: [1.4e+5, 3.0e+5]
  after_impact_s: 0.3

stretching:                       # only what differs from config.yaml: the weakest and the stiffest model
  run_models: [A, G]
  velocities: [5.0e-2]

ladder:                           # a tiny compression ladder (tests/test_error_vs_runtime.py runs `snakemake ladder`)
  scenes: [uniaxial_compression]
  uniaxial_compression: {run: d2260_t07, radius_scales: [1.25, 1.0, 0.9], dt_fractions: [0.5, 0.9], rate_factors: [1.0, 2.0], seeds: []}

engine_comparison:                # ESyS beside YADE on the smoke packings (tests/test_esys_engine.py)
  compression: [[uniaxial_cylinder, d2260_t07]]
  brazilian: [brazilian_g333]
  stretching: {models: [G], velocities: [1.0e-3, 5.0e-2]}
  calving: []                       # the ESyS calving smoke run is tests/test_esys_calving.py (a tiny scene of its own)
  scatter: {seeds: [2], packings: [brazilian_g333]}   # one other seed of the disc: the scatter columns are filled
  esys: {workers: 1, viscosity: 0.002, static_mu: 0.6, timeout_minutes: 5,
         stretching: {bond_scaling: true, mass: density, clamp_k_factor: 1.0}}

stability:                        # a 2-run sweep on the smoke cylinder: one stable, one stopped by the watchdog
  run_cases: [stiff]
  dt_factors: [0.5, 2.0]
  max_steps: 3000

uncertainty:                      # one other seed of one compression set and one disc (tests/test_uniaxial_workflow.py)
  seeds: [8]
  uniaxial_compression: [d2260_t07]
  brazilian: [brazilian_g200]
  stretching: []
  calving: []
