# Config validation, parameter sets, packing specs and every input function of the workflow.
import json
import math
import os
import sys

import pandas as pd

sys.path.insert(0, workflow.basedir)
from analysis.config_check import validate_config, load_parameter_sets  # noqa: E402

validate_config(config, os.path.join(workflow.basedir, "config", "schema.yaml"), workflow.basedir)

RESULTS = config["results_dir"]
YADE = config["yade"]["executable"]
PYTHON = sys.executable  # the venv that runs Snakemake also runs the analysis


def resources_for(rule_name):
    """Per-rule resources from the config (`resources.<rule>`), falling back to `resources.default`."""
    merged = dict(config["resources"]["default"])
    merged.update(config["resources"].get(rule_name, {}))
    return merged


# ------------------------------------------------------------------------------------------------
# Packings: one file per (shape, dims, radius range, seed), shared by every run on that geometry.


def packing_id(spec):
    dims = "x".join(f"{d:g}" for d in spec["dims"])
    rmin, rmax = spec["radius_range"]
    return f"{spec['shape']}_{dims}_r{rmin:g}-{rmax:g}_s{spec['seed']}"


PACKINGS = {packing_id(spec): spec for spec in config["packings"].values()}


def packing_file(name):
    """Path of the packing named `name` in config['packings']."""
    return f"{RESULTS}/packings/{packing_id(config['packings'][name])}.h5"


# ------------------------------------------------------------------------------------------------
# Uniaxial compression


def scene_enabled(scene):
    return scene in config["scenes"]


UNIAXIAL_SETS = (
    load_parameter_sets(config["uniaxial_compression"], workflow.basedir)
    if scene_enabled("uniaxial_compression")
    else pd.DataFrame()
)


def uniaxial_run_params(wildcards):
    """Flat, SI run parameters of one compression parameter set (passed to YADE as JSON)."""
    scene = config["uniaxial_compression"]
    row = UNIAXIAL_SETS.loc[wildcards.set_id]
    units = scene["units"]
    params = {k: scene[k] for k in (
        "friction", "damping", "dt_fraction", "allow_dt_above_bound", "velocity_over_c", "ramp_transits",
        "record_every", "strain_cap", "stop_drop_fraction", "bond_detection_factor", "criterion",
        "eq17_every", "max_steps")}
    params.update({
        "set_id": wildcards.set_id,
        "density": float(row.density_kg_m3),
        "young_Pa": float(row.micro_young) * units["young_to_Pa"],
        "poisson": float(row.micro_poisson),
        "cohesion_Pa": float(row.micro_cohesion) * units["cohesion_to_Pa"],
        "tan_angle": float(row.tan_angle),
        "seed": config["packings"][scene["packing"]]["seed"],
    })
    return json.dumps(params, sort_keys=True)


def uniaxial_records():
    return expand(f"{RESULTS}/runs/uniaxial_compression/{{set_id}}.h5", set_id=UNIAXIAL_SETS.index)


def uniaxial_outputs():
    tables = [f"{RESULTS}/tables/uniaxial_{name}.{ext}"
              for name in ("micro_macro", "energy_shares") for ext in ("csv", "md")]
    tables.append(f"{RESULTS}/tables/uniaxial_claims.csv")
    figures = [f"{RESULTS}/figures/uniaxial_{name}.png"
               for name in ("stress_strain_940", "stress_strain_2260", "energy_shares", "micro_vs_macro_young")]
    return tables + figures


# ------------------------------------------------------------------------------------------------


def study_outputs():
    outputs = []
    if scene_enabled("uniaxial_compression"):
        outputs += uniaxial_outputs()
    return outputs
