# Error against run time: every ladder rung is its scene's own run rule with a scaled packing,
# another dt fraction or loading rate (rungs and their parameters in plan/ladder.py).


if not TABLES_ONLY:

    use rule uniaxial_compression_run as ladder_uniaxial_compression with:
        input:
            packing=get_ladder_packing("uniaxial_compression"),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/ladder/uniaxial_compression/{{rung}}.h5",
        params:
            run=get_ladder_params("uniaxial_compression"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/ladder/uniaxial_compression/{{rung}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ladder/uniaxial_compression/{{rung}}.tsv"


    use rule brazilian_run as ladder_brazilian with:
        input:
            packing=get_ladder_packing("brazilian"),
            scene="yade_scripts/brazilian.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/ladder/brazilian/{{rung}}.h5",
        params:
            run=get_ladder_params("brazilian"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/ladder/brazilian/{{rung}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ladder/brazilian/{{rung}}.tsv"
        wildcard_constraints:
            rung="[^/]+",


    use rule stretching_run as ladder_stretching with:
        input:
            packing=get_ladder_packing("stretching"),
            scene="yade_scripts/stretching.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/ladder/stretching/{{rung}}.h5",
        params:
            run=get_ladder_params("stretching"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/ladder/stretching/{{rung}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ladder/stretching/{{rung}}.tsv"
        wildcard_constraints:
            rung="[^/]+",


    use rule calving_settle as ladder_calving_settle with:
        input:
            packing=f"{RESULTS}/packings/{{water_id}}.h5",
            scene="yade_scripts/calving_settle.py",
            shared=DEM_PACKAGE,
        output:
            settled=f"{RESULTS}/packings/ladder/calving_water_settled_{{water_id}}.h5",
        log:
            f"{RESULTS}/logs/ladder/calving/settle_{{water_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ladder/calving/settle_{{water_id}}.tsv"


    use rule calving_run as ladder_calving with:
        input:
            ice=get_ladder_packing("calving", 0),
            water=get_ladder_water,
            scene=calving.SCRIPTS,
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/ladder/calving/{{rung}}.h5",
        params:
            run=get_ladder_params("calving"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/ladder/calving/{{rung}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ladder/calving/{{rung}}.tsv"
        wildcard_constraints:
            rung="r[^/]+",


rule error_vs_runtime:
    # Key outputs of every rung against the finest rung, wall time and memory from the benchmark files.
    input:
        checked=ladder_checked,  # the ladder's config, checked only when it is requested
        records=[ladder.records(config, scene) for scene in ladder.scenes(config)],
        code="analysis/error_vs_runtime.py",
    output:
        table=report(f"{RESULTS}/tables/error_vs_runtime.csv", caption="../report/tables/error_vs_runtime.rst", category="8 Error against run time", subcategory="tables"),
        table_md=f"{RESULTS}/tables/error_vs_runtime.md",
        cheapest=report(f"{RESULTS}/tables/error_vs_runtime_cheapest.csv", caption="../report/tables/error_vs_runtime_cheapest.rst", category="8 Error against run time", subcategory="tables"),
        cheapest_md=f"{RESULTS}/tables/error_vs_runtime_cheapest.md",
        figures=[report(f"{RESULTS}/figures/error_vs_runtime_{scene}.png", caption="../report/figures/error_vs_runtime.rst",
                        category="8 Error against run time", subcategory="figures") for scene in ladder.scenes(config)],
    params:
        provenance=TABLE_PROVENANCE,
        ladder=to_json(ladder.analysis_params(config)),
        benchmarks=f"{RESULTS}/benchmarks/ladder",
        tables=lambda wildcards, output: os.path.dirname(output.table),
        figures=lambda wildcards, output: os.path.dirname(output.figures[0]),
        python=PYTHON,
    log:
        f"{RESULTS}/logs/error_vs_runtime.log",
    benchmark:
        f"{RESULTS}/benchmarks/error_vs_runtime.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.error_vs_runtime --records {input.records} --ladder {params.ladder:q}"
        " --benchmarks {params.benchmarks} --tables {params.tables} --figures {params.figures}"
        " --provenance {params.provenance:q} > {log} 2>&1"


rule ladder:
    # `snakemake ladder`: the error-against-run-time table and figures (not part of the default target).
    input:
        ladder.outputs(config),
