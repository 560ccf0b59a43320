"""The Brazilian disc test (study Section 4.3, Table 8): one run per disc packing of `brazilian.packings`, the set
of Rmin at fixed Rmax. A run's id is its packing's name.
"""
from plan.config import claims_tables, enabled, engine_model_params, figure, results, table

NAME = "brazilian"
PREFIX = "brazilian"
SCRIPT = "yade_scripts/brazilian.py"
RUN_KEYS = (
    "poisson", "tan_angle", "friction", "density", "damping", "plate_young_factor", "dt_fraction",
    "allow_dt_above_bound", "velocity_over_c", "ramp_transits", "records_per_transit", "displacement_cap",
    "stop_drop_fraction", "bond_detection_factor", "criterion", "eq17_every", "esys_every",
    "esys_beta1", "esys_beta2", "esys_truncated", "max_steps", "study_rmax")
FIGURES = ("load_displacement", "broken_bonds", "energies", "gamma", "scaling", "broken_disc")


def runs(config, every=False):
    return list(config[NAME]["packings"]) if every or enabled(config, NAME) else []


def packings(config):
    return list(config[NAME]["packings"])


def run_params(config, run_id):
    """Flat, SI parameters of one disc."""
    section = config[NAME]
    units = section["units"]
    params = {k: section[k] for k in RUN_KEYS}
    params.update({
        "run_id": run_id,
        "young_Pa": section["young"] * units["young_to_Pa"],
        "cohesion_Pa": section["cohesion"] * units["cohesion_to_Pa"],
        "radius_range": config["packings"][run_id]["radius_range"],
        "seed": config["packings"][run_id]["seed"],
    })
    params.update(engine_model_params(config))
    return params


def ladder_params(config, run_id, radius_scale, rate):
    params = run_params(config, run_id)
    params["radius_range"] = [r * radius_scale for r in params["radius_range"]]
    params["velocity_over_c"] *= rate
    return params


def materials(config):
    section = config[NAME]
    young = section["young"] * section["units"]["young_to_Pa"]
    return [(f"disc {name}", section["density"], young, *config["packings"][name]["radius_range"])
            for name in section["packings"]]


def record(config, run_id, folder="runs/brazilian"):
    return results(config, folder, f"{run_id}.h5")


def records(config):
    return [record(config, run_id) for run_id in runs(config)]


def outputs(config):
    tables = [table(config, "brazilian_scaling", ext) for ext in ("csv", "md")]
    tables += claims_tables(config, PREFIX)
    return tables + [figure(config, f"brazilian_{name}") for name in FIGURES]
