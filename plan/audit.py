"""Audits (rules/audit.smk): the study's own time steps against its bound, what leaving out what a scene does not need
saves, and every claim's verdict on the grown packings beside its verdict on GenGeo's.
"""
import os

from plan import brazilian, calving, stretching, uniaxial_compression
from plan.config import results, table
from plan.packings import packing_file
from plan.scenes import SCENES


def claims_prefixes(config):
    """Scenes with a claims table (results/tables/<prefix>_claims.csv) in this config."""
    return [module.PREFIX for scene, module in SCENES.items() if scene in config["scenes"]]


def grown_packer_claims(config):
    return [results(config, "tables", "grown_packer", f"{p}_claims.csv") for p in claims_prefixes(config)]


def claims(config):
    return [table(config, f"{p}_claims", "csv") for p in claims_prefixes(config)]


def outputs(config):
    out = [table(config, "study_settings_audit", ext) for ext in ("csv", "md")]
    # the verdicts before (grown packer) and after (GenGeo); only where the grown packer's tables exist
    before = grown_packer_claims(config)
    if before and all(os.path.exists(p) for p in before):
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
