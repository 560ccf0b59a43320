# The ice cohesion from the study's three design goals (docs/calving_cohesion.md): calving scenarios
# at each cohesion of `calving_cohesion`, by the calving run rule itself, stopped `after_impact_s` after the impact; the
# table says which cohesions meet all three goals in every scenario and which one calving.ice.cohesion_Pa takes.
# `snakemake calving_cohesion` (not in the default target). Runs and parameters: plan/calving_cohesion.py.


if not TABLES_ONLY:

    use rule calving_run as calving_cohesion_run with:
        output:
            record=f"{RESULTS}/runs/calving_cohesion/{{scenario}}_C{{cohesion}}.h5",
        params:
            run=get_calving_cohesion_params,
            yade=YADE,
        log:
            f"{RESULTS}/logs/calving_cohesion/{{scenario}}_C{{cohesion}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/calving_cohesion/{{scenario}}_C{{cohesion}}.tsv"
        wildcard_constraints:
            scenario=r"h[0-9.]+_L[0-9.]+",
            cohesion=r"[0-9.]+(e[+-][0-9]+)?",


rule calving_cohesion_table:
    # One row per (scenario, cohesion): the three goals, then the choice: the cohesions meeting all three in every
    # scenario, and the one with most room on both sides (the centre of the admissible interval).
    input:
        records=calving_cohesion.records(config),
        code=["analysis/calving_cohesion.py", "analysis/calving_tables.py", "analysis/claims/calving.py",
              "analysis/records.py", "analysis/tables.py"],
    output:
        table=f"{RESULTS}/tables/calving_cohesion.csv",
        table_md=f"{RESULTS}/tables/calving_cohesion.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
    log:
        f"{RESULTS}/logs/calving_cohesion_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/calving_cohesion_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.calving_cohesion --records {input.records} --out {output.table}"
        " --md {output.table_md} --provenance {params.provenance:q} > {log} 2>&1"


rule calving_cohesion:
    # `snakemake calving_cohesion`: the runs and the table (not in the default target)
    input:
        calving_cohesion_targets,
