# Numerical-stability sweep (docs/stability.md): short runs of the compression scene, one per
# (case, dt factor) of config `stability`, dt = factor x min(Eq. 21, YADE P-wave estimate) of the case's
# material and the packing's radius range; then results/tables/stability.csv (+ .md).
#   snakemake --profile profiles/default stability

# Runs and parameters: plan/stability.py.


if not TABLES_ONLY:

    use rule uniaxial_compression_run as stability_run with:
        # One short compression run of the sweep; a blow-up is stopped by the watchdog and recorded 'unstable'.
        input:
            packing=packing_file(config["stability"]["packing"]) if stability.runs(config) else [],
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/stability/{{run}}.h5",
        params:
            run=get_stability_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/stability/{{run}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/stability/{{run}}.tsv"
        wildcard_constraints:
            run=stability.run_pattern(config),
        threads: threads_for("stability_run")
        resources:
            **resources_for("stability_run"),


rule stability_table:
    # case, dt, bounds, ratios, energy imbalance, steps to detection against 1 % of the planned steps, verdict.
    input:
        records=stability.records(config),
        code=["analysis/stability_tables.py", "analysis/energy_balance.py"],
    output:
        table=report(f"{RESULTS}/tables/stability.csv", caption="../report/tables/stability.rst", category="7 Audits", subcategory="tables"),
        table_md=f"{RESULTS}/tables/stability.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        tolerance=stability.section(config).get("imbalance_tolerance", 0.01),
    log:
        f"{RESULTS}/logs/stability_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/stability_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.stability_tables --records {input.records} --tolerance {params.tolerance}"
        " --csv {output.table} --md {output.table_md} --provenance {params.provenance:q} > {log} 2>&1"


rule stability:
    # The sweep alone: `snakemake --profile profiles/default stability`.
    input:
        stability.outputs(config),
