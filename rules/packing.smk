rule packing:
    # Grown inside the sample's own walls, so compressed faces are flat and fully loaded.
    input:
        script="packing/make_packing.py",  # a changed packer remakes the packings
    output:
        packing=f"{RESULTS}/packings/{{packing_id}}.h5",
    wildcard_constraints:
        packing_id="[^/]+",
    params:
        spec=lambda wildcards: PACKINGS[wildcards.packing_id],
        dims=lambda wildcards: " ".join(str(d) for d in PACKINGS[wildcards.packing_id]["dims"]),
        radius_range=lambda wildcards: " ".join(str(r) for r in PACKINGS[wildcards.packing_id]["radius_range"]),
        yade=YADE,
    log:
        f"{RESULTS}/logs/packings/{{packing_id}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/packings/{{packing_id}}.tsv"
    threads: 1
    resources:
        **resources_for("packing"),
    shell:
        "{params.yade} -n -j{threads} -x {input.script} --shape {params.spec[shape]} --dims {params.dims}"
        " --radius-range {params.radius_range} --seed {params.spec[seed]} --out {output.packing} > {log} 2>&1"
