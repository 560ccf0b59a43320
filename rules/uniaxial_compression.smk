# Uniaxial compression (study Section 4.2): runs and parameters in plan/uniaxial_compression.py.


if not TABLES_ONLY:

    rule uniaxial_compression_run:
        # One parameter set of the study's Tables 2 and 4 compressed to failure (or the strain cap).
        input:
            packing=scene_packing("uniaxial_compression"),
            scene="yade_scripts/uniaxial_compression.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/uniaxial_compression/{{set_id}}.h5",
        params:
            run=get_uniaxial_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/uniaxial_compression/{{set_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/uniaxial_compression/{{set_id}}.tsv"
        threads: threads_for("uniaxial_compression_run")
        resources:
            **resources_for("uniaxial_compression_run"),
        retries: retries_for("uniaxial_compression_run")  # a run that checkpoints resumes where the timed-out job stopped
        shell:
            "{params.yade} -n -j{threads} -x {input.scene} --packing {input.packing}"
            " --params {params.run:q} --out {output.record} > {log} 2>&1"


rule uniaxial_compression_tables:
    # Macro E and nu, energy shares and the Section 4.2.4 claims, each beside the study's numbers.
    input:
        records=uniaxial_compression.records(config),
        sets=config["uniaxial_compression"]["parameter_sets"] if enabled(config, "uniaxial_compression") else [],
        study=reference_files(config, "table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv",
                                    "table6_uniaxial_potential_energy_shares.csv",
                                    "table7_uniaxial_kinetic_energy_shares.csv"),
        code=["analysis/uniaxial_tables.py", "analysis/uniaxial.py", "analysis/tables.py", "analysis/claim_stats.py",
              "analysis/uncertainty.py", "analysis/claims/uniaxial.py", "analysis/claims/record.py", "analysis/claims/power.py"],
        scatter=get_seed_scatter,
        tiers=claims.tier_inputs(config, "uniaxial"),
    output:
        micro_macro=report(f"{RESULTS}/tables/uniaxial_micro_macro.csv", caption="../report/tables/uniaxial_micro_macro.rst", category="2 Uniaxial compression", subcategory="tables"),
        micro_macro_md=f"{RESULTS}/tables/uniaxial_micro_macro.md",
        energy=report(f"{RESULTS}/tables/uniaxial_energy_shares.csv", caption="../report/tables/uniaxial_energy_shares.rst", category="2 Uniaxial compression", subcategory="tables"),
        energy_md=f"{RESULTS}/tables/uniaxial_energy_shares.md",
        claims=report(f"{RESULTS}/tables/uniaxial_claims.csv", caption="../report/tables/uniaxial_claims.rst", category="2 Uniaxial compression", subcategory="tables"),
        claims_md=f"{RESULTS}/tables/uniaxial_claims.md",
        designs=f"{RESULTS}/tables/uniaxial_claims_designs.csv",
        stress_strain=report(uniaxial_compression.stress_strain_figures(config), caption="../report/uniaxial_compression.rst", category="2 Uniaxial compression", subcategory="figures"),  # one per density of the sets
        energy_figure=report(f"{RESULTS}/figures/uniaxial_energy_shares.png", caption="../report/figures/uniaxial_energy_shares.rst", category="2 Uniaxial compression", subcategory="figures"),
        young_figure=report(f"{RESULTS}/figures/uniaxial_micro_vs_macro_young.png", caption="../report/figures/uniaxial_micro_vs_macro_young.rst", category="2 Uniaxial compression", subcategory="figures"),
    params:
        provenance=TABLE_PROVENANCE,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        tables=lambda wildcards, output: os.path.dirname(output.micro_macro),
        figures=lambda wildcards, output: os.path.dirname(output.young_figure),
        python=PYTHON,
        scatter=scatter_arg,
        tiers=claims.tier_args(config, "uniaxial"),
    log:
        f"{RESULTS}/logs/uniaxial_compression_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/uniaxial_compression_tables.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.uniaxial_tables --records {input.records} --reference {params.reference}"
        " --tables {params.tables} --figures {params.figures} {params.scatter}"
        " {params.tiers} --provenance {params.provenance:q} > {log} 2>&1"
