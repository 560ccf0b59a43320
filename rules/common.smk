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
# Checkpoint interval for the YADE scripts (dem.parse_args reads it); an environment variable rather than
# a param, so that changing it never makes Snakemake rerun a finished run (docs/cluster.md).
os.environ.update(DEM_CHECKPOINT_MINUTES=str(config["yade"].get("checkpoint_minutes", 0)))
PYTHON = sys.executable  # the venv that runs Snakemake also runs the analysis


def resources_for(rule_name):
    """Per-rule resources from the config (`resources.<rule>`), falling back to `resources.default`."""
    merged = dict(config["resources"]["default"])
    merged.update(config["resources"].get(rule_name, {}))
    return merged


def study_reference_files(*names):
    """The study's own tables (CSV under reference_dir) that a table rule compares with."""
    return [os.path.join(config["reference_dir"], name) for name in names]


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
        "friction", "damping", "dt_fraction", "allow_dt_above_bound", "velocity_over_c", "velocity_per_strength",
        "ramp_transits", "records_per_transit", "strain_cap", "stop_drop_fraction", "bond_detection_factor", "criterion",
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
# Brazilian test: one run per disc packing in brazilian.packings (the Rmin set at fixed Rmax).

BRAZILIAN_RUNS = list(config["brazilian"]["packings"]) if scene_enabled("brazilian") else []


def brazilian_run_params(wildcards):
    """Flat, SI run parameters of one Brazilian disc (passed to YADE as JSON)."""
    scene = config["brazilian"]
    units = scene["units"]
    params = {k: scene[k] for k in (
        "poisson", "tan_angle", "friction", "density", "damping", "plate_young_factor", "dt_fraction",
        "allow_dt_above_bound", "velocity_over_c", "ramp_transits", "records_per_transit", "displacement_cap",
        "stop_drop_fraction", "bond_detection_factor", "criterion", "eq17_every", "max_steps", "study_rmax")}
    params.update({
        "run_id": wildcards.run_id,
        "young_Pa": scene["young"] * units["young_to_Pa"],
        "cohesion_Pa": scene["cohesion"] * units["cohesion_to_Pa"],
        "radius_range": config["packings"][wildcards.run_id]["radius_range"],
        "seed": config["packings"][wildcards.run_id]["seed"],
    })
    return json.dumps(params, sort_keys=True)


def brazilian_packing(wildcards):
    return packing_file(wildcards.run_id)


def brazilian_records():
    return expand(f"{RESULTS}/runs/brazilian/{{run_id}}.h5", run_id=BRAZILIAN_RUNS)


def brazilian_outputs():
    tables = [f"{RESULTS}/tables/brazilian_scaling.{ext}" for ext in ("csv", "md")]
    tables.append(f"{RESULTS}/tables/brazilian_claims.csv")
    figures = [f"{RESULTS}/figures/brazilian_{name}.png" for name in (
        "load_displacement", "broken_bonds", "energies", "gamma", "scaling", "broken_disc")]
    return tables + figures


# ------------------------------------------------------------------------------------------------


# ------------------------------------------------------------------------------------------------
# Glacier calving


def calving_scenario_id(height, overhang):
    return f"h{height:g}_L{overhang:g}"


CALVING_SCENARIOS = (
    {calving_scenario_id(h, L): (h, L) for h in config["calving"]["heights_m"] for L in config["calving"]["overhangs_m"]}
    if scene_enabled("calving")
    else {}
)
if scene_enabled("calving"):
    _ice = config["packings"][config["calving"]["ice_packing"]]
    _geo = config["calving"]["geometry"]
    _need = _geo["right_wall_x"] - _geo["ledge_edge_x"] + max(config["calving"]["overhangs_m"])
    if _ice["shape"] != "slab" or config["packings"][config["calving"]["water_packing"]]["shape"] != "slab":
        raise ValueError("config keys 'calving.ice_packing' and 'calving.water_packing' must name slab packings")
    if _ice["dims"][0] < _need:
        raise ValueError(f"config key 'packings.{config['calving']['ice_packing']}.dims': the ice slab is "
                         f"{_ice['dims'][0]} m long; main body + longest overhang need {_need} m")


def calving_water_settled():
    """The settled water of the tank (rule calving_settle), cached per water packing."""
    spec = config["packings"][config["calving"]["water_packing"]]
    return f"{RESULTS}/packings/calving_water_settled_{packing_id(spec)}.h5"


def calving_settle_params(wildcards=None):
    scene = config["calving"]
    params = dict(scene["settle"])
    params.update({
        "tank": scene["geometry"],
        "gravity": scene["gravity"],
        "young_Pa": scene["water"]["young_Pa"],
        "ks_over_kn": scene["water"]["ks_over_kn"],
        "density": scene["water"]["density"],
        "friction": scene["water"]["friction"],
        "wall_young_Pa": scene["wall_young_Pa"],
        "dt_fraction": scene["dt_fraction"],
        "seed": config["packings"][scene["water_packing"]]["seed"],
    })
    return json.dumps(params, sort_keys=True)


