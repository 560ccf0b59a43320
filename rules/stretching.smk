# Uniaxial stretching (study Section 4.4): runs and parameters in plan/stretching.py.


if not TABLES_ONLY:

    rule stretching_run:
        # One model of Table 10 pulled at one clamp velocity until the plate splits (docs/stretching.md).
        input:
            packing=scene_packing("stretching"),
            scene="yade_scripts/stretching.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/stretching/{{model}}_v{{vlabel}}.h5",
        wildcard_constraints:
            model="[A-Za-z0-9]+",
            vlabel="[0-9.]+",
        params:
            run=get_stretching_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/stretching/{{model}}_v{{vlabel}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/stretching/{{model}}_v{{vlabel}}.tsv"
        threads: threads_for("stretching_run")
        resources:
            **resources_for("stretching_run"),
        shell:
            "{params.yade} -n -j{threads} -x {input.scene} --packing {input.packing}"
            " --params {params.run:q} --out {output.record} > {log} 2>&1"


rule stretching_tables:
    # Tables 10-12 analogs and the Section 4.4.3 claims beside the study's numbers, and Figs. 32-46 analogs.
    input:
        records=stretching.records(config),
        study=reference_files(config, "table10_stretching_k_to_young.csv", "table11_stretching_strength_MPa.csv",
                                    "table12_stretching_crack_types.csv"),
        code=["analysis/stretching.py", "analysis/stretching_tables.py", "analysis/tables.py", "analysis/claim_stats.py",
              "analysis/uncertainty.py", "analysis/claims/stretching.py", "analysis/claims/record.py", "analysis/claims/power.py"],
        scatter=get_seed_scatter,
        tiers=claims.tier_inputs(config, "stretching"),
    output:
        # plan.stretching.outputs(config); the params below read the tables folder from the first, the figures folder
        # from the last
        tables=[report(f"{RESULTS}/tables/stretching_{name}.csv", caption=f"../report/tables/stretching_{name}.rst",
                       category="4 Uniaxial stretching", subcategory="tables")
                for name in ("k_to_young", "strength", "crack_types", "claims")],
        tables_md=[f"{RESULTS}/tables/stretching_{name}.md" for name in ("k_to_young", "strength", "crack_types", "claims")],
        designs=f"{RESULTS}/tables/stretching_claims_designs.csv",
        figures=[report(f"{RESULTS}/figures/stretching_{name}.png", caption=f"../report/figures/stretching_{name}.rst",
                        category="4 Uniaxial stretching", subcategory="figures") for name in stretching.FIGURES],
    params:
        provenance=TABLE_PROVENANCE,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        tables=lambda wildcards, output: os.path.dirname(output[0]),
        figures=lambda wildcards, output: os.path.dirname(output[-1]),
        analysis=to_json(stretching.analysis_params(config)),
        python=PYTHON,
        scatter=scatter_arg,
        tiers=claims.tier_args(config, "stretching"),
    log:
        f"{RESULTS}/logs/stretching_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/stretching_tables.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.stretching_tables --records {input.records} --reference {params.reference}"
        " --tables {params.tables} --figures {params.figures} --analysis {params.analysis:q} {params.scatter}"
        " {params.tiers} --provenance {params.provenance:q} > {log} 2>&1"
