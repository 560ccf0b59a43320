# Glacier calving (study Section 5): scenarios and parameters in plan/calving.py.


if not TABLES_ONLY:

    rule calving_settle:
        # The water settled under gravity in its tank before any ice is placed; cached like a packing.
        input:
            packing=scene_packing("calving", "water_packing"),
            scene="yade_scripts/calving_settle.py",
            shared=DEM_PACKAGE,
        output:
            settled=calving.water_settled(config) if enabled(config, "calving") else [],
        params:
            run=get_calving_settle_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/calving/settle.log",
        benchmark:
            f"{RESULTS}/benchmarks/calving/settle.tsv"
        threads: threads_for("calving_settle")
        resources:
            **resources_for("calving_settle"),
        shell:
            "{params.yade} -n -j{threads} -x {input.scene} --packing {input.packing}"
            " --params {params.run:q} --out {output.settled} > {log} 2>&1"


    rule calving_run:
        # One scenario (fall height x overhang): break-off, fall, impact, receivers in water and ice.
        input:
            ice=scene_packing("calving", "ice_packing"),
            water=calving.water_settled(config) if enabled(config, "calving") else [],
            scene=calving.SCRIPTS,
            shared=DEM_PACKAGE,
        output:
            record=f"{RESULTS}/runs/calving/{{scenario}}.h5",
        wildcard_constraints:
            scenario=r"h[0-9.]+_L[0-9.]+",
        params:
            run=get_calving_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/calving/{{scenario}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/calving/{{scenario}}.tsv"
        # the longest jobs of the study (4-6 minutes each): started first, so that the study does not end on one alone
        priority: 1
        threads: threads_for("calving_run")
        resources:
            **resources_for("calving_run"),
        shell:
            "{params.yade} -n -j{threads} -x {input.scene[0]} --ice {input.ice} --water {input.water}"
            " --params {params.run:q} --out {output.record} > {log} 2>&1"


rule calving_tables:
    # Receiver table beside the study's Tables 14 and 15, impact times, claims, seismograms and snapshots.
    input:
        records=calving.records(config),
        study=reference_files(config, "table14_calving_water_receivers.csv", "table15_calving_glacier_receivers.csv"),
        code=["analysis/calving.py", "analysis/calving_tables.py", "analysis/tables.py", "analysis/claim_stats.py",
              "analysis/uncertainty.py", "analysis/claims/calving.py", "analysis/claims/record.py", "analysis/claims/power.py"],
        scatter=get_seed_scatter,
        tiers=claims.tier_inputs(config, "calving"),
    output:
        receivers=report(f"{RESULTS}/tables/calving_receivers.csv", caption="../report/tables/calving_receivers.rst", category="5 Glacier calving", subcategory="tables"),
        receivers_md=f"{RESULTS}/tables/calving_receivers.md",
        impact=report(f"{RESULTS}/tables/calving_impact.csv", caption="../report/tables/calving_impact.rst", category="5 Glacier calving", subcategory="tables"),
        impact_md=f"{RESULTS}/tables/calving_impact.md",
        claims=report(f"{RESULTS}/tables/calving_claims.csv", caption="../report/tables/calving_claims.rst", category="5 Glacier calving", subcategory="tables"),
        claims_md=f"{RESULTS}/tables/calving_claims.md",
        designs=f"{RESULTS}/tables/calving_claims_designs.csv",
        # plan.calving.figures(config): the summary figures first (the params below read their folder), then per scenario
        figures=[report(f"{RESULTS}/figures/calving_{name}.png", caption=f"../report/figures/calving_{name}.rst",
                        category="5 Glacier calving", subcategory="figures") for name in calving.SUMMARY_FIGURES],
        seismograms=[report(f"{RESULTS}/figures/calving_seismograms_{scenario}.png",
                            caption="../report/figures/calving_seismograms.rst", category="5 Glacier calving",
                            subcategory="seismograms per scenario") for scenario in calving.scenarios(config)],
        snapshots=[report(f"{RESULTS}/figures/calving_snapshots_{scenario}.png",
                          caption="../report/figures/calving_snapshots.rst", category="5 Glacier calving",
                          subcategory="snapshots per scenario") for scenario in calving.scenarios(config)],
    params:
        provenance=TABLE_PROVENANCE,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        tables=lambda wildcards, output: os.path.dirname(output.claims),
        figures=lambda wildcards, output: os.path.dirname(output.figures[0]),
        python=PYTHON,
        scatter=scatter_arg,
        tiers=claims.tier_args(config, "calving"),
        ladder=ladder_arg,
        ladder_digest=ladder_digest,
        **(calving.analysis_params(config) if enabled(config, "calving") else {"main_event_fraction": 0, "onset_fraction": 0}),
    log:
        f"{RESULTS}/logs/calving_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/calving_tables.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.calving_tables --records {input.records} --reference {params.reference}"
        " --tables {params.tables} --figures {params.figures}"
        " --main-event-fraction {params.main_event_fraction} --onset-fraction {params.onset_fraction} {params.scatter} {params.ladder}"
        " {params.tiers} --provenance {params.provenance:q} > {log} 2>&1"
