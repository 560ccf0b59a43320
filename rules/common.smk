# Config validation, parameter sets, packing specs and every input function of the workflow.
import glob
import json
import math
import os
import shutil
import sys

import pandas as pd

sys.path.insert(0, workflow.basedir)
from analysis.config_check import validate_config, load_parameter_sets  # noqa: E402

# The ladder's cross-key rules (its base runs name runs of the user's data) are checked only when a ladder
# job is requested (ladder_checked below): a study on one's own sets must not fail on the ladder's defaults.
validate_config(config, os.path.join(workflow.basedir, "config", "schema.yaml"), workflow.basedir, ladder=False)

RESULTS = config["results_dir"]
# The executable as an absolute path where it is installed (provenance; a bare "yade" would also read as a
# prefix of the yade_scripts/ inputs to `snakemake --lint`).
YADE = shutil.which(config["yade"]["executable"]) or config["yade"]["executable"]
# Checkpoint interval for the YADE scripts (dem.parse_args reads it); an environment variable rather than
# a param, so that changing it never makes Snakemake rerun a finished run (docs/cluster.md).
os.environ.update(DEM_CHECKPOINT_MINUTES=str(config["yade"].get("checkpoint_minutes", 0)))
PYTHON = sys.executable  # the venv that runs Snakemake also runs the analysis
# What every scene shares (yade_scripts/dem/, one module per concern): an input of every YADE rule, so a
# changed module reruns the scenes that import it.
DEM_PACKAGE = sorted(os.path.relpath(p, workflow.basedir) for p in glob.glob(os.path.join(workflow.basedir, "yade_scripts", "dem", "*.py")))


def resources_for(rule_name):
    """Per-rule resources from the config (`resources.<rule>`), falling back to `resources.default`."""
    merged = dict(config["resources"]["default"])
    merged.update(config["resources"].get(rule_name, {}))
    return merged


def study_reference_files(*names):
    """The study's own tables (CSV under reference_dir) that a table rule compares with."""
    return [os.path.join(config["reference_dir"], name) for name in names]


# ------------------------------------------------------------------------------------------------
# Packings: one file per (packer, shape, dims, radius range, seed and the packer's settings), shared by
# every run on that geometry. GenGeo (packing/gengeo_packing.py, the study's packer, default) also writes
# its .geo file and the bond list; `grown` is packing/make_packing.py (YADE).

GENGEO_PYTHON = config["gengeo"]["python"]


def resolved_packing(spec):
    """The spec with its packer and, for GenGeo, every setting (config gengeo.defaults under its own)."""
    spec = dict(spec)
    spec.setdefault("packer", "gengeo")
    if spec["packer"] == "gengeo":
        spec["gengeo"] = {**config["gengeo"]["defaults"], **spec.get("gengeo", {})}
    else:
        spec.pop("gengeo", None)
    return spec


def packing_id(spec):
    """File name of a packing; a grown packing keeps the name it had before GenGeo became the default."""
    spec = resolved_packing(spec)
    dims = "x".join(f"{d:g}" for d in spec["dims"])
    rmin, rmax = spec["radius_range"]
    name = f"{spec['shape']}_{dims}_r{rmin:g}-{rmax:g}_s{spec['seed']}"
    if spec["packer"] == "grown":
        return name
    g = spec["gengeo"]
    return (f"gengeo_{name}_f{g['insert_fails']}_i{g['max_iter']}_t{g['tolerance']:g}_b{g['bond_tolerance']:g}"
            f"_u{g['length_unit']:g}")


PACKINGS = {packing_id(spec): resolved_packing(spec) for spec in config["packings"].values()}


def packing_file(name, ext="h5"):
    """Path of the packing named `name` in config['packings'] (ext 'geo': GenGeo's own file beside it)."""
    return f"{RESULTS}/packings/{packing_id(config['packings'][name])}.{ext}"


def packing_args(wildcards):
    """Command-line arguments both packers take, of packing `wildcards.packing_id`."""
    spec = PACKINGS[wildcards.packing_id]
    return (f"--shape {spec['shape']} --dims {' '.join(str(d) for d in spec['dims'])}"
            f" --radius-range {' '.join(str(r) for r in spec['radius_range'])} --seed {spec['seed']}")


def gengeo_args(wildcards):
    g = PACKINGS[wildcards.packing_id]["gengeo"]
    return (f"--insert-fails {g['insert_fails']} --max-iter {g['max_iter']} --tolerance {g['tolerance']}"
            f" --bond-tolerance {g['bond_tolerance']} --length-unit {g['length_unit']}")


def packings_table_outputs():
    return [f"{RESULTS}/tables/packings.{ext}" for ext in ("csv", "md")]


