"""The four scenes, once, in the study's order. Every scene module offers the same interface:

    NAME, PREFIX (of its tables), SCRIPT (the YADE scene), RUN_KEYS (its section's keys every run takes),
    runs(config)                   run ids the default target builds (none when the scene is not in `scenes`)
    run_params(config, run_id)     flat SI parameters of one run (the scene script's --params)
    ladder_params(config, run_id, radius_scale, rate)   a rung of the error-against-run-time ladder
    packings(config)               the packings its section names
    materials(config)              (label, density, E, rmin, rmax) of its runs: the time-step pre-flight
    record(config, run_id), records(config), outputs(config)
"""
from plan import brazilian, calving, stretching, uniaxial_compression

SCENES = {module.NAME: module for module in (uniaxial_compression, brazilian, stretching, calving)}


def study_outputs(config):
    """The packings table and every enabled scene's tables and figures (`snakemake study`)."""
    from plan import packings

    outputs = packings.table_outputs(config)
    for scene, module in SCENES.items():
        if scene in config["scenes"]:
            outputs += module.outputs(config)
    return outputs
