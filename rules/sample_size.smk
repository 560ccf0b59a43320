# The headline at the study's resolution: macro E / micro E of one elastic compression set on GenGeo
# cylinders of Rmax/Rmin 10 and growing radius / Rmax, in YADE (the compression run rule) and ESyS-Particle (the engine
# comparison's ESyS rule), extrapolated to the study's 16.7; and GenGeo's count density against its settings.
# `snakemake sample_size` (not in the default target; docs/sample_size.md). Runs and parameters: plan/sample_size.py.


if not TABLES_ONLY:

    use rule uniaxial_compression_run as sample_size_run with:
        input:
            packing=get_sample_size_packing(),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/sample_size/yade/{{packing_id}}/{{set_id}}.h5",
        params:
            run=get_sample_size_params("yade"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/sample_size/yade/{{packing_id}}/{{set_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/sample_size/yade/{{packing_id}}/{{set_id}}.tsv"
        wildcard_constraints:
            packing_id="gengeo_[^/]+",


    use rule esys_uniaxial_compression_run as sample_size_esys_run with:
        input:
            packing=get_sample_size_packing(),
            geo=get_sample_size_packing("geo"),
            scene="esys_scripts/uniaxial_compression.py",
            shared=ESYS_SHARED,
        output:
            record=f"{RESULTS}/runs/sample_size/esys/{{packing_id}}/{{set_id}}.h5",
        params:
            run=get_sample_size_params("esys"),
            **ESYS_LAUNCH_PARAMS,
        log:
            f"{RESULTS}/logs/sample_size/esys/{{packing_id}}/{{set_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/sample_size/esys/{{packing_id}}/{{set_id}}.tsv"
        wildcard_constraints:
            packing_id="gengeo_[^/]+",


    rule gengeo_count_density:
        # GenGeo's particle count per volume against insert_fails and its boundary seeding, scaled to the study's
        # cylinder (packing/gengeo_count_density.py; counts only, no packing file).
        input:
            script="packing/gengeo_count_density.py",
            packer="packing/gengeo_packing.py",
        output:
            table=f"{RESULTS}/tables/gengeo_count_density.csv",
            table_md=f"{RESULTS}/tables/gengeo_count_density.md",
        params:
            provenance=NO_ENGINE_PROVENANCE,
            python=GENGEO_PYTHON,
            args=lambda wildcards: sample_size.count_args(config),
        log:
            f"{RESULTS}/logs/gengeo_count_density.log",
        benchmark:
            f"{RESULTS}/benchmarks/gengeo_count_density.tsv"
        threads: 1
        resources:
            **resources_for("packing"),
        shell:
            "{params.python} {input.script} {params.args} --csv {output.table} --md {output.table_md}"
            " --provenance {params.provenance:q} > {log} 2>&1"


rule sample_size_table:
    # macro E / micro E against radius / Rmax (both strains, both stress readings, both engines), the extrapolation
    # to the study's 16.7 and the verdict; the cost of each run from its benchmark.
    input:
        yade=sample_size.records(config, "yade"),
        esys=sample_size.records(config, "esys"),
        benchmarks=sample_size.benchmarks(config, "yade") + sample_size.benchmarks(config, "esys"),  # as the records
        study=reference_files(config, "table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv"),
        code=["analysis/sample_size.py", "analysis/uniaxial.py", "analysis/claim_stats.py", "analysis/tables.py"],
    output:
        table=f"{RESULTS}/tables/uniaxial_sample_size.csv",
        table_md=f"{RESULTS}/tables/uniaxial_sample_size.md",
        fit=f"{RESULTS}/tables/uniaxial_sample_size_fit.csv",
        fit_md=f"{RESULTS}/tables/uniaxial_sample_size_fit.md",
        figure=f"{RESULTS}/figures/uniaxial_sample_size.png",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        settings=lambda wildcards: to_json(sample_size.analysis_params(config)),
    log:
        f"{RESULTS}/logs/sample_size_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/sample_size_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.sample_size --records {input.yade} {input.esys} --benchmarks {input.benchmarks}"
        " --reference {params.reference} --settings {params.settings:q}"
        " --csv {output.table} --md {output.table_md} --figure {output.figure}"
        " --provenance {params.provenance:q} > {log} 2>&1"


rule sample_size:
    # `snakemake sample_size`: the runs, the table and figure, and the GenGeo count table (not in the default target)
    input:
        sample_size.outputs(config),