def packing_scene(name):
    """The scene whose section names packing `name` ('' if none): the table puts the study's count beside it."""
    uses = {"uniaxial_compression": ["packing"], "stretching": ["packing"], "brazilian": ["packings"],
            "calving": ["ice_packing", "water_packing"]}
    for scene, keys in uses.items():
        for key in keys:
            named = (config.get(scene) or {}).get(key)
            if name == named or isinstance(named, list) and name in named:
                return scene
    return ""


def tabled_packings():
    """The packings the enabled scenes run on (others in `packings:`, e.g. the radius-ratio cylinders or the
    defaults a smaller config leaves in place, are not built for the table)."""
    return [name for name in config["packings"] if packing_scene(name) and scene_enabled(packing_scene(name))]


def packings_table_params(wildcards=None):
    """[config name, scene] of every packing the table lists, in the order of the rule's inputs (JSON)."""
    return json.dumps([[name, packing_scene(name)] for name in tabled_packings()])


# ------------------------------------------------------------------------------------------------
# Uniaxial compression


def scene_enabled(scene):
    return scene in config["scenes"]


UNIAXIAL_SETS = (
    load_parameter_sets(config["uniaxial_compression"], workflow.basedir)
    if scene_enabled("uniaxial_compression")
    else pd.DataFrame()
)


# the compression scene's own settings every run of it takes (also the calibration's runs)
UNIAXIAL_RUN_KEYS = (
    "friction", "damping", "dt_fraction", "allow_dt_above_bound", "velocity_over_c", "velocity_per_strength",
    "ramp_transits", "records_per_transit", "strain_cap", "stop_drop_fraction", "bond_detection_factor", "criterion",
    "eq17_every", "esys_every", "esys_beta1", "esys_beta2", "esys_truncated", "max_steps")


def uniaxial_run_params(wildcards):
    """Flat, SI run parameters of one compression parameter set (passed to YADE as JSON)."""
    scene = config["uniaxial_compression"]
    row = UNIAXIAL_SETS.loc[wildcards.set_id]
    units = scene["units"]
    params = {k: scene[k] for k in UNIAXIAL_RUN_KEYS}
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
        "stop_drop_fraction", "bond_detection_factor", "criterion", "eq17_every", "esys_every",
        "esys_beta1", "esys_beta2", "esys_truncated", "max_steps", "study_rmax")}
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


def brazilian_record(run_id, folder="runs/brazilian"):
    return f"{RESULTS}/{folder}/{run_id}.h5"


def brazilian_records():
    return [brazilian_record(run_id) for run_id in BRAZILIAN_RUNS]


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


def stretching_record(model, velocity, folder="runs/stretching"):
    return f"{RESULTS}/{folder}/{model}_v{stretching_velocity_label(velocity)}.h5"


def stretching_records():
    if not scene_enabled("stretching"):
        return []
    return [stretching_record(m, v) for m in stretching_models() for v in stretching_velocities()]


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


# ------------------------------------------------------------------------------------------------
# Error against run time (rules/ladder.smk, issue 6): one base run per scene, varied along three axes
# (particle size, dt fraction, loading rate) one at a time, plus the finest rung of all three at once.

LADDER = config.get("ladder", {})
LADDER_SCENES = [s for s in LADDER.get("scenes", []) if scene_enabled(s)]
# The packing(s) each ladder scene scales: config key in the scene's section.
LADDER_PACKING_KEYS = {"uniaxial_compression": ["packing"], "brazilian": None, "stretching": ["packing"],
                       "calving": ["ice_packing", "water_packing"]}


_LADDER_PROBLEMS = []


def ladder_checked():
    """Raise ConfigError if the ladder's config does not fit the scenes' runs (called by every ladder job)."""
    from analysis.config_check import ConfigError, ladder_problems

    if not _LADDER_PROBLEMS:
        _LADDER_PROBLEMS.append(ladder_problems(config, workflow.basedir))
    if _LADDER_PROBLEMS[0]:
        raise ConfigError("invalid configuration for the ladder (`snakemake ladder`):\n  "
                          + "\n  ".join(_LADDER_PROBLEMS[0]))
    return []


def ladder_rung_id(scale, dt_fraction, rate, seed=None):
    rung = f"r{scale:g}_dt{dt_fraction:g}_v{rate:g}"
    return rung if seed is None else f"{rung}_s{seed}"


def ladder_base(scene):
    """(radius scale, dt fraction, rate factor) of the scene's base rung: the default config's run."""
    return 1.0, float(config[scene]["dt_fraction"]), 1.0


