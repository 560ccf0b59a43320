"""From finished records to the study's tables and figures (runs in the workflow's venv; runs no engine).

Per scene, one module that reads its records (definitions, fits) and one that makes its tables, claims and figures:
    records                      reading any record (YADE's or ESyS's): series and attributes
    uniaxial, uniaxial_tables    compression: macro E and nu, energy shares (Tables 2-7)
    brazilian, brazilian_tables  Brazilian disc: Pmax, d_c, Epot(d_c), sigma_t (Table 8, Figs. 17-23)
    stretching, stretching_tables   stretching: macro E, strength, crack types (Tables 10-12)
    calving, calving_tables      calving: receivers, impact, onsets (Tables 14-15)
    tables                       the CSV and Markdown writers every table goes through
    claims/                      the claims: one record (Claim, Decision), one module per scene with a function per
                                 claim, the summary of every verdict, what would decide the undecided ones (docs/claims.md)
    claim_stats                  the tests behind the verdicts (curvature, exponent, slope, band), with their power
    uncertainty                  the seed scatter every verdict carries (SeedScatter) and its table
Across scenes:
    packings_table               every packing beside the study's count
    radius_ratio                 macro/micro E against Rmax/Rmin
    sample_size                  macro/micro E against cylinder radius / Rmax, extrapolated to the study's size
    calving_cohesion             the ice cohesion meeting the calving design goals (Section 5.2), and the choice
    engine_comparison            ESyS-Particle beside YADE on the same packings
    error_vs_runtime             the resolution ladder's errors against run time
    stability_tables, energy_balance   the stability sweep; where the walls' work went
    study_settings_audit         the study's own time steps against its bound
    claims_change                every verdict through the project's stages (model changes, new tests)
    calibration, calibration_gl  calibration: records side, GrainLearning side (shared definitions: plan/calibration_spec.py)
What runs YADE or ESyS-Particle itself to measure cost (benchmarks, the cost estimate, the leave-out measurement) is
in analysis/cost/; which runs exist and their parameters, in plan/.
"""
