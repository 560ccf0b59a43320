# Calibration (docs/calibration.md): micro parameters from a material's macro properties, GrainLearning
# proposing each iteration's samples, the scenes' own rules running them. `snakemake calibrate` runs every calibration
# of config `calibration:` (none by default: --configfile config/calibration_identify.yaml, ..._sandstone.yaml).
#
# One iteration k of calibration <name>, in results/calibration/<name>/iter<k>/:
#   calibration_samples (checkpoint)  GrainLearning proposes samples.csv (iter0: Halton over the priors; iter<k>: its
#                                     mixture model trained on iter<k-1>'s weights), then the pre-flight marks refusals
#   calibration_<scene>_run           the scene's own rule (same script, packing, stop criteria) per accepted sample
#   calibration_collect               outputs.csv: every sample's macro values from its records
#   calibration_update (checkpoint)   GrainLearning's inference: weights.csv, state.json (sigma, ESS, stop rule)
# Iteration k+1 is planned only once iter<k>/state.json exists and says go on (rules/common.smk, calibration_iterations),
# so the chain is file dependencies only: the Slurm profile runs it unchanged, and an interrupted calibration resumes
# from its last finished step without rerunning any finished run.
# The steps up to the posterior do not list their scripts as inputs (the tables do): a changed script would otherwise
# re-propose every iteration's samples through the chain of checkpoints; to redo a calibration, remove
# results/calibration/<name>/.


wildcard_constraints:
    name=r"[A-Za-z0-9_]+",
    sample=r"[A-Za-z0-9_]+",


checkpoint calibration_samples:
    input:
        unpack(lambda wildcards: calibration.propose_inputs(config, wildcards.name, wildcards.batch)),
    output:
        samples=f"{CALIB}/{{name}}/{{batch}}/samples.csv",
    wildcard_constraints:
        batch=r"iter\d+",
    params:
        gl=GL_PYTHON,
        python=PYTHON,
        propose=get_calibration_step_spec("samples", "seed", "gmm_components", "ess_target"),
        preflight=get_calibration_step_spec("fixed", "scenes"),
        previous=lambda wildcards, input: (f"--weights {input.weights} --state {input.state}"
                                           if "weights" in input.keys() else ""),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/{{batch}}/samples.log",
    benchmark:
        f"{RESULTS}/benchmarks/calibration/{{name}}/{{batch}}/samples.tsv"
    resources:
        **resources_for("calibration_step"),
    shell:
        "({params.gl} -m analysis.calibration_gl propose --spec {params.propose:q} --batch {wildcards.batch}"
        " {params.previous} --out {output.samples}.proposed"
        " && {params.python} -m analysis.calibration preflight --spec {params.preflight:q}"
        " --proposed {output.samples}.proposed --out {output.samples} && rm {output.samples}.proposed) > {log} 2>&1"


if not TABLES_ONLY:

    use rule uniaxial_compression_run as calibration_uniaxial_compression_run with:
        input:
            packing=get_calibration_packing("uniaxial_compression"),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{CALIB}/{{name}}/{{batch}}/runs/uniaxial_compression/{{sample}}.h5",
        wildcard_constraints:
            batch=r"iter\d+|truth|verify",
        params:
            run=lambda w: to_json(calibration.uniaxial_params(config, w.name, w.batch, w.sample)),
            yade=YADE,
        log:
            f"{RESULTS}/logs/calibration/{{name}}/{{batch}}/uniaxial_compression/{{sample}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/calibration/{{name}}/{{batch}}/uniaxial_compression/{{sample}}.tsv"


    use rule brazilian_run as calibration_brazilian_run with:
        input:
            packing=get_calibration_packing("brazilian"),
            scene="yade_scripts/brazilian.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{CALIB}/{{name}}/{{batch}}/runs/brazilian/{{sample}}.h5",
        wildcard_constraints:
            batch=r"iter\d+|truth|verify",
        params:
            run=lambda w: to_json(calibration.brazilian_params(config, w.name, w.batch, w.sample)),
            yade=YADE,
        log:
            f"{RESULTS}/logs/calibration/{{name}}/{{batch}}/brazilian/{{sample}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/calibration/{{name}}/{{batch}}/brazilian/{{sample}}.tsv"


rule calibration_collect:
    # The macro values of a batch's samples, from their records (analysis/uniaxial.py, analysis/brazilian.py).
    input:
        unpack(get_calibration_collect_inputs),
    output:
        outputs=f"{CALIB}/{{name}}/{{batch}}/outputs.csv",
    wildcard_constraints:
        batch=r"iter\d+|truth|verify",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        spec=get_calibration_step_spec("targets", "scenes", "fixed"),
        samples=lambda wildcards, input: f"--samples {input.samples}" if "samples" in input.keys() else "",
        records=calibration_input("records"),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/{{batch}}/collect.log",
    benchmark:
        f"{RESULTS}/benchmarks/calibration/{{name}}/{{batch}}/collect.tsv"
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.python} -m analysis.calibration collect --spec {params.spec:q} {params.samples}"
        " --records {params.records} --out {output.outputs} --provenance {params.provenance:q} > {log} 2>&1"


