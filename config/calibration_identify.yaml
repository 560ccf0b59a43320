# Worked example (a), an identifiability check (README "Calibration", docs/calibration.md): the targets are the macro
# values the workflow itself computes for the study's set d2260_t07 (Table 4: density 2260 kg/m3, micro E 100,000 MPa,
# nu 0.25, cohesion 100 MPa, tan phi 1) on the default GenGeo cylinder, so the true micro parameters are known.
# Three micro parameters are calibrated against three macro values of the compression scene; tan phi and the density
# are the set's own (fixed). Merged over config/config.yaml (laptop scale):
#   .venv/bin/snakemake calibrate --profile profiles/default --configfile config/calibration_identify.yaml
# Outputs: results/calibration/identify_d2260_t07/ (iterations.csv, posterior.csv), results/tables/
# calibration_identify_d2260_t07.csv|md, results/figures/calibration_identify_d2260_t07.png (the committed ones, made with engine_model yade, are under results/tables/yade_model/ and results/figures/yade_model/).
calibration:
  identify_d2260_t07:
    description: "micro E, nu and cohesion of d2260_t07 from its own macro E, nu and peak stress"
    truth: {set: d2260_t07}         # targets: this set's macro values from the workflow's own run (truth/ batch)
    targets:                        # relative uncertainties: one standard deviation of the target
      macro_young_Pa: {relative_uncertainty: 0.03}
      macro_poisson: {relative_uncertainty: 0.03}
      peak_stress_Pa: {relative_uncertainty: 0.03}
    parameters:                     # uniform priors, SI; truth: 1e11 Pa, 0.25, 1e8 Pa
      young_Pa: {min: 5.0e+10, max: 2.0e+11}
      poisson: {min: 0.1, max: 0.4}
      cohesion_Pa: {min: 5.0e+7, max: 2.0e+8}   # cohesion/E 2.5e-4 to 4e-3: every sample breaks (docs/uniaxial_compression.md: <= 0.01)
    samples: 15                     # runs per iteration: 5 per parameter
    max_iterations: 3
    ess_target: 0.3                 # GrainLearning's default
    seed: 0
