# Worked example (b), a real rock (README "Calibration", docs/calibration.md): Berea sandstone.
# Source of the numbers: R. E. Goodman, Introduction to Rock Mechanics, 2nd ed., Wiley, 1989: Table 3.1 (unconfined
# compressive strength qu = 73.8 MPa, tensile strength T0 = 1.17 MPa, qu/T0 = 63) and Table 6.2 (E = 19.3 GPa,
# nu = 0.38) for Berea sandstone. HONEST CAVEAT: these four values are quoted from memory of that textbook's tables,
# not re-read for this config; check them against the book before relying on the result. Table 3.1 does not say here
# which test gave T0 (the calibration compares it with the Brazilian disc's sigma_t = 2 Pmax/(pi D t)). The
# uncertainties below are ours (typical scatter of such tests), not the book's. The density is not in those tables:
# 2200 kg/m3 is an assumed typical value (it does not enter the quasi-static macro values).
# Two scenes: the default compression cylinder (macro E, nu, peak stress) and the default smallest Brazilian disc
# (brazilian_g200, sigma_t). Merged over config/config.yaml (laptop scale):
#   .venv/bin/snakemake calibrate --profile profiles/default --configfile config/calibration_sandstone.yaml
calibration:
  berea_sandstone:
    description: "Berea sandstone (Goodman 1989, Tables 3.1 and 6.2): micro E, nu, cohesion and tan phi"
    targets:
      macro_young_Pa: {value: 1.93e+10, relative_uncertainty: 0.10}
      macro_poisson: {value: 0.38, uncertainty: 0.04}
      peak_stress_Pa: {value: 7.38e+7, relative_uncertainty: 0.10}
      tensile_strength_Pa: {value: 1.17e+6, relative_uncertainty: 0.20}
    parameters:                     # uniform priors, SI
      young_Pa: {min: 1.5e+10, max: 5.0e+10}   # macro/micro E is about 0.63 on the default cylinder (docs/uniaxial_compression.md)
      poisson: {min: 0.05, max: 0.5}           # macro nu moves only from 0.16 to 0.19 over micro nu 0.15-0.5 (results/tables/uniaxial_micro_macro.md)
      cohesion_Pa: {min: 5.0e+6, max: 8.0e+7}
      tan_angle: {min: 0.2, max: 3.0}
    fixed: {density: 2200.0}
    samples: 16                     # 4 per parameter
    max_iterations: 3
    ess_target: 0.3
    seed: 0