def ladder_rungs(scene):
    """Rung id -> (radius scale, dt fraction, rate factor, packing seed or None for the config's own).

    Each axis varied alone around the base, the finest rung of all three axes at once, and the base rung
    on packings of other seeds (the scatter between realizations, against which the errors are read).
    """
    spec = LADDER[scene]
    base = ladder_base(scene)
    rungs = {}
    for axis, values in enumerate((spec["radius_scales"], spec["dt_fractions"], spec["rate_factors"])):
        for value in values:
            rung = list(base)
            rung[axis] = float(value)
            rungs[ladder_rung_id(*rung)] = tuple(rung) + (None,)
    finest = (min(spec["radius_scales"]), min(spec["dt_fractions"]), min(spec["rate_factors"]))
    rungs[ladder_rung_id(*finest)] = finest + (None,)
    for seed in spec.get("seeds", []):
        rungs[ladder_rung_id(*base, seed)] = base + (int(seed),)
    return rungs


def ladder_reference_rung(scene):
    spec = LADDER[scene]
    return ladder_rung_id(min(spec["radius_scales"]), min(spec["dt_fractions"]), min(spec["rate_factors"]))


def ladder_base_packings(scene):
    """Config names of the packings a ladder scene scales (the Brazilian run names its own packing)."""
    keys = LADDER_PACKING_KEYS[scene]
    return [LADDER[scene]["run"]] if keys is None else [config[scene][k] for k in keys]


def ladder_packing_spec(name, scale, seed=None):
    """The packing `name` with every radius times `scale` (and another seed); packer and its settings kept."""
    spec = resolved_packing(config["packings"][name])
    spec["radius_range"] = [r * scale for r in spec["radius_range"]]
    if seed is not None:
        spec["seed"] = seed
    return spec


for _scene in LADDER_SCENES:  # the rungs' packings join PACKINGS, so rule `packing` makes them
    for _name in ladder_base_packings(_scene):
        if _name not in config["packings"]:
            continue  # a base run that is no packing: ladder_checked() says so if a ladder job is requested
        for _scale, _, _, _seed in ladder_rungs(_scene).values():
            _spec = ladder_packing_spec(_name, _scale, _seed)
            PACKINGS[packing_id(_spec)] = _spec


def ladder_packing_file(scene, which=0):
    """Input function: the packing of a rung (`which` indexes ladder_base_packings)."""
    def packing(wildcards):
        ladder_checked()
        scale, _, _, seed = ladder_rungs(scene)[wildcards.rung]
        spec = ladder_packing_spec(ladder_base_packings(scene)[which], scale, seed)
        return f"{RESULTS}/packings/{packing_id(spec)}.h5"
    return packing


def ladder_water_settled(wildcards):
    scale, _, _, seed = ladder_rungs("calving")[wildcards.rung]
    if scale == 1.0 and seed is None:
        return calving_water_settled()  # the default study's own settled water
    spec = ladder_packing_spec(config["calving"]["water_packing"], scale, seed)
    return f"{RESULTS}/packings/ladder/calving_water_settled_{packing_id(spec)}.h5"


def ladder_run_params(scene):
    """Params function of a rung: the base run's own parameters with the rung's dt fraction and rate."""
    from types import SimpleNamespace

    base_run = LADDER[scene]["run"]
    def params(wildcards):
        ladder_checked()
        scale, dt_fraction, rate, seed = ladder_rungs(scene)[wildcards.rung]
        if scene == "uniaxial_compression":
            p = json.loads(uniaxial_run_params(SimpleNamespace(set_id=base_run)))
            p["velocity_over_c"] *= rate
            p["velocity_per_strength"] *= rate
        elif scene == "brazilian":
            p = json.loads(brazilian_run_params(SimpleNamespace(run_id=base_run)))
            p["radius_range"] = ladder_packing_spec(base_run, scale)["radius_range"]
            p["velocity_over_c"] *= rate
        elif scene == "stretching":
            model, vlabel = base_run.split("_v")
            p = json.loads(stretching_run_params(SimpleNamespace(model=model, vlabel=vlabel)))
            p["velocity"] *= rate
        else:
            p = json.loads(calving_run_params(SimpleNamespace(scenario=base_run)))
        p.update(LADDER[scene].get("overrides", {}))
        p.update({"dt_fraction": dt_fraction, "ladder_rung": wildcards.rung, "ladder_radius_scale": scale,
                  "ladder_rate_factor": rate})
        if seed is not None:
            p["seed"] = seed
        return json.dumps(p, sort_keys=True)
    return params


def ladder_analysis_params():
    """What analysis/error_vs_runtime.py needs per scene besides the records (JSON)."""
    spec = {}
    for scene in LADDER_SCENES:
        spec[scene] = {"reference": ladder_reference_rung(scene), "base": ladder_rung_id(*ladder_base(scene)),
                       "tolerance": LADDER["tolerance"]}
        if scene == "stretching":
            spec[scene]["young_fit"] = config["stretching"]["young_fit"]
    return json.dumps(spec, sort_keys=True)


