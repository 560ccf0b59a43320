# The seed scatter behind every verdict: cases of the default study rerun on GenGeo packings of other
# seeds, each by its scene's own run rule; cases, seeds and parameters in plan/uncertainty.py. The claims tables
# read the scatter table (analysis/uncertainty.py).


if not TABLES_ONLY:

    use rule uniaxial_compression_run as uncertainty_uniaxial_compression with:
        input:
            packing=get_uncertainty_packing("uniaxial_compression"),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/uncertainty/uniaxial_compression/{{case}}_s{{seed}}.h5",
        params:
            run=get_uncertainty_params("uniaxial_compression"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/uncertainty/uniaxial_compression/{{case}}_s{{seed}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/uncertainty/uniaxial_compression/{{case}}_s{{seed}}.tsv"
        wildcard_constraints:
            case="[^/]+",
            seed="[0-9]+",


    use rule brazilian_run as uncertainty_brazilian with:
        input:
            packing=get_uncertainty_packing("brazilian"),
            scene="yade_scripts/brazilian.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/uncertainty/brazilian/{{case}}_s{{seed}}.h5",
        params:
            run=get_uncertainty_params("brazilian"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/uncertainty/brazilian/{{case}}_s{{seed}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/uncertainty/brazilian/{{case}}_s{{seed}}.tsv"
        wildcard_constraints:
            case="[^/]+",
            seed="[0-9]+",


    use rule stretching_run as uncertainty_stretching with:
        input:
            packing=get_uncertainty_packing("stretching"),
            scene="yade_scripts/stretching.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/uncertainty/stretching/{{case}}_s{{seed}}.h5",
        params:
            run=get_uncertainty_params("stretching"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/uncertainty/stretching/{{case}}_s{{seed}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/uncertainty/stretching/{{case}}_s{{seed}}.tsv"
        wildcard_constraints:
            case="[^/]+",
            seed="[0-9]+",


    use rule calving_run as uncertainty_calving with:
        input:
            ice=get_uncertainty_packing("calving"),
            water=calving.water_settled(config) if enabled(config, "calving") else [],
            scene=calving.SCRIPTS,
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/uncertainty/calving/{{case}}_s{{seed}}.h5",
        params:
            run=get_uncertainty_params("calving"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/uncertainty/calving/{{case}}_s{{seed}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/uncertainty/calving/{{case}}_s{{seed}}.tsv"
        wildcard_constraints:
            case=r"h[0-9.]+_L[0-9.]+",
            seed="[0-9]+",


rule seed_scatter:
    # Every quantity the claims rest on, per case: its values over the seeds, mean, sd and sd / |mean|.
    input:
        records=uncertainty.records(config),
        code=["analysis/uncertainty.py", "analysis/uniaxial.py", "analysis/brazilian.py", "analysis/stretching.py",
              "analysis/calving.py"],
    output:
        table=report(f"{RESULTS}/tables/seed_scatter.csv", caption="../report/tables/seed_scatter.rst", category="6 Seed scatter and power", subcategory="tables"),
        table_md=f"{RESULTS}/tables/seed_scatter.md",
    params:
        provenance=TABLE_PROVENANCE,
        runs=to_json(uncertainty.runs(config)),
        calving=to_json(calving.analysis_params(config) if enabled(config, "calving") else {}),
        python=PYTHON,
    log:
        f"{RESULTS}/logs/seed_scatter.log",
    benchmark:
        f"{RESULTS}/benchmarks/seed_scatter.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.uncertainty --runs {params.runs:q} --calving {params.calving:q}"
        " --table {output.table} --provenance {params.provenance:q} > {log} 2>&1"


rule uncertainty:
    # `snakemake uncertainty`: the seed-scatter table alone (the default target builds it for the claims too).
    input:
        uncertainty.outputs(config),
