"""Uniaxial compression (study Section 4.2, Tables 1-7): one run per parameter set of Tables 2 and 4.

A run's id is its set_id (config/uniaxial_parameter_sets.csv, or the CSV named by `parameter_sets`).
"""
import functools
import os

import pandas as pd

from plan.config import ConfigError, claims_tables, enabled, engine_model_params, figure, in_root, results, table

NAME = "uniaxial_compression"
PREFIX = "uniaxial"            # of its tables: results/tables/uniaxial_*.csv
SCRIPT = "yade_scripts/uniaxial_compression.py"
# the scene's own settings every run of it takes (also the calibration's, the ladder's, the engine comparison's)
RUN_KEYS = (
    "friction", "damping", "dt_fraction", "allow_dt_above_bound", "velocity_over_c", "velocity_per_strength",
    "ramp_transits", "records_per_transit", "strain_cap", "stop_drop_fraction", "bond_detection_factor", "criterion",
    "eq17_every", "esys_every", "esys_beta1", "esys_beta2", "esys_truncated", "max_steps")
# Physical ranges of the per-row parameters of a parameter-set table.
PARAMETER_SET_RANGES = {
    "density_kg_m3": (0.0, None, "(0, inf)"),
    "micro_young": (0.0, None, "(0, inf)"),
    "micro_poisson": (-1.0, 0.5, "(-1, 0.5]"),
    "micro_cohesion": (0.0, None, "(0, inf)"),
    "tan_angle": (None, None, "[0, inf)"),
}
PARAMETER_SET_COLUMNS = ["set_id", "density_kg_m3", "micro_young", "micro_poisson", "micro_cohesion", "tan_angle"]
FIGURES = ("energy_shares", "micro_vs_macro_young")   # and one stress-strain figure per density: stress_strain_figures


@functools.lru_cache(maxsize=8)
def _read_sets(path, mtime):
    key = "uniaxial_compression.parameter_sets"
    table = pd.read_csv(path)
    missing = [c for c in PARAMETER_SET_COLUMNS if c not in table.columns]
    if missing:
        raise ConfigError(f"config key '{key}': {path} lacks the columns {missing}")
    if table.set_id.duplicated().any():
        raise ConfigError(f"config key '{key}': duplicate set_id {sorted(table.set_id[table.set_id.duplicated()])}")
    for column, (lo, hi, allowed) in PARAMETER_SET_RANGES.items():
        for set_id, value in zip(table.set_id, table[column]):
            low_ok = lo is None and value >= 0 or lo is not None and value > lo
            high_ok = hi is None or value <= hi
            if not (low_ok and high_ok):
                raise ConfigError(f"config key '{key}' ({path}, set {set_id}, column {column}): "
                                  f"{value} is outside the allowed range {allowed}")
    return table.set_index("set_id", drop=False)


def parameter_sets(config, selected=True):
    """The parameter-set table (checked row by row), indexed by set_id: the sets chosen by `sets`, or all of them."""
    section = config[NAME]
    path = in_root(section["parameter_sets"])
    if not os.path.exists(path):
        raise ConfigError(f"config key 'uniaxial_compression.parameter_sets': file {path} does not exist")
    table = _read_sets(path, os.path.getmtime(path))
    sets = section["sets"]
    if not selected or sets == "all":
        return table
    unknown = [s for s in sets if s not in table.index]
    if unknown:
        raise ConfigError(f"config key 'uniaxial_compression.sets': {unknown} are not set_id values of {path}")
    return table.loc[sets]


def densities(config):
    """The densities (kg/m3) of the chosen sets, ascending: one stress-strain figure each."""
    chosen = runs(config)
    return sorted({float(d) for d in parameter_sets(config).loc[chosen].density_kg_m3}) if chosen else []


def stress_strain_figures(config):
    """uniaxial_stress_strain_<density>.png per density of the chosen sets, as analysis/uniaxial_tables.py names
    them (the density formatted with '{:g}': 940, 2260, 1500.5)."""
    return [figure(config, f"uniaxial_stress_strain_{d:g}") for d in densities(config)]


def runs(config, every=False):
    """Run ids: the chosen sets (none when the scene is not in `scenes`, unless `every`)."""
    return list(parameter_sets(config).index) if every or enabled(config, NAME) else []


def packings(config):
    return [config[NAME]["packing"]]


def set_material(config, set_id):
    """SI micro parameters of one parameter set (any set of the table, chosen or not)."""
    row = parameter_sets(config, selected=False).loc[set_id]
    units = config[NAME]["units"]
    return {"density": float(row.density_kg_m3), "young_Pa": float(row.micro_young) * units["young_to_Pa"],
            "poisson": float(row.micro_poisson), "cohesion_Pa": float(row.micro_cohesion) * units["cohesion_to_Pa"],
            "tan_angle": float(row.tan_angle)}


def run_params(config, run_id, material=None, packing=None):
    """Flat, SI parameters of one run: the scene's settings, the set's material (or any `material`: a dict of density,
    young_Pa, poisson, cohesion_Pa, tan_angle and whatever else it overrides), the seed of the packing (default the
    scene's). Every compression run of the workflow and of the tools in analysis/cost/ is built here."""
    section = config[NAME]
    params = {k: section[k] for k in RUN_KEYS}
    params.update(material if material is not None else set_material(config, run_id))
    params.update({"set_id": run_id, "seed": config["packings"][packing or section["packing"]]["seed"]})
    params.update(engine_model_params(config))
    return params


def ladder_params(config, run_id, radius_scale, rate):
    """A run of the error-against-run-time ladder: the packing is scaled by its rule; the loading rate here."""
    params = run_params(config, run_id)
    params["velocity_over_c"] *= rate
    params["velocity_per_strength"] *= rate
    return params


def materials(config):
    """(label, density, young, rmin, rmax) of every run's material: the time-step pre-flight."""
    rmin, rmax = config["packings"][config[NAME]["packing"]]["radius_range"]
    out = []
    for set_id in parameter_sets(config).index:
        m = set_material(config, set_id)
        out.append((f"set {set_id}", m["density"], m["young_Pa"], rmin, rmax))
    return out


def record(config, run_id):
    return results(config, "runs", NAME, f"{run_id}.h5")


def records(config):
    return [record(config, run_id) for run_id in runs(config)]


def outputs(config):
    tables = [table(config, f"uniaxial_{name}", ext) for name in ("micro_macro", "energy_shares") for ext in ("csv", "md")]
    tables += claims_tables(config, PREFIX)
    return tables + stress_strain_figures(config) + [figure(config, f"uniaxial_{name}") for name in FIGURES]