def ladder_records(scene):
    return expand(f"{RESULTS}/runs/ladder/{scene}/{{rung}}.h5", rung=list(ladder_rungs(scene)))


def ladder_benchmarks(scene):
    return expand(f"{RESULTS}/benchmarks/ladder/{scene}/{{rung}}.tsv", rung=list(ladder_rungs(scene)))


def ladder_outputs():
    if not LADDER_SCENES:
        return []
    return ([f"{RESULTS}/tables/error_vs_runtime.csv", f"{RESULTS}/tables/error_vs_runtime.md",
             f"{RESULTS}/tables/error_vs_runtime_cheapest.csv", f"{RESULTS}/tables/error_vs_runtime_cheapest.md"]
            + [f"{RESULTS}/figures/error_vs_runtime_{scene}.png" for scene in LADDER_SCENES])


# ------------------------------------------------------------------------------------------------
# Audits (rules/audit.smk): the study's own time steps against its bound; leave-out savings.

from analysis.study_settings_audit import readings_from_config as audit_readings  # noqa: E402


def claims_scenes():
    """Scenes with a claims table (results/tables/<scene>_claims.csv) in this config."""
    names = {"uniaxial_compression": "uniaxial", "brazilian": "brazilian", "stretching": "stretching",
             "calving": "calving"}
    return [names[s] for s in names if scene_enabled(s)]


def audit_outputs():
    outputs = [f"{RESULTS}/tables/study_settings_audit.{ext}" for ext in ("csv", "md")]
    # the verdicts before (grown packer) and after (GenGeo); only where the grown packer's tables exist
    if claims_scenes() and all(os.path.exists(f"{RESULTS}/tables/grown_packer/{s}_claims.csv") for s in claims_scenes()):
        outputs += [f"{RESULTS}/tables/claims_before_after.{ext}" for ext in ("csv", "md")]
    return outputs


def study_outputs():
    outputs = packings_table_outputs()
    if scene_enabled("uniaxial_compression"):
        outputs += uniaxial_outputs()
    if scene_enabled("calving"):
        outputs += calving_outputs()
    if scene_enabled("brazilian"):
        outputs += brazilian_outputs()
    if scene_enabled("stretching"):
        outputs += stretching_outputs()
    return outputs


# ------------------------------------------------------------------------------------------------
# Stability sweep (rules/stability.smk, issue 6, docs/stability.md): one short compression run per
# (case, dt factor) of config `stability`; dt = factor x min(Eq. 21, YADE P-wave estimate).

STABILITY = config.get("stability") or {}


def stability_run_id(case, factor):
    return f"{case}_dt{factor:g}"


STABILITY_CASES = [c for c in STABILITY.get("cases", {})
                   if STABILITY.get("run_cases") == "all" or c in STABILITY.get("run_cases", [])]
STABILITY_RUNS = {stability_run_id(case, float(f)): (case, float(f))
                  for case in STABILITY_CASES for f in STABILITY.get("dt_factors", [])}
STABILITY_RUN_PATTERN = "|".join(r.replace(".", "[.]") for r in STABILITY_RUNS) or "no_stability_runs"


def stability_run_params(wildcards):
    """Flat, SI run parameters of one sweep run for yade_scripts/uniaxial_compression.py (JSON)."""
    from analysis.config_check import stability_case_params

    case, factor = STABILITY_RUNS[wildcards.run]
    scene = config["uniaxial_compression"]
    params = {k: scene[k] for k in (
        "friction", "ramp_transits", "strain_cap", "stop_drop_fraction", "bond_detection_factor", "criterion",
        "eq17_every", "esys_every", "esys_beta1", "esys_beta2", "esys_truncated")}
    params.update(stability_case_params(STABILITY, case))
    params.update({
        "set_id": wildcards.run,
        "stability_case": case,
        "dt_fraction": factor,
        "allow_dt_above_bound": STABILITY["allow_dt_above_bound"],
        "network_bound": False,  # dt stays factor x min(Eq. 21, P-wave); the network's bound is recorded
        "max_steps": STABILITY["max_steps"],
        "records_per_transit": STABILITY["records_per_transit"],
        "seed": config["packings"][STABILITY["packing"]]["seed"],
    })
    return json.dumps(params, sort_keys=True)


def stability_records():
    return expand(f"{RESULTS}/runs/stability/{{run}}.h5", run=list(STABILITY_RUNS))


def stability_outputs():
    if not STABILITY_RUNS:
        return []
    return [f"{RESULTS}/tables/stability.csv", f"{RESULTS}/tables/stability.md"]


# ------------------------------------------------------------------------------------------------
# Radius-ratio question (rules/radius_ratio.smk): compression parameter sets on GenGeo cylinders of
# several Rmax/Rmin; `snakemake radius_ratio`, not in the default target.

