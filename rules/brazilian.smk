# The Brazilian disc test (study Section 4.3): runs and parameters in plan/brazilian.py.


if not TABLES_ONLY:

    rule brazilian_run:
        # One disc of the Rmin set split between two plates (study Section 4.3, Table 8).
        input:
            packing=lambda wildcards: packing_file(wildcards.run_id),
            scene="yade_scripts/brazilian.py",
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/brazilian/{{run_id}}.h5",
        params:
            run=get_run_params("brazilian"),
            yade=YADE,
        log:
            f"{RESULTS}/logs/brazilian/{{run_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/brazilian/{{run_id}}.tsv"
        wildcard_constraints:
            run_id=run_pattern(brazilian.runs(config)),
        threads: threads_for("brazilian_run")
        resources:
            **resources_for("brazilian_run"),
        retries: retries_for("brazilian_run")  # a run that checkpoints resumes where the timed-out job stopped
        shell:
            "{params.yade} -n -j{threads} -x {input.scene} --packing {input.packing}"
            " --params {params.run:q} --out {output.record} > {log} 2>&1"


rule brazilian_tables:
    # Scaling table (Pmax, d_c, Epot(d_c), sigma_t, nucleation site per Rmin), claims and Figs. 17, 19-23.
    input:
        records=brazilian.records(config),
        code=["analysis/brazilian.py", "analysis/brazilian_tables.py", "analysis/tables.py", "analysis/claim_stats.py",
              "analysis/uncertainty.py", "analysis/claims/brazilian.py", "analysis/claims/record.py", "analysis/claims/power.py"],
        scatter=get_seed_scatter,
        tiers=claims.tier_inputs(config, "brazilian"),
    output:
        scaling=report(f"{RESULTS}/tables/brazilian_scaling.csv", caption="../report/tables/brazilian_scaling.rst", category="3 Brazilian test", subcategory="tables"),
        scaling_md=f"{RESULTS}/tables/brazilian_scaling.md",
        claims=report(f"{RESULTS}/tables/brazilian_claims.csv", caption="../report/tables/brazilian_claims.rst", category="3 Brazilian test", subcategory="tables"),
        claims_md=f"{RESULTS}/tables/brazilian_claims.md",
        designs=f"{RESULTS}/tables/brazilian_claims_designs.csv",
        load_figure=report(f"{RESULTS}/figures/brazilian_load_displacement.png", caption="../report/figures/brazilian_load_displacement.rst", category="3 Brazilian test", subcategory="figures"),
        bonds_figure=report(f"{RESULTS}/figures/brazilian_broken_bonds.png", caption="../report/figures/brazilian_broken_bonds.rst", category="3 Brazilian test", subcategory="figures"),
        energy_figure=report(f"{RESULTS}/figures/brazilian_energies.png", caption="../report/figures/brazilian_energies.rst", category="3 Brazilian test", subcategory="figures"),
        gamma_figure=report(f"{RESULTS}/figures/brazilian_gamma.png", caption="../report/figures/brazilian_gamma.rst", category="3 Brazilian test", subcategory="figures"),
        scaling_figure=report(f"{RESULTS}/figures/brazilian_scaling.png", caption="../report/figures/brazilian_scaling.rst", category="3 Brazilian test", subcategory="figures"),
        disc_figure=report(f"{RESULTS}/figures/brazilian_broken_disc.png", caption="../report/figures/brazilian_broken_disc.rst", category="3 Brazilian test", subcategory="figures"),
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        scatter=scatter_arg,
        tiers=claims.tier_args(config, "brazilian"),
        ladder=ladder_arg,
        ladder_digest=ladder_digest,
        tables=lambda wildcards, output: os.path.dirname(output.scaling),
        figures=lambda wildcards, output: os.path.dirname(output.load_figure),
    log:
        f"{RESULTS}/logs/brazilian_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/brazilian_tables.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.brazilian_tables --records {input.records}"
        " --tables {params.tables} --figures {params.figures} {params.scatter} {params.ladder}"
        " {params.tiers} --provenance {params.provenance:q} > {log} 2>&1"
