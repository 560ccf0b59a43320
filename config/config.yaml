# Default, laptop-scale study (2 cores). Every key is checked against config/schema.yaml at start.
# Units are SI unless a key says otherwise. See README.md for the reasoning behind each choice.

results_dir: results
reference_dir: reference          # the study's own tables (CSV), copied from the study

scenes: [uniaxial_compression]    # scenes the default target builds

yade:
  executable: yade                # Debian's yade 2023.02a
  threads: 1                      # -j1: on 2 cores one thread per run is fastest; runs go in parallel

resources:                        # per rule; Slurm reads runtime (min) and mem_mb from here
  default: {runtime: 30, mem_mb: 1000}
  packing: {runtime: 60, mem_mb: 2000}
  uniaxial_compression_run: {runtime: 60, mem_mb: 2000}
  tables: {runtime: 10, mem_mb: 2000}

packings:
  # The study's cylinder is 0.2 m x 0.1 m with radii 0.3-3 mm (~100k particles). At laptop scale the
  # cylinder is halved (0.1 m x 0.05 m, same height/diameter = 2) and the radii coarsened to
  # 1.2-3.6 mm (ratio 3): about 1,500 particles.
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.025, 0.1]            # radius, height (m)
    radius_range: [1.2e-3, 3.6e-3]
    seed: 1

uniaxial_compression:
  packing: uniaxial_cylinder
  parameter_sets: config/uniaxial_parameter_sets.csv   # the study's Tables 2 and 4 (39 sets)
  sets: all                       # or a list of set_id values
  units:
    # The study prints micro Young's modulus in MPa and cohesion as "dimensionless". We read both in
    # MPa (the unit of youngsModulus in the same parameter set): with that reading the samples that
    # broke in the study are those with cohesion/E <= 0.01, as they are here. See README.md.
    young_to_Pa: 1.0e+6
    cohesion_to_Pa: 1.0e+6
  friction: 0.4                   # contacts after breakage; the study's dynamicMu (its staticMu 0.6 has no YADE twin)
  damping: 0.0                    # YADE local damping; the study's viscous 0.002 1/s is negligible in SI (README)
  dt_fraction: 0.5                # dt = fraction x min(Eq. 21, P-wave estimate)
  allow_dt_above_bound: false
  velocity_over_c: 2.0e-4         # platen speed / P-wave speed sqrt(E/rho), each platen
  ramp_transits: 5                # velocity ramp length in P-wave transits of the sample height
  record_every: 200               # steps between records
  strain_cap: 0.05                # the study's total platen travel: 2e6 steps x 5e-6 s x 2 x 0.5 mm/s / 0.2 m
  stop_drop_fraction: 0.3         # failure: stress below this fraction of the peak, after the peak
  bond_detection_factor: 1.05     # pairs closer than 1.05 (R1+R2) are bonded
  criterion: yade                 # yade: YADE's force criterion (Eq. 18); eq17: the study's Eq. 17 from Python
  eq17_every: 10                  # steps between Eq. 17 checks when criterion = eq17
  max_steps: 2000000