RADIUS_RATIO = config.get("radius_ratio") or {}


def radius_ratio_of(name):
    rmin, rmax = config["packings"][name]["radius_range"]
    return rmax / rmin


def radius_ratio_run_params(wildcards):
    """The compression set's own run parameters, on the packing of one radius ratio (JSON)."""
    from types import SimpleNamespace
    from analysis.config_check import ConfigError, radius_ratio_problems

    problems = radius_ratio_problems(config, workflow.basedir)
    if problems:
        raise ConfigError("invalid configuration for `snakemake radius_ratio`:\n  " + "\n  ".join(problems))

    params = json.loads(uniaxial_run_params(SimpleNamespace(set_id=wildcards.set_id)))
    params.update({"packing": wildcards.packing, "radius_ratio": radius_ratio_of(wildcards.packing),
                   "seed": config["packings"][wildcards.packing]["seed"]})
    return json.dumps(params, sort_keys=True)


def radius_ratio_records():
    return expand(f"{RESULTS}/runs/radius_ratio/{{packing}}/{{set_id}}.h5",
                  packing=RADIUS_RATIO.get("packings", []), set_id=RADIUS_RATIO.get("sets", []))


def radius_ratio_outputs():
    if not RADIUS_RATIO.get("packings"):
        return []
    return ([f"{RESULTS}/tables/uniaxial_radius_ratio{part}.{ext}" for part in ("", "_runs") for ext in ("csv", "md")]
            + [f"{RESULTS}/figures/uniaxial_radius_ratio.png"])


# ------------------------------------------------------------------------------------------------
# Engine comparison (rules/engine_comparison.smk, issue 12): ESyS-Particle 2.3.5 runs of the compression, Brazilian
# and stretching scenes beside the YADE runs of the same case; `snakemake engine_comparison`, not in the default target.

ENGINE = config.get("engine_comparison") or {}
# What the ESyS scenes import besides their own folder: plain-Python modules of yade_scripts/ and packing/.
ESYS_SHARED = sorted(glob.glob(os.path.join(workflow.basedir, "esys_scripts", "*.py"))) + [
    os.path.join(workflow.basedir, p) for p in ("yade_scripts/bounds.py", "yade_scripts/dem/records.py",
                                               "yade_scripts/dem/stops.py", "yade_scripts/dem/packing_input.py",
                                               "yade_scripts/dem/provenance.py", "packing/gengeo_packing.py")]
ESYS_SHARED = [os.path.relpath(p, workflow.basedir) for p in ESYS_SHARED]
# Every ESyS run goes through esys_scripts/launch.py: its ranks on `workers` cores of their own (the master's MPI
# wait spins otherwise, one core more per job), killed whole after timeout_minutes.
ESYS_LAUNCH_PARAMS = {
    "python": PYTHON,
    "workers": lambda wildcards: ENGINE["esys"]["workers"],
    "timeout": lambda wildcards: ENGINE["esys"]["timeout_minutes"],
}
ESYS_LAUNCH = ("{params.python} esys_scripts/launch.py --workers {params.workers} --timeout-minutes {params.timeout}"
               " {input.scene} --packing {input.packing} --params {params.run:q} --out {output.record} > {log} 2>&1")


def engine_problems():
    """Cross-key rules of the engine comparison, checked only when one of its jobs is requested."""
    problems = []
    packings = config.get("packings") or {}
    known = UNIAXIAL_SETS.index if scene_enabled("uniaxial_compression") else []
    for k, (name, set_id) in enumerate(ENGINE.get("compression", [])):
        spec = resolved_packing(packings[name]) if name in packings else None
        where = f"config key 'engine_comparison.compression[{k}]'"
        if spec is None:
            problems.append(f"{where}: {name!r} is not one of the packings")
        elif spec["shape"] != "cylinder" or spec["packer"] != "gengeo":
            problems.append(f"{where}: {name!r} must be a GenGeo cylinder (ESyS reads its .geo)")
        if set_id not in known:
            problems.append(f"{where}: {set_id!r} is not a set of uniaxial_compression.sets (the YADE records "
                            "come from its rules)")
    for k, name in enumerate(ENGINE.get("brazilian", [])):
        if name not in BRAZILIAN_RUNS:
            problems.append(f"config key 'engine_comparison.brazilian[{k}]': {name!r} is not one of brazilian.packings "
                            "(the YADE record comes from rule brazilian_run)")
        elif resolved_packing(packings[name])["packer"] != "gengeo":
            problems.append(f"config key 'engine_comparison.brazilian[{k}]': {name!r} must be a GenGeo packing")
    stretch = ENGINE.get("stretching") or {}
    if stretch.get("models"):
        models = stretching_models() if scene_enabled("stretching") else {}
        for m in stretch["models"]:
            if m not in models:
                problems.append(f"config key 'engine_comparison.stretching.models': {m!r} is not a model that "
                                "stretching.run_models runs")
        for v in stretch.get("velocities", []):
            if scene_enabled("stretching") and v not in stretching_velocities():
                problems.append(f"config key 'engine_comparison.stretching.velocities': {v} is not one of "
                                "stretching's calibration_velocity and velocities")
        if scene_enabled("stretching") and config["stretching"]["calibration_velocity"] not in stretch.get("velocities", []):
            problems.append("config key 'engine_comparison.stretching.velocities' must hold stretching.calibration_velocity "
                            "(the pull that gives macro E)")
    return problems