def calving_run_params(wildcards):
    """Flat, SI run parameters of one calving scenario (passed to YADE as JSON)."""
    scene = config["calving"]
    height, overhang = CALVING_SCENARIOS[wildcards.scenario]
    params = {k: scene[k] for k in (
        "geometry", "gravity", "ice", "water", "wall_young_Pa", "damping", "dt_fraction", "allow_dt_above_bound",
        "bond_detection_factor", "preload", "sample_rate_hz", "receivers", "detach_fraction", "after_impact_s",
        "detach_timeout_s", "max_time_s", "max_steps", "speed_cap_factor", "main_body_margin_m")}
    params.update({
        "scenario": wildcards.scenario,
        "height_m": height,
        "overhang_m": overhang,
        "seed": config["packings"][scene["ice_packing"]]["seed"],
    })
    return json.dumps(params, sort_keys=True)


def calving_records():
    return expand(f"{RESULTS}/runs/calving/{{scenario}}.h5", scenario=list(CALVING_SCENARIOS))


def calving_figures():
    per_scenario = [f"{RESULTS}/figures/calving_{kind}_{s}.png"
                    for s in CALVING_SCENARIOS for kind in ("seismograms", "snapshots")]
    summary = [f"{RESULTS}/figures/calving_{name}.png"
               for name in ("surface_attenuation", "peaks_vs_volume_height", "onset_times", "impact_times")]
    return summary + per_scenario


def calving_outputs():
    tables = [f"{RESULTS}/tables/calving_{name}.{ext}" for name in ("receivers", "impact") for ext in ("csv", "md")]
    tables.append(f"{RESULTS}/tables/calving_claims.csv")
    return tables + calving_figures()


# ------------------------------------------------------------------------------------------------
# Uniaxial stretching: every model of Table 10 (stretching.models, normalK in the study's units) at the
# calibration velocity and at each stretching velocity; one record per (model, velocity).

STRETCHING_FIGURES = ("k_to_young", "stress_strain", "kinetic_energy", "potential_energy", "bonds",
                      "broken_bonds", "max_energies", "snapshots")


def stretching_models():
    """Models to run, name -> normalK in the study's units, in Table 10 order."""
    scene = config["stretching"]
    chosen = scene["run_models"]
    return {m: k for m, k in scene["models"].items() if chosen == "all" or m in chosen}


def stretching_velocity_label(velocity):
    """Run-name label of a clamp velocity (m/s): the velocity in mm/s, e.g. 5e-3 -> '5'."""
    return f"{1e3 * velocity:g}"


def stretching_velocities():
    scene = config["stretching"]
    return [scene["calibration_velocity"]] + [v for v in scene["velocities"] if v != scene["calibration_velocity"]]


def stretching_run_params(wildcards):
    """Flat, SI run parameters of one stretching run (passed to YADE as JSON; analysis.stretching.run_params)."""
    from analysis.stretching import run_params

    stretching_models()[wildcards.model]  # a model left out by run_models is an error
    velocity = {stretching_velocity_label(v): v for v in stretching_velocities()}[wildcards.vlabel]
    return json.dumps(run_params(config, wildcards.model, velocity), sort_keys=True)


def stretching_records():
    if not scene_enabled("stretching"):
        return []
    return [f"{RESULTS}/runs/stretching/{m}_v{stretching_velocity_label(v)}.h5"
            for m in stretching_models() for v in stretching_velocities()]


def stretching_analysis_params(wildcards=None):
    """What the tables need besides the records (JSON): fit range, classifier thresholds, units."""
    scene = config["stretching"]
    return json.dumps({
        "young_fit": scene["young_fit"],
        "classifier": scene["classifier"],
        "calibration_velocity": scene["calibration_velocity"],
        "density": scene["density_kg_m3"],
        "modulus_to_Pa": scene["units"]["modulus_to_Pa"],
    }, sort_keys=True)


def stretching_outputs():
    tables = [f"{RESULTS}/tables/stretching_{name}.{ext}"
              for name in ("k_to_young", "strength", "crack_types") for ext in ("csv", "md")]
    tables.append(f"{RESULTS}/tables/stretching_claims.csv")
    return tables + [f"{RESULTS}/figures/stretching_{name}.png" for name in STRETCHING_FIGURES]


def study_outputs():
    outputs = []
    if scene_enabled("uniaxial_compression"):
        outputs += uniaxial_outputs()
    if scene_enabled("calving"):
        outputs += calving_outputs()
    if scene_enabled("brazilian"):
        outputs += brazilian_outputs()
    if scene_enabled("stretching"):
        outputs += stretching_outputs()
    return outputs
