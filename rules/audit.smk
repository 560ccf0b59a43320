# Audits: the study's own settings against its stability bound (free: part of `all`), and
# what leaving out what a scene does not need saves (`snakemake leave_out_savings`: short YADE runs).
# Outputs and inputs: plan/audit.py.


rule study_settings_audit:
    # Every scene and parameter set of the study: dt as printed (Tables 1, 8, 9, 13) against Eq. 21 in SI.
    input:
        study=reference_files(config, "study_settings.yaml", "table2_uniaxial_micro_macro_940.csv",
                                    "table4_uniaxial_micro_macro_2260.csv",
                                    "table7_uniaxial_kinetic_energy_shares.csv", "table10_stretching_k_to_young.csv"),
        code=["analysis/study_settings_audit.py", "yade_scripts/bounds.py"],  # the bounds the runs use
    output:
        table=report(f"{RESULTS}/tables/study_settings_audit.csv", caption="../report/tables/study_settings_audit.rst", category="7 Audits", subcategory="tables"),
        md=f"{RESULTS}/tables/study_settings_audit.md",
    params:
        provenance=NO_ENGINE_PROVENANCE,
        python=PYTHON,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        tables=lambda wildcards, output: os.path.dirname(output.table),
        readings=to_json(audit.readings(config)),  # a changed unit reading reruns it
    log:
        f"{RESULTS}/logs/study_settings_audit.log",
    benchmark:
        f"{RESULTS}/benchmarks/study_settings_audit.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.study_settings_audit --reference {params.reference}"
        " --tables {params.tables} --readings {params.readings:q} --provenance {params.provenance:q} > {log} 2>&1"


rule leave_out_savings:
    # Wall time with and without each left-out item (short capped runs, min of 2), and the steps saved by
    # stopping at failure (from the records present under results_dir/runs, else the committed tables).
    input:
        **audit.leave_out_inputs(config),
        code=["analysis/cost/leave_out_savings.py", "yade_scripts/uniaxial_compression.py", "yade_scripts/brazilian.py",
              "yade_scripts/stretching.py", "yade_scripts/calving.py", *DEM_PACKAGE],
    output:
        table=f"{RESULTS}/tables/leave_out_savings.csv",
        md=f"{RESULTS}/tables/leave_out_savings.md",
        steps=f"{RESULTS}/tables/leave_out_steps.csv",
        steps_md=f"{RESULTS}/tables/leave_out_steps.md",
    params:
        python=PYTHON,
        tables=lambda wildcards, output: os.path.dirname(output.table),
        runs=f"{RESULTS}/runs",
        brazilian_run=config["brazilian"]["packings"][0],
        config=to_json(config),  # the merged config (--configfile, --config)
    log:
        f"{RESULTS}/logs/leave_out_savings.log",
    benchmark:
        f"{RESULTS}/benchmarks/leave_out_savings.tsv"
    threads: 1
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.cost.leave_out_savings --config-json {params.config:q} --tables {params.tables}"
        " --runs {params.runs} --compression-packing {input.compression} --brazilian-packing {input.brazilian}"
        " --brazilian-run-id {params.brazilian_run} --stretching-packing {input.stretching}"
        " --calving-ice {input.ice} --calving-water {input.water} --steps 3000 --repeat 3 > {log} 2>&1"


rule claims_before_after:
    # Every claim's verdict through the kept stages (the grown packings; GenGeo's with YADE's own conventions, kept in
    # tables/grown_packer/ and tables/yade_model/; the R^2- and count-based tests before the seed scatter in
    # tables/esys_model/; the planar calving scene in tables/planar_calving/) beside today's (docs/history.md tells
    # each stage): a verdict that moves is a finding.
    input:
        before=lambda wildcards: audit.claims_inputs(config)[0],
        after=lambda wildcards: audit.claims_inputs(config)[1],
        code="analysis/claims_change.py",
    output:
        table=report(f"{RESULTS}/tables/claims_before_after.csv", caption="../report/tables/claims_before_after.rst", category="7 Audits", subcategory="tables"),
        md=f"{RESULTS}/tables/claims_before_after.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        stages=lambda wildcards: " ".join(f"--stage '{label}={folder}'" for label, folder in audit.claims_stages(config)),
        after=lambda wildcards, input: os.path.dirname(input.after[0]),
        label=lambda wildcards: audit.MODEL_LABELS[config["engine_model"]],
    log:
        f"{RESULTS}/logs/claims_before_after.log",
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.claims_change {params.stages} --after {params.after} --after-label {params.label:q}"
        " --tables {params.after} --provenance {params.provenance:q} > {log} 2>&1"