def engine_checked():
    from analysis.config_check import ConfigError

    problems = engine_problems()
    if problems:
        raise ConfigError("invalid configuration for `snakemake engine_comparison`:\n  " + "\n  ".join(problems))


def esys_settings():
    esys = ENGINE["esys"]
    return {"esys_workers": esys["workers"], "esys_viscosity": esys["viscosity"], "esys_static_mu": esys["static_mu"]}


def esys_run_params(wildcards):
    """The YADE compression run's own parameters (SI) on the packing, plus ESyS's settings (JSON)."""
    from types import SimpleNamespace

    engine_checked()
    params = json.loads(uniaxial_run_params(SimpleNamespace(set_id=wildcards.set_id)))
    params.update({"packing": wildcards.packing, "seed": config["packings"][wildcards.packing]["seed"],
                   **esys_settings()})
    return json.dumps(params, sort_keys=True)


def esys_brazilian_params(wildcards):
    """The YADE Brazilian run's own parameters (SI) of the disc, plus ESyS's settings (JSON)."""
    from types import SimpleNamespace

    engine_checked()
    params = json.loads(brazilian_run_params(SimpleNamespace(run_id=wildcards.packing)))
    params.update({"packing": wildcards.packing, **esys_settings()})
    return json.dumps(params, sort_keys=True)


def esys_stretching_params(wildcards):
    """The YADE stretching run's own parameters (SI; analysis.stretching.run_params), plus ESyS's (JSON)."""
    engine_checked()
    params = json.loads(stretching_run_params(wildcards))
    s = ENGINE["esys"]["stretching"]
    params.update({"esys_workers": ENGINE["esys"]["workers"], "esys_bond_scaling": s["bond_scaling"],
                   "esys_mass": s["mass"], "esys_clamp_k_factor": s["clamp_k_factor"],
                   "esys_bond_tolerance": s.get("bond_tolerance")})
    return json.dumps(params, sort_keys=True)


def yade_engine_record(packing, set_id):
    """The YADE record of the same case: rule uniaxial_compression_run's on its packing, else radius_ratio_run's."""
    if packing == config["uniaxial_compression"]["packing"]:
        return f"{RESULTS}/runs/uniaxial_compression/{set_id}.h5"
    return f"{RESULTS}/runs/radius_ratio/{packing}/{set_id}.h5"


def engine_cases():
    """The compression cases [(packing, set_id), ...]."""
    return [tuple(case) for case in ENGINE.get("compression", [])]


def engine_esys_records():
    return [f"{RESULTS}/runs/esys/uniaxial_compression/{p}/{s}.h5" for p, s in engine_cases()]


def engine_yade_records():
    return [yade_engine_record(p, s) for p, s in engine_cases()]


def engine_brazilian_records(engine):
    folder = "runs/esys/brazilian" if engine == "esys" else "runs/brazilian"
    return [brazilian_record(name, folder) for name in ENGINE.get("brazilian", [])]


def engine_stretching_cases():
    stretch = ENGINE.get("stretching") or {}
    return [(m, v) for m in stretch.get("models", []) for v in stretch.get("velocities", [])]


def engine_stretching_records(engine):
    folder = "runs/esys/stretching" if engine == "esys" else "runs/stretching"
    return [stretching_record(m, v, folder) for m, v in engine_stretching_cases()]


def engine_outputs():
    any_case = engine_cases() or ENGINE.get("brazilian") or engine_stretching_cases()
    return [f"{RESULTS}/tables/engine_comparison.{ext}" for ext in ("csv", "md")] if any_case else []


# ------------------------------------------------------------------------------------------------
# Calibration (rules/calibration.smk, issue 13, docs/calibration.md): micro parameters from target macro values.
# Per calibration <name> and batch (iter0, iter1, ..., truth, verify) the files live in results/calibration/<name>/<batch>/:
# samples.csv (GrainLearning's proposal after the pre-flight; checkpoint), runs/<scene>/<sample>.h5 (the scenes' own
# rules), outputs.csv (the macro values), weights.csv and state.json (GrainLearning's update; checkpoint).

