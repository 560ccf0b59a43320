# The estimate against real runs: `python -m analysis.cost.estimate --check` (results/tables/estimate_check.csv|md).
# Each case is a config (config files merged as Snakemake merges them, then `config:` over them) and a few of its
# jobs. For each case the check prints the estimate of those jobs, runs them with Snakemake on one core
# (`--cores 1`: one job at a time, so CPU time is not inflated by a neighbour), and puts the CPU seconds of each
# job's Snakemake benchmark (cpu_time) beside the prediction. Finished jobs are not run again: delete
# results_check/<case> to re-measure. Targets are relative to the case's results_dir (none: the default target).
# Two sizes per scene; the study's size where it fits this machine (2 cores, 24 GiB) in an afternoon.
cases:
  smoke:                          # the integration tests' study, whole (config/smoke.yaml's default target, tables too)
    configfiles: [config/config.yaml, config/smoke.yaml]
    config: {results_dir: results_check/smoke}
  default:                        # the laptop study (config.yaml): a sample of its jobs
    configfiles: [config/config.yaml]
    config: {results_dir: results_check/default}
    targets:
      - runs/uniaxial_compression/d2260_t07.h5
      - runs/uniaxial_compression/d2260_t03.h5
      - runs/brazilian/brazilian_g200.h5
      - runs/brazilian/brazilian_g500.h5
      - runs/stretching/A_v5.h5     # the stretching plate is the study's (10 x 10 x 1 mm, radii 0.1-0.3 mm)
      - runs/stretching/G_v50.h5
      - runs/stretching/D_v1.h5     # a calibration pull (1 mm/s)
      - runs/calving/h3_L9.h5
      - runs/stability/C1e8_dt0.9.h5
  cylinder_x1.4:                  # compression on the laptop cylinder scaled by 1.4 at the laptop's radii
    configfiles: [config/config.yaml]
    config:
      results_dir: results_check/cylinder_x1.4
      packings:
        uniaxial_cylinder: {packer: gengeo, shape: cylinder, dims: [0.035, 0.14], radius_range: [1.6e-3, 4.8e-3], seed: 1}
    targets:
      - runs/uniaxial_compression/d2260_t07.h5
      - runs/uniaxial_compression/d2260_t03.h5
  study_size:                     # config/paper.yaml, its smallest jobs: the g200 disc at the study's radii
    configfiles: [config/config.yaml, config/paper.yaml]
    config: {results_dir: results_check/study_size}
    targets:
      - runs/brazilian/brazilian_g200.h5
  study_size_calving:             # paper.yaml's calving (the study's radii) at its lowest ledge, 0.5 s after impact
    configfiles: [config/config.yaml, config/paper.yaml]
    config:
      results_dir: results_check/study_size_calving
      calving: {heights_m: [3], overhangs_m: [9], after_impact_s: 0.5}
    targets:
      - runs/calving/h3_L9.h5
  engine_smoke:                   # ESyS-Particle 2.3.5 runs of the engine comparison (one worker), smoke packings
    configfiles: [config/config.yaml, config/smoke.yaml]
    config: {results_dir: results_check/smoke}
    targets:
      - runs/esys/uniaxial_compression/uniaxial_cylinder/d2260_t07.h5
      - runs/esys/brazilian/brazilian_g333.h5
      - runs/esys/stretching/G_v1.h5
  engine_default:                 # the same on config.yaml's packings
    configfiles: [config/config.yaml]
    config: {results_dir: results_check/default}
    targets:
      - runs/esys/uniaxial_compression/uniaxial_cylinder/d2260_t07.h5
      - runs/esys/brazilian/brazilian_g500.h5
      - runs/esys/stretching/A_v5.h5
