"""The radius-ratio question (rules/radius_ratio.smk, `snakemake radius_ratio`): compression parameter sets on GenGeo
cylinders of several Rmax/Rmin. A run is (packing, set_id).
"""
from plan import uniaxial_compression
from plan.config import figure, results, table


def section(config):
    return config.get("radius_ratio") or {}


def ratio_of(config, name):
    rmin, rmax = config["packings"][name]["radius_range"]
    return rmax / rmin


def run_params(config, packing, set_id):
    """The compression set's own run parameters, on the packing of one radius ratio."""
    params = uniaxial_compression.run_params(config, set_id, packing=packing)
    params.update({"packing": packing, "radius_ratio": ratio_of(config, packing)})
    return params


def record(config, packing, set_id):
    return results(config, "runs", "radius_ratio", packing, f"{set_id}.h5")


def records(config):
    s = section(config)
    return [record(config, p, set_id) for p in s.get("packings", []) for set_id in s.get("sets", [])]


def outputs(config):
    if not section(config).get("packings"):
        return []
    return ([table(config, f"uniaxial_radius_ratio{part}", ext) for part in ("", "_runs") for ext in ("csv", "md")]
            + [figure(config, "uniaxial_radius_ratio")])
