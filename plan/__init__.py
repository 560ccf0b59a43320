"""The study's plan: which runs exist, which parameters each run gets, on which packings, which checks and outputs.

Plain Python, importing neither Snakemake nor analysis/ (tests/test_plan_layering.py): the workflow (rules/*.smk)
wires these functions to files, and the tools that run YADE or ESyS themselves (analysis/cost/) call the same ones, so
a run is planned in one place. Every function takes the merged config (Snakemake's `config`, or
`plan.config.load(...)`).

    scenes       the four scenes, once (SCENES), and what `snakemake study` builds
    uniaxial_compression, brazilian, stretching, calving   one module per scene, one interface (plan/scenes.py)
    packings     packing specs, file names, the packers' arguments
    ladder, stability, radius_ratio, engine_comparison, calibration, audit, calving_cohesion   the cross-cutting studies
    checks       every check of the config (the schema, then the cross-key rules), each error naming the key
    calibration_spec   what a calibration means (targets, micro parameters); standard library only, also
                 imported by the GrainLearning venv (analysis/calibration_gl.py)
    config       loading a config as Snakemake merges it, paths under results_dir, resources
"""