from analysis.calibration_spec import (calibrated as calibration_parameters, resolved as calibration_resolved,  # noqa: E402
                                       scenes_of as calibration_scenes, truth_material as calibration_truth_material)

CALIBRATIONS = {name: calibration_resolved(spec) for name, spec in (config.get("calibration") or {}).items()}
CALIB = f"{RESULTS}/calibration"
GL_PYTHON = config["grainlearning"]["python"]
if not os.path.isabs(GL_PYTHON):
    GL_PYTHON = os.path.join(workflow.basedir, GL_PYTHON)
CALIBRATION_SCENE_PACKING = {"uniaxial_compression": "compression_packing", "brazilian": "brazilian_packing"}


def calibration_packing_name(name, scene):
    spec = CALIBRATIONS[name]
    default = (config["uniaxial_compression"]["packing"] if scene == "uniaxial_compression"
               else config["brazilian"]["packings"][0])
    return spec.get(CALIBRATION_SCENE_PACKING[scene], default)


def calibration_packing(scene):
    """Input function: the packing a calibration's runs of `scene` use (the scene's own by default)."""
    def packing(wildcards):
        return packing_file(calibration_packing_name(wildcards.name, scene))
    return packing


def calibration_truth(name):
    """SI material of the calibration's truth set (identifiability check), or None."""
    spec = CALIBRATIONS[name]
    if not spec.get("truth"):
        return None
    sets = load_parameter_sets(dict(config["uniaxial_compression"], sets="all"), workflow.basedir)
    return calibration_truth_material(sets.loc[spec["truth"]["set"]], config["uniaxial_compression"]["units"])


def calibration_spec(name):
    """Everything the calibration's steps need (a dict; the steps get the parts they use as JSON params)."""
    spec = dict(CALIBRATIONS[name], name=name)
    truth = calibration_truth(name)
    fixed = {k: v for k, v in (truth or {}).items() if k not in calibration_parameters(spec)}
    fixed.update(spec["fixed"])
    spec["fixed"] = fixed
    if truth:
        spec["truth_material"] = truth
    scenes = {}
    for scene in calibration_scenes(spec):
        packing = calibration_packing_name(name, scene)
        scenes[scene] = {"packing": packing, "radius_range": config["packings"][packing]["radius_range"],
                         "dt_fraction": config[scene]["dt_fraction"],
                         "allow_dt_above_bound": config[scene]["allow_dt_above_bound"]}
    spec["scenes"] = scenes
    return spec


def calibration_step_spec(*keys):
    """Params function: the calibration spec's `keys` as JSON (only what a step uses, so that changing, e.g., the
    iteration limit reruns no proposal and no run)."""
    def spec(wildcards):
        full = calibration_spec(wildcards.name)
        return json.dumps({k: full[k] for k in ("name", "parameters") + keys if k in full}, sort_keys=True)
    return spec


def calibration_iteration(batch):
    return int(batch[4:]) if batch.startswith("iter") and batch[4:].isdigit() else None


def calibration_propose_inputs(wildcards):
    k = calibration_iteration(wildcards.batch)
    if k is None or k == 0:
        return {}
    previous = f"{CALIB}/{wildcards.name}/iter{k - 1}"
    return {"weights": f"{previous}/weights.csv", "state": f"{previous}/state.json"}


def calibration_samples_file(name, batch):
    """samples.csv of a batch, after its checkpoint ran (raises Snakemake's IncompleteCheckpointException before)."""
    if batch == "verify":
        return checkpoints.calibration_verify_samples.get(name=name).output.samples
    return checkpoints.calibration_samples.get(name=name, batch=batch).output.samples


def calibration_run_material(wildcards):
    """SI material of one calibration run: the truth set, or the sample's row of its batch's samples.csv."""
    if wildcards.batch == "truth":
        return calibration_truth(wildcards.name)
    path = f"{CALIB}/{wildcards.name}/{wildcards.batch}/samples.csv"
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: the run's samples are not proposed yet")
    row = pd.read_csv(path).set_index("sample").loc[wildcards.sample]
    return {k: float(row[k]) for k in ("density", "young_Pa", "poisson", "cohesion_Pa", "tan_angle")}


def calibration_uniaxial_params(wildcards):
    """The compression scene's own run parameters with the sample's micro parameters (SI, JSON)."""
    scene = config["uniaxial_compression"]
    params = {k: scene[k] for k in UNIAXIAL_RUN_KEYS}
    params.update(calibration_run_material(wildcards))
    params.update({"set_id": f"{wildcards.name}_{wildcards.batch}_{wildcards.sample}", "calibration": wildcards.name,
                   "calibration_batch": wildcards.batch, "calibration_sample": wildcards.sample,
                   "seed": config["packings"][calibration_packing_name(wildcards.name, "uniaxial_compression")]["seed"]})
    return json.dumps(params, sort_keys=True)