rule calibration_targets:
    # Target values and uncertainties (SI): the config's, or, for an identifiability check, the truth set's own run's.
    input:
        unpack(lambda wildcards: calibration.targets_inputs(config, wildcards.name)),
    output:
        targets=f"{CALIB}/{{name}}/targets.csv",
    params:
        python=PYTHON,
        spec=get_calibration_step_spec("targets", "truth"),
        truth=lambda wildcards, input: f"--truth {input.truth}" if "truth" in input.keys() else "",
    log:
        f"{RESULTS}/logs/calibration/{{name}}/targets.log",
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.python} -m analysis.calibration targets --spec {params.spec:q} {params.truth} --out {output.targets}"
        " > {log} 2>&1"


checkpoint calibration_update:
    # GrainLearning's inference on one iteration (IterativeBayesianFilter.run_inference) and its stop rule.
    input:
        unpack(lambda wildcards: calibration.update_inputs(config, wildcards.name, wildcards.batch)),
    output:
        weights=f"{CALIB}/{{name}}/{{batch}}/weights.csv",
        state=f"{CALIB}/{{name}}/{{batch}}/state.json",
    wildcard_constraints:
        batch=r"iter\d+",
    params:
        gl=GL_PYTHON,
        spec=get_calibration_step_spec("samples", "ess_target", "posterior_change_tol", "gmm_components"),
        previous=lambda wildcards, input: (f"--previous-state {input.previous_state}"
                                           if "previous_state" in input.keys() else ""),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/{{batch}}/update.log",
    benchmark:
        f"{RESULTS}/benchmarks/calibration/{{name}}/{{batch}}/update.tsv"
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.gl} -m analysis.calibration_gl update --spec {params.spec:q} --batch {wildcards.batch}"
        " --outputs {input.outputs} --targets {input.targets} {params.previous}"
        " --weights-out {output.weights} --state-out {output.state} > {log} 2>&1"


rule calibration_posterior:
    # Every iteration's samples (iterations.csv), the posterior (posterior.csv) and the figure of samples per iteration.
    input:
        unpack(get_calibration_posterior_inputs),
        code="analysis/calibration.py",
    output:
        iterations=f"{CALIB}/{{name}}/iterations.csv",
        posterior=f"{CALIB}/{{name}}/posterior.csv",
        figure=report(f"{RESULTS}/figures/calibration_{{name}}.png", caption="../report/figures/calibration.rst",
                      category="9 Calibration", subcategory="figures"),
    params:
        python=PYTHON,
        spec=get_calibration_step_spec("samples", "max_iterations", "truth_material", "ess_target", "seed",
                                   "gmm_components"),
        weights=calibration_input("weights"),
        states=calibration_input("states"),
        targets=calibration_input("targets"),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/posterior.log",
    benchmark:
        f"{RESULTS}/benchmarks/calibration/{{name}}/posterior.tsv"
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.python} -m analysis.calibration posterior --spec {params.spec:q} --targets {params.targets}"
        " --weights {params.weights} --states {params.states} --iterations-out {output.iterations}"
        " --posterior-out {output.posterior} --figure {output.figure} > {log} 2>&1"


checkpoint calibration_verify_samples:
    # The verification run's micro parameters: the posterior mean (and the fixed ones), through the same pre-flight.
    input:
        posterior=f"{CALIB}/{{name}}/posterior.csv",
    output:
        samples=f"{CALIB}/{{name}}/verify/samples.csv",
    params:
        python=PYTHON,
        spec=get_calibration_step_spec("fixed", "scenes"),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/verify/samples.log",
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.python} -m analysis.calibration verify-samples --spec {params.spec:q} --posterior {input.posterior}"
        " --out {output.samples} > {log} 2>&1"


rule calibration_table:
    # The verification run's macro values beside the targets, the posterior beside the truth (if known), relative errors.
    input:
        unpack(get_calibration_table_inputs),
        code=["analysis/calibration.py", "analysis/tables.py"],
    output:
        table=report(f"{RESULTS}/tables/calibration_{{name}}.csv", caption="../report/tables/calibration.rst",
                     category="9 Calibration", subcategory="tables"),
        table_md=f"{RESULTS}/tables/calibration_{{name}}.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        spec=get_calibration_step_spec("samples", "truth", "scenes"),
        targets=calibration_input("targets"),
        posterior=calibration_input("posterior"),
        iterations=calibration_input("iterations"),
        verify=calibration_input("verify"),
    log:
        f"{RESULTS}/logs/calibration/{{name}}/table.log",
    benchmark:
        f"{RESULTS}/benchmarks/calibration/{{name}}/table.tsv"
    resources:
        **resources_for("calibration_step"),
    shell:
        "{params.python} -m analysis.calibration table --spec {params.spec:q} --targets {params.targets}"
        " --posterior {params.posterior} --iterations {params.iterations} --verify {params.verify}"
        " --csv {output.table} --md {output.table_md} --provenance {params.provenance:q} > {log} 2>&1"
