"""Audits (rules/audit.smk): the study's own time steps against its bound, what leaving out what a scene does not need
saves, and every claim's verdict on the grown packings beside its verdict on GenGeo's.
"""
import os

from plan import brazilian, calving, stretching, uniaxial_compression
from plan.config import results, table
from plan.packings import packing_file
from plan.scenes import SCENES


def claims_pairs(config):
    """(the grown packer's claims table, today's) of every enabled scene with a claims table that the last run on the
    grown packings also made (kept in tables/grown_packer/)."""
    pairs = []
    for scene, module in SCENES.items():
        if scene not in config["scenes"]:
            continue
        for path in module.outputs(config):
            before = results(config, "tables", "grown_packer", os.path.basename(path))
            if path.endswith("_claims.csv") and os.path.exists(before):
                pairs.append((before, path))
    return pairs


def outputs(config):
    out = [table(config, "study_settings_audit", ext) for ext in ("csv", "md")]
    if claims_pairs(config):  # the verdicts before (grown packer) and after (GenGeo)
        out += [table(config, "claims_before_after", ext) for ext in ("csv", "md")]
    return out


def leave_out_inputs(config):
    """The packings of the leave-out measurement: each scene's first run's."""
    return {"compression": packing_file(config, config[uniaxial_compression.NAME]["packing"]),
            "brazilian": packing_file(config, config[brazilian.NAME]["packings"][0]),
            "stretching": packing_file(config, config[stretching.NAME]["packing"]),
            "ice": packing_file(config, config[calving.NAME]["ice_packing"]),
            "water": calving.water_settled(config)}


def readings(config):
    """The unit readings this project uses for the study's numbers (a changed reading reruns the audit)."""
    from analysis.study_settings_audit import readings_from_config

    return readings_from_config(config)