def calibration_brazilian_params(wildcards):
    """The Brazilian scene's own run parameters on the calibration's disc with the sample's micro parameters (JSON)."""
    from types import SimpleNamespace

    disc = calibration_packing_name(wildcards.name, "brazilian")
    params = json.loads(brazilian_run_params(SimpleNamespace(run_id=disc)))
    params.update(calibration_run_material(wildcards))
    params.update({"run_id": f"{wildcards.name}_{wildcards.batch}_{wildcards.sample}", "calibration": wildcards.name,
                   "calibration_batch": wildcards.batch, "calibration_sample": wildcards.sample, "packing_name": disc})
    return json.dumps(params, sort_keys=True)


def calibration_records(name, batch):
    """Records of a batch's runs: every scene the targets need, for every sample the pre-flight passed."""
    scenes = calibration_scenes(CALIBRATIONS[name])
    if batch == "truth":
        samples = ["truth"]
    else:
        table = pd.read_csv(calibration_samples_file(name, batch))
        samples = list(table["sample"][table.preflight == "ok"])
    return [f"{CALIB}/{name}/{batch}/runs/{scene}/{sample}.h5" for sample in samples for scene in scenes]


def calibration_collect_inputs(wildcards):
    inputs = {"records": calibration_records(wildcards.name, wildcards.batch)}
    if wildcards.batch != "truth":
        inputs["samples"] = calibration_samples_file(wildcards.name, wildcards.batch)
    return inputs


def calibration_targets_inputs(wildcards):
    return {"truth": f"{CALIB}/{wildcards.name}/truth/outputs.csv"} if CALIBRATIONS[wildcards.name].get("truth") else {}


def calibration_update_inputs(wildcards):
    k = calibration_iteration(wildcards.batch)
    inputs = {"outputs": f"{CALIB}/{wildcards.name}/{wildcards.batch}/outputs.csv",
              "targets": f"{CALIB}/{wildcards.name}/targets.csv"}
    if k:
        inputs["previous_state"] = f"{CALIB}/{wildcards.name}/iter{k - 1}/state.json"
    return inputs


def calibration_iterations(name):
    """Iterations 0..K of a calibration: each one's GrainLearning update must have run (checkpoints) before the next
    is planned; K is the first that met the stop rule (state.json) or the last of `max_iterations`."""
    ks = []
    for k in range(CALIBRATIONS[name]["max_iterations"]):
        ks.append(k)
        state = checkpoints.calibration_update.get(name=name, batch=f"iter{k}").output.state
        with open(state) as f:
            if json.load(f)["stop"]:
                break
    return ks


def calibration_posterior_inputs(wildcards):
    ks = calibration_iterations(wildcards.name)
    return {"targets": f"{CALIB}/{wildcards.name}/targets.csv",
            "weights": [f"{CALIB}/{wildcards.name}/iter{k}/weights.csv" for k in ks],
            "states": [f"{CALIB}/{wildcards.name}/iter{k}/state.json" for k in ks]}


def calibration_table_inputs(wildcards):
    calibration_samples_file(wildcards.name, "verify")  # the verification sample is proposed first
    return {"targets": f"{CALIB}/{wildcards.name}/targets.csv", "posterior": f"{CALIB}/{wildcards.name}/posterior.csv",
            "iterations": f"{CALIB}/{wildcards.name}/iterations.csv",
            "verify": f"{CALIB}/{wildcards.name}/verify/outputs.csv"}


def calibration_outputs():
    outputs = []
    for name in CALIBRATIONS:
        outputs += [f"{RESULTS}/tables/calibration_{name}.csv", f"{RESULTS}/tables/calibration_{name}.md",
                    f"{CALIB}/{name}/iterations.csv", f"{CALIB}/{name}/posterior.csv",
                    f"{RESULTS}/figures/calibration_{name}.png"]
    return outputs


def calibration_none():
    """`snakemake calibrate` without a calibration in the config: say how to give one (before any job)."""
    if "calibrate" in sys.argv[1:]:
        from analysis.config_check import ConfigError
        raise ConfigError("config key 'calibration' names no calibration; give one, e.g. --configfile "
                          "config/calibration_identify.yaml (README \"Calibration\")")
    return []


def calibration_input(key):
    """Params function: input `key` as shell words ('' while a checkpoint it depends on has not run: a dry run)."""
    def words(wildcards, input):
        if key not in input.keys():
            return ""
        value = getattr(input, key)
        return value if isinstance(value, str) else " ".join(value)
    return words
