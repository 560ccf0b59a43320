# Worked example (README "Your own material"): the compression and Brazilian scenes on a material of one's
# own instead of the study's. "An example material": the numbers are illustrative, not a measured rock.
# Merged over config/config.yaml (laptop scale) or, for a try in under two minutes, over config/smoke.yaml:
#   .venv/bin/snakemake study --profile profiles/default --configfile config/examples/own_material.yaml
#   .venv/bin/snakemake study --profile profiles/default --configfile config/smoke.yaml config/examples/own_material.yaml
# Only what differs from the base config is given; units as in config/uniaxial_parameter_sets.csv.
results_dir: results_own            # a results dir of its own: the study's tables stay as they are

scenes: [uniaxial_compression, brazilian]

packings:
  # One Brazilian disc of its own size: radius 3 mm, thickness 2 mm, radii 0.2-0.4 mm (about 300 particles).
  own_disc: {shape: cylinder, dims: [0.003, 0.002], radius_range: [2.0e-4, 4.0e-4], seed: 1}

uniaxial_compression:
  # Three sets of the example material (density 2500 kg/m3, micro E 20 and 40 GPa, nu 0.2), columns and
  # units as config/uniaxial_parameter_sets.csv: micro_young and micro_cohesion in MPa (units: below).
  # Cohesion/E = 0.005 breaks within the 5 % strain cap here, 0.2 does not (README: the study's sets that
  # broke have cohesion/E <= 0.01): two sets break, one does not.
  parameter_sets: config/examples/own_material_sets.csv
  sets: all

brazilian:
  packings: [own_disc]              # one disc: the scaling claims over Rmax/Rmin say "not applicable (one disc)"
  young: 4.0e+4                     # bond Young's modulus, MPa (brazilian.units.young_to_Pa 1e6): 40 GPa
  poisson: 0.2
  cohesion: 200.0                   # MPa (brazilian.units.cohesion_to_Pa 1e6): cohesion/E = 0.005
  tan_angle: 1.0
  density: 2500.0                   # kg/m3

uncertainty:                      # the seed scatter of one's own sets (config.yaml names the study's): one set, two seeds
  uniaxial_compression: [ex_e40_c200]
  brazilian: []
