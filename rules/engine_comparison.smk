# The study's own engine beside YADE: ESyS-Particle 2.3.5 runs of the compression, Brazilian,
# stretching and calving scenes on the same GenGeo packings (.geo) and parameters as the YADE runs, and on packings of
# other seeds (`<packing>@s<seed>`, ESyS's scatter between realizations), one table with the study's, ESyS's and
# YADE's numbers.
# `snakemake engine_comparison` (not in the default target; README gives its time).
# Cases, parameters and records: plan/engine_comparison.py; checks: plan/checks.py (engine_problems).


if not TABLES_ONLY:

    rule esys_uniaxial_compression_run:
        # One compression set in ESyS-Particle 2.3.5 on a GenGeo cylinder's .geo (esys_scripts/uniaxial_compression.py).
        input:
            packing=lambda wildcards: engine_comparison.packing_file(config, wildcards.packing),
            geo=lambda wildcards: engine_comparison.packing_file(config, wildcards.packing, "geo"),
            scene="esys_scripts/uniaxial_compression.py",
            shared=ESYS_SHARED,
        output:
            record=f"{RESULTS}/runs/esys/uniaxial_compression/{{packing}}/{{set_id}}.h5",
        params:
            run=get_esys_compression_params,
            **ESYS_LAUNCH_PARAMS,
        log:
            f"{RESULTS}/logs/esys/uniaxial_compression/{{packing}}/{{set_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/esys/uniaxial_compression/{{packing}}/{{set_id}}.tsv"
        wildcard_constraints:
            packing="[^/]+",
        # the master shares its first worker's core (esys_scripts/launch.py)
        threads: lambda wildcards: engine_comparison.esys(config)["workers"]
        resources:
            **resources_for("uniaxial_compression_run"),
        shell:
            ESYS_LAUNCH


    rule esys_brazilian_run:
        # One Brazilian disc in ESyS-Particle 2.3.5 on the GenGeo disc's .geo (esys_scripts/brazilian.py).
        input:
            packing=lambda wildcards: engine_comparison.packing_file(config, wildcards.packing),
            geo=lambda wildcards: engine_comparison.packing_file(config, wildcards.packing, "geo"),
            scene="esys_scripts/brazilian.py",
            shared=ESYS_SHARED,
        output:
            record=f"{RESULTS}/runs/esys/brazilian/{{packing}}.h5",
        params:
            run=get_esys_brazilian_params,
            **ESYS_LAUNCH_PARAMS,
        log:
            f"{RESULTS}/logs/esys/brazilian/{{packing}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/esys/brazilian/{{packing}}.tsv"
        wildcard_constraints:
            packing="[^/]+",
        threads: lambda wildcards: engine_comparison.esys(config)["workers"]
        resources:
            **resources_for("brazilian_run"),
        shell:
            ESYS_LAUNCH


    rule esys_stretching_run:
        # One stretching model at one clamp velocity in ESyS-Particle 2.3.5 on the GenGeo plate's .geo (seed_tag '':
        # the plate of the config; '@s<seed>': its twin of another seed).
        input:
            packing=lambda wildcards: engine_comparison.plate_file(config, wildcards.seed_tag),
            geo=lambda wildcards: engine_comparison.plate_file(config, wildcards.seed_tag, "geo"),
            scene="esys_scripts/stretching.py",
            shared=ESYS_SHARED,
        output:
            record=f"{RESULTS}/runs/esys/stretching/{{model}}_v{{vlabel}}{{seed_tag}}.h5",
        params:
            run=get_esys_stretching_params,
            **ESYS_LAUNCH_PARAMS,
        log:
            f"{RESULTS}/logs/esys/stretching/{{model}}_v{{vlabel}}{{seed_tag}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/esys/stretching/{{model}}_v{{vlabel}}{{seed_tag}}.tsv"
        wildcard_constraints:
            model="[A-Za-z0-9]+",
            vlabel="[0-9.]+",
            seed_tag="(@s[0-9]+)?",
        threads: lambda wildcards: engine_comparison.esys(config)["workers"]
        resources:
            **resources_for("stretching_run"),
        shell:
            ESYS_LAUNCH


    rule esys_calving_run:
        # One calving scenario in ESyS-Particle 2.3.5 (esys_scripts/calving.py): the YADE scene's GenGeo ice block (its
        # .geo) and settled water (rule calving_settle), the YADE run's parameters.
        input:
            packing=lambda wildcards: engine_comparison.calving_ice_file(config),
            geo=lambda wildcards: engine_comparison.calving_ice_file(config, "geo"),
            water=lambda wildcards: calving.water_settled(config),
            scene="esys_scripts/calving.py",
            shared=ESYS_SHARED,
        output:
            record=f"{RESULTS}/runs/esys/calving/{{scenario}}.h5",
        params:
            run=get_esys_calving_params,
            **ESYS_LAUNCH_PARAMS,
        log:
            f"{RESULTS}/logs/esys/calving/{{scenario}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/esys/calving/{{scenario}}.tsv"
        wildcard_constraints:
            scenario="h[0-9.]+_L[0-9.]+",
        threads: lambda wildcards: engine_comparison.esys(config)["workers"]
        resources:
            **resources_for("calving_run"),
        shell:
            ESYS_LAUNCH.replace(" --params", " --water {input.water} --params")  # the scene's second input


