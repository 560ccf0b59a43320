"""Glacier calving (study Section 5, Appendix B, Tables 13-15): one run per scenario (fall height x overhang), on the
ice slab and the water settled once in its tank (rule calving_settle). A run's id is `h<height>_L<overhang>`.
"""
from plan.config import claims_tables, enabled, engine_model_params, figure, results, table
from plan.packings import packing_id

NAME = "calving"
PREFIX = "calving"
SCRIPT = "yade_scripts/calving.py"
SCRIPTS = ["yade_scripts/calving.py", "yade_scripts/calving_receivers.py", "yade_scripts/calving_scene.py"]
SETTLE_SCRIPT = "yade_scripts/calving_settle.py"
RUN_KEYS = (
    "geometry", "gravity", "ice", "water", "wall_young_Pa", "damping", "dt_fraction", "allow_dt_above_bound",
    "bond_detection_factor", "preload", "sample_rate_hz", "receivers", "detach_fraction", "after_impact_s",
    "detach_timeout_s", "max_time_s", "max_steps", "speed_cap_factor", "main_body_margin_m")
SUMMARY_FIGURES = ("surface_attenuation", "peaks_vs_volume_height", "onset_times", "impact_times")


def scenario_id(height, overhang):
    return f"h{height:g}_L{overhang:g}"


def scenarios(config, every=False):
    """Run id -> (height, overhang) in m."""
    if not (every or enabled(config, NAME)):
        return {}
    section = config[NAME]
    return {scenario_id(h, L): (h, L) for h in section["heights_m"] for L in section["overhangs_m"]}


def runs(config, every=False):
    return list(scenarios(config, every))


def packings(config):
    return [config[NAME]["ice_packing"], config[NAME]["water_packing"]]


def run_params(config, run_id):
    """Flat, SI parameters of one scenario."""
    section = config[NAME]
    height, overhang = scenarios(config, every=True)[run_id]
    params = {k: section[k] for k in RUN_KEYS}
    params.update({"scenario": run_id, "height_m": height, "overhang_m": overhang,
                   "seed": config["packings"][section["ice_packing"]]["seed"]})
    params.update(engine_model_params(config))
    return params


def ladder_params(config, run_id, radius_scale, rate):
    return run_params(config, run_id)  # loaded by gravity: no rate; the packings are scaled by their rules


def settle_params(config):
    """The water's settling under gravity in its tank, before any ice is placed."""
    section = config[NAME]
    params = dict(section["settle"])
    params.update({
        "tank": section["geometry"],
        "gravity": section["gravity"],
        "young_Pa": section["water"]["young_Pa"],
        "ks_over_kn": section["water"]["ks_over_kn"],
        "density": section["water"]["density"],
        "friction": section["water"]["friction"],
        "wall_young_Pa": section["wall_young_Pa"],
        "dt_fraction": section["dt_fraction"],
        "seed": config["packings"][section["water_packing"]]["seed"],
        "engine_model": config["engine_model"],   # the calving scene's contacts (docs/calving.md)
    })
    return params


def water_settled_file(config, water_spec, folder="packings"):
    """The settled water of a water packing (cached like a packing)."""
    return results(config, folder, f"calving_water_settled_{packing_id(config, water_spec)}.h5")


def water_settled(config):
    return water_settled_file(config, config["packings"][config[NAME]["water_packing"]])


def materials(config):
    section = config[NAME]
    return [("ice", section["ice"]["density"], section["ice"]["young_Pa"],
             *config["packings"][section["ice_packing"]]["radius_range"]),
            ("water", section["water"]["density"], section["water"]["young_Pa"],
             *config["packings"][section["water_packing"]]["radius_range"])]


def record(config, run_id):
    return results(config, "runs", NAME, f"{run_id}.h5")


def records(config):
    return [record(config, r) for r in runs(config)]


def figures(config):
    per_scenario = [figure(config, f"calving_{kind}_{s}") for s in scenarios(config) for kind in ("seismograms", "snapshots")]
    return [figure(config, f"calving_{name}") for name in SUMMARY_FIGURES] + per_scenario


def analysis_params(config):
    """The receivers' event and onset definitions (analysis/calving_tables.py)."""
    section = config[NAME]
    return {"main_event_fraction": section["analysis"]["main_event_fraction"],
            "onset_fraction": section["analysis"]["onset_fraction"]}


def outputs(config):
    tables = [table(config, f"calving_{name}", ext) for name in ("receivers", "impact") for ext in ("csv", "md")]
    tables += claims_tables(config, PREFIX)
    return tables + figures(config)
