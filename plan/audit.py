"""Audits (rules/audit.smk): the study's own time steps against its bound, what leaving out what a scene does not need
saves, and every claim's verdict on the grown packings beside its verdict on GenGeo's.
"""
import os

from plan import brazilian, calving, stretching, uniaxial_compression
from plan.config import results, table
from plan.packings import packing_file
from plan.scenes import SCENES


# Earlier studies whose claims tables are kept as they were committed (results/tables/<folder>/), oldest first: the
# last run on our grown packings, the last on GenGeo's with YADE's own conventions (engine_model yade), and
# the last on the study's model with the R^2- and count-based tests and no uncertainty, the last
# with the planar calving scene and one-particle receivers (docs/history.md tells each stage).
CLAIMS_STAGES = (("grown packer", "grown_packer"), ("YADE model", "yade_model"), ("ESyS model", "esys_model"),
                 ("planar calving", "planar_calving"))
MODEL_LABELS = {"esys": "now", "yade": "YADE model now"}


def claims_stages(config):
    """[(label, folder)] of the kept stages that hold at least one claims table."""
    return [(label, results(config, "tables", folder)) for label, folder in CLAIMS_STAGES
            if any(before for before, _ in claims_pairs(config, folder))]


def claims_pairs(config, folder="grown_packer"):
    """(the kept stage's claims table, today's) of every enabled scene with a claims table that stage also made."""
    pairs = []
    for scene, module in SCENES.items():
        if scene not in config["scenes"]:
            continue
        for path in module.outputs(config):
            before = results(config, "tables", folder, os.path.basename(path))
            if path.endswith("_claims.csv") and os.path.exists(before):
                pairs.append((before, path))
    return pairs


def claims_inputs(config):
    """Every kept stage's claims tables and today's (the inputs of rule claims_before_after)."""
    kept = [before for _, folder in CLAIMS_STAGES for before, _ in claims_pairs(config, folder)]
    now = sorted({after for _, folder in CLAIMS_STAGES for _, after in claims_pairs(config, folder)})
    return kept, now


def outputs(config):
    out = [table(config, "study_settings_audit", ext) for ext in ("csv", "md")]
    if claims_stages(config):  # the verdicts through the kept stages and now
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
    """The unit readings this project uses for the study's numbers (config keys), as a flat dict: the audit of the
    study's own time steps reads them (a changed reading reruns it)."""
    return {
        "compression_young_to_Pa": config["uniaxial_compression"]["units"]["young_to_Pa"],
        "brazilian_young_to_Pa": config["brazilian"]["units"]["young_to_Pa"],
        "brazilian_density": config["brazilian"]["density"],
        "stretching_modulus_to_Pa": config["stretching"]["units"]["modulus_to_Pa"],
        "stretching_density": config["stretching"]["density_kg_m3"],
        "calving_project_ice_young_Pa": config["calving"]["ice"]["young_Pa"],
    }
