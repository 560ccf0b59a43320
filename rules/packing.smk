# Packings, cached under results/packings/ by their spec (plan/packings.py, packing_id): the packer's name is part of it.


if not TABLES_ONLY:

    rule packing_gengeo:
        # GenGeo's insertion packer and bonds, as the study (Appendix B); its own .geo file is kept for ESyS-Particle.
        input:
            script="packing/gengeo_packing.py",  # a changed packer remakes the packings
            shared="packing/packing_io.py",
        output:
            packing=f"{RESULTS}/packings/{{packing_id}}.h5",
            geo=f"{RESULTS}/packings/{{packing_id}}.geo",
        wildcard_constraints:
            packing_id="gengeo_[^/]+",
        params:
            args=get_packer_args,
            gengeo=get_gengeo_args,
            python=GENGEO_PYTHON,  # Debian's python3-gengeo imports only in /usr/bin/python3
        log:
            f"{RESULTS}/logs/packings/{{packing_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/packings/{{packing_id}}.tsv"
        threads: 1
        resources:
            **resources_for("packing"),
        shell:
            "{params.python} {input.script} {params.args} {params.gengeo} --out {output.packing} --geo {output.geo}"
            " > {log} 2>&1"


    rule packing:
        # Grown inside the sample's own walls (packer: grown), so compressed faces are flat and fully loaded.
        input:
            script="packing/make_packing.py",
            shared="packing/packing_io.py",
        output:
            packing=f"{RESULTS}/packings/{{packing_id}}.h5",
        wildcard_constraints:
            packing_id="(cylinder|box|slab)_[^/]+",
        params:
            args=get_packer_args,
            yade=YADE,
        log:
            f"{RESULTS}/logs/packings/{{packing_id}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/packings/{{packing_id}}.tsv"
        threads: 1
        resources:
            **resources_for("packing"),
        shell:
            "{params.yade} -n -j{threads} -x {input.script} {params.args} --out {output.packing} > {log} 2>&1"


rule packings_table:
    # Every packing the scenes run on: packer, counts, bonds, solid fraction, radius quantiles, time, the study's count.
    input:
        packings=[packing_file(name) for name in packings.tabled(config)],
        code=["analysis/packings_table.py", "analysis/tables.py"],
    output:
        table=report(f"{RESULTS}/tables/packings.csv", caption="../report/tables/packings.rst", category="7 Audits", subcategory="tables"),
        table_md=f"{RESULTS}/tables/packings.md",
    params:
        provenance=NO_ENGINE_PROVENANCE,
        python=PYTHON,
        names=to_json(packings.table_names(config)),
    log:
        f"{RESULTS}/logs/packings_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/packings_table.tsv"
    resources:
        **resources_for("tables"),
    shell:
        "{params.python} -m analysis.packings_table --packings {input.packings} --names {params.names:q}"
        " --csv {output.table} --md {output.table_md} --provenance {params.provenance:q} > {log} 2>&1"