rule engine_comparison_table:
    # Per case and quantity the study's, ESyS's and YADE's numbers: compression macro E/micro E, macro nu, peak
    # stress, outcome, energy shares; Brazilian Pmax, d_c; stretching macro E, strength; calving event times, design
    # goals and receiver peaks.
    input:
        esys=engine_comparison.compression_records(config, "esys"),
        yade=engine_comparison.compression_records(config, "yade"),
        brazilian_esys=engine_comparison.brazilian_records(config, "esys"),
        brazilian_yade=engine_comparison.brazilian_records(config, "yade"),
        stretching_esys=engine_comparison.stretching_records(config, "esys"),
        stretching_yade=engine_comparison.stretching_records(config, "yade"),
        calving_esys=engine_comparison.calving_records(config, "esys"),
        calving_yade=engine_comparison.calving_records(config, "yade"),
        scatter=engine_comparison.scatter_files(config),
        study=reference_files(config, "table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv",
                                    "table6_uniaxial_potential_energy_shares.csv",
                                    "table7_uniaxial_kinetic_energy_shares.csv",
                                    "table10_stretching_k_to_young.csv", "table11_stretching_strength_MPa.csv",
                                    "table12_stretching_crack_types.csv"),
        code=["analysis/engine_comparison.py", "analysis/uniaxial.py", "analysis/uniaxial_tables.py",
              "analysis/brazilian.py", "analysis/stretching.py", "analysis/stretching_tables.py", "analysis/tables.py"],
    output:
        table=f"{RESULTS}/tables/engine_comparison.csv",
        table_md=f"{RESULTS}/tables/engine_comparison.md",
    params:
        provenance=TABLE_PROVENANCE,
        python=PYTHON,
        reference=lambda wildcards, input: os.path.dirname(input.study[0]),
        cases=lambda wildcards: json.dumps(engine_comparison.case_table(config)),
        young_fit=lambda wildcards: json.dumps(config["stretching"]["young_fit"]),
        scatter=lambda wildcards: json.dumps(engine_comparison.scatter_records(config)),
        opt=lambda wildcards, input: " ".join(
            f"--{key.replace('_', '-')} " + " ".join(getattr(input, key))
            for key in ("esys", "yade", "brazilian_esys", "brazilian_yade", "stretching_esys", "stretching_yade",
                        "calving_esys", "calving_yade")
            if len(getattr(input, key))),
    log:
        f"{RESULTS}/logs/engine_comparison_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/engine_comparison_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.engine_comparison {params.opt}"
        " --cases {params.cases:q} --young-fit {params.young_fit:q} --scatter {params.scatter:q}"
        " --reference {params.reference}"
        " --csv {output.table} --md {output.table_md} --provenance {params.provenance:q} > {log} 2>&1"


rule engine_comparison:
    # `snakemake engine_comparison`: the ESyS runs, the YADE runs they are compared with, and the table
    input:
        engine_comparison.outputs(config),
