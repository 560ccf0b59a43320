"""Uniaxial stretching (study Section 4.4, Tables 9-12): every model of Table 10 (normalK in the study's units) at the
calibration velocity and at each stretching velocity. A run's id is `<model>_v<velocity in mm/s>`, e.g. `G_v5`.
"""
from plan.config import ConfigError, claims_tables, enabled, engine_model_params, figure, results, table

NAME = "stretching"
PREFIX = "stretching"
SCRIPT = "yade_scripts/stretching.py"
RUN_KEYS = ("break_distance", "friction", "viscosity", "drag_bins", "bond_detection_factor", "clamp_gap",
            "dt_fraction", "allow_dt_above_bound", "max_strain_per_step", "ramp_time_s", "record_strain",
            "tail_fraction", "zero_stress_fraction", "zero_stress_strain", "calibration_drop_fraction",
            "strain_cap", "max_steps")
FIGURES = ("k_to_young", "stress_strain", "kinetic_energy", "potential_energy", "bonds",
           "broken_bonds", "max_energies", "snapshots")


def models(config):
    """Models to run, name -> normalK in the study's units, in Table 10 order."""
    section = config[NAME]
    chosen = section["run_models"]
    return {m: k for m, k in section["models"].items() if chosen == "all" or m in chosen}


def velocity_label(velocity):
    """Run-id label of a clamp velocity (m/s): the velocity in mm/s, e.g. 5e-3 -> '5'."""
    return f"{1e3 * velocity:g}"


def velocities(config):
    section = config[NAME]
    return [section["calibration_velocity"]] + [v for v in section["velocities"] if v != section["calibration_velocity"]]


def run_id(model, velocity):
    return f"{model}_v{velocity_label(velocity)}"


def model_and_velocity(config, run_id_):
    """(model, velocity in m/s) of a run id; a model or velocity this config does not run is an error."""
    model, _, label = run_id_.rpartition("_v")
    by_label = {velocity_label(v): v for v in velocities(config)}
    if model not in models(config) or label not in by_label:
        raise ConfigError(f"stretching run {run_id_!r}: not one of the runs of config keys 'stretching.run_models' "
                          f"and 'stretching.velocities': {runs(config, every=True)}")
    return model, by_label[label]


def runs(config, every=False):
    if not (every or enabled(config, NAME)):
        return []
    return [run_id(m, v) for m in models(config) for v in velocities(config)]


def packings(config):
    return [config[NAME]["packing"]]


def run_params(config, run_id_, rotations=False):
    """Flat, SI parameters of one run of the config (what yade_scripts/stretching.py reads)."""
    return params_for(config, *model_and_velocity(config, run_id_), rotations=rotations)


def params_for(config, model, velocity, rotations=False):
    """Flat, SI parameters of a pull of any model of `stretching.models` at any clamp velocity (m/s)."""
    section = config[NAME]
    normal_k = section["models"][model]
    to_pa = section["units"]["modulus_to_Pa"]
    params = {k: section[k] for k in RUN_KEYS}
    params.update({
        "model": model,
        "normalK": normal_k,
        "normalK_Pa": normal_k * to_pa,
        "shearK_Pa": section["shearK"] * to_pa,
        "density": section["density_kg_m3"],
        "velocity": velocity,
        "calibration": velocity == section["calibration_velocity"],
        "rotations": bool(rotations),
        "seed": config["packings"][section["packing"]]["seed"],
    })
    params.update(engine_model_params(config))
    return params


def ladder_params(config, run_id_, radius_scale, rate):
    params = run_params(config, run_id_)
    params["velocity"] *= rate
    return params


def materials(config):
    section = config[NAME]
    rmin, rmax = config["packings"][section["packing"]]["radius_range"]
    return [(f"model {m} (normalK as E)", section["density_kg_m3"], k * section["units"]["modulus_to_Pa"], rmin, rmax)
            for m, k in models(config).items()]


def record(config, run_id_, folder="runs/stretching"):
    return results(config, folder, f"{run_id_}.h5")


def records(config):
    return [record(config, r) for r in runs(config)]


def analysis_params(config):
    """What the tables need besides the records: fit range, classifier thresholds, units."""
    section = config[NAME]
    return {"young_fit": section["young_fit"], "classifier": section["classifier"],
            "calibration_velocity": section["calibration_velocity"], "density": section["density_kg_m3"],
            "modulus_to_Pa": section["units"]["modulus_to_Pa"]}


def outputs(config):
    tables = [table(config, f"stretching_{name}", ext)
              for name in ("k_to_young", "strength", "crack_types") for ext in ("csv", "md")]
    tables += claims_tables(config, PREFIX)
    return tables + [figure(config, f"stretching_{name}") for name in FIGURES]
