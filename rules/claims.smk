# The claims across scenes: every verdict in one summary, and what would decide the undecided ones (plan/claims.py,
# analysis/claims/). Each scene's own claims table is written by its tables rule.


rule claims_summary:
    # One row per claim of every scene with its verdict (and a further tier's, config claims.tiers), counted per scene.
    input:
        claims=claims.scene_tables(config),
        code=["analysis/claims/summary.py", "analysis/claims/record.py"],
    output:
        table=report(f"{RESULTS}/tables/claims_summary.csv", caption="../report/tables/claims_summary.rst", category="1 Claims summary", subcategory="tables"),
        md=f"{RESULTS}/tables/claims_summary.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
    log:
        f"{RESULTS}/logs/claims_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/claims_summary.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.claims.summary --claims {input.claims} --table {output.table}"
        " --provenance {params.provenance:q} > {log} 2>&1"


rule claims_power:
    # For every undecided claim the smallest design (seeds per case, points over the study's range) that decides it in
    # 90 % of draws from the measured scatter, priced by the cost model at the default scale and at the study's.
    input:
        designs=claims.designs(config),
        scatter=get_seed_scatter,
        study_scale=claims.study_scale_configs(config),
        code=["analysis/claims/power.py", "analysis/claims/cost.py", *sorted(glob.glob("analysis/cost/*.py")),
              *sorted(glob.glob("analysis/cost/*.csv"))],
    output:
        table=report(f"{RESULTS}/tables/claims_power.csv", caption="../report/tables/claims_power.rst", category="6 Seed scatter and power", subcategory="tables"),
        md=f"{RESULTS}/tables/claims_power.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        scatter=lambda wildcards, input: f"--scatter {input.scatter}" if input.scatter else "",
        config=" ".join(["config/config.yaml", *(os.path.relpath(str(f), workflow.basedir) for f in workflow.overwrite_configfiles)]),  # the run's own (--config aside)
        study_scale=lambda wildcards, input: " ".join(["config/config.yaml", *input.study_scale]),
    log:
        f"{RESULTS}/logs/claims_power.log",
    benchmark:
        f"{RESULTS}/benchmarks/claims_power.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.claims.power --designs {input.designs} {params.scatter}"
        " --config {params.config} --study-config {params.study_scale} --table {output.table}"
        " --provenance {params.provenance:q} > {log} 2>&1"
