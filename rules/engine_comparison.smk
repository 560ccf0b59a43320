# The study's own engine beside YADE (issue 12): ESyS-Particle 2.3.5 runs of the compression scene on the same
# GenGeo packings (.geo) and parameters as the YADE runs, one table with the study's, ESyS's and YADE's numbers.
# `snakemake engine_comparison` (not in the default target; README gives its time).
# Parameters, inputs and checks: rules/common.smk (section 'Engine comparison').


rule esys_uniaxial_compression_run:
    # One compression set in ESyS-Particle 2.3.5 on a GenGeo cylinder's .geo (esys_scripts/uniaxial_compression.py).
    input:
        packing=lambda wildcards: packing_file(wildcards.packing),
        geo=lambda wildcards: os.path.splitext(packing_file(wildcards.packing))[0] + ".geo",
        scene="esys_scripts/uniaxial_compression.py",
        shared=ESYS_SHARED,
    output:
        record=f"{RESULTS}/runs/esys/uniaxial_compression/{{packing}}/{{set_id}}.h5",
    params:
        run=esys_run_params,
        esys=ESYS,
        np=lambda wildcards: ENGINE["esys"]["workers"] + 1,
        timeout=lambda wildcards: ENGINE["esys"]["timeout_minutes"],
    log:
        f"{RESULTS}/logs/esys/uniaxial_compression/{{packing}}/{{set_id}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/esys/uniaxial_compression/{{packing}}/{{set_id}}.tsv"
    wildcard_constraints:
        packing="[^/]+",
    # the master steps the workers from Python and polls MPI: one core each
    threads: lambda wildcards: ENGINE["esys"]["workers"] + 1
    resources:
        **resources_for("uniaxial_compression_run"),
    shell:
        "timeout --kill-after=30 {params.timeout}m mpirun --allow-run-as-root --oversubscribe -np {params.np} {params.esys}"
        " {input.scene} --packing {input.packing} --params {params.run:q} --out {output.record} > {log} 2>&1"


rule engine_comparison_table:
    # The study's, ESyS's and YADE's macro E/micro E, macro nu, peak stress and outcome per case.
    input:
        esys=engine_esys_records(),
        yade=engine_yade_records(),
        study=study_reference_files("table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv",
                                    "table6_uniaxial_potential_energy_shares.csv",
                                    "table7_uniaxial_kinetic_energy_shares.csv"),
        code=["analysis/engine_comparison.py", "analysis/uniaxial.py", "analysis/tables.py"],
    output:
        table=f"{RESULTS}/tables/engine_comparison.csv",
        table_md=f"{RESULTS}/tables/engine_comparison.md",
    params:
        python=PYTHON,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        cases=lambda wildcards: json.dumps([[p, radius_ratio_of(p), s] for p, s in engine_cases()]),
    log:
        f"{RESULTS}/logs/engine_comparison_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/engine_comparison_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.engine_comparison --esys {input.esys} --yade {input.yade}"
        " --cases {params.cases:q} --reference {params.reference} --csv {output.table} --md {output.table_md}"
        " > {log} 2>&1"


rule engine_comparison:
    # `snakemake engine_comparison`: the ESyS runs, the YADE runs they are compared with, and the table
    input:
        engine_outputs(),
