# The radius-ratio question: macro/micro E and macro nu of compression parameter sets on GenGeo
# cylinders of Rmax/Rmin 3, 5 and 10 (the study's 0.3-3.0 mm). Each run is the compression run rule on
# another packing; parameters and outputs in plan/radius_ratio.py.


if not TABLES_ONLY:

    use rule uniaxial_compression_run as radius_ratio_run with:
        input:
            packing=lambda wildcards: packing_file(wildcards.packing),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/radius_ratio/{{packing}}/{{set_id}}.h5",
        params:
            run=get_radius_ratio_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/radius_ratio/{{packing}}/{{set_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/radius_ratio/{{packing}}/{{set_id}}.tsv"
        wildcard_constraints:
            packing="[^/]+",


rule radius_ratio_tables:
    input:
        records=radius_ratio.records(config),
        study=reference_files(config, "table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv"),
        code=["analysis/radius_ratio.py", "analysis/uniaxial.py", "analysis/tables.py"],
    output:
        summary=f"{RESULTS}/tables/uniaxial_radius_ratio.csv",
        summary_md=f"{RESULTS}/tables/uniaxial_radius_ratio.md",
        runs=f"{RESULTS}/tables/uniaxial_radius_ratio_runs.csv",
        runs_md=f"{RESULTS}/tables/uniaxial_radius_ratio_runs.md",
        figure=f"{RESULTS}/figures/uniaxial_radius_ratio.png",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        tables=lambda wildcards, output: os.path.dirname(output.summary),
        figures=lambda wildcards, output: os.path.dirname(output.figure),
    log:
        f"{RESULTS}/logs/radius_ratio_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/radius_ratio_tables.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.radius_ratio --records {input.records} --reference {params.reference}"
        " --tables {params.tables} --figures {params.figures} --provenance {params.provenance:q} > {log} 2>&1"


rule radius_ratio:
    # `snakemake radius_ratio`: the runs and the table (not in the default target; docs/uniaxial_compression.md gives its time)
    input:
        radius_ratio.outputs(config),
