"""Every check of the config, run when the workflow starts, before any simulation: the JSON schema (config/schema.yaml)
for shapes and ranges, then the cross-key rules here. Every error names the config key and the allowed range, e.g.
    config key 'uniaxial_compression.dt_fraction': -0.5 is outside the allowed range (0, 1]

The rules of the optional studies whose defaults name runs of the study's data (ladder, radius ratio, engine
comparison) are checked only when one of their jobs is requested (`require`), so that a study on one's own
parameter sets does not fail on them.
"""
import math

import jsonschema
import yaml

from plan import brazilian, calving, engine_comparison, stability, stretching, uniaxial_compression
from plan.config import SCHEMA, ConfigError
from plan.packings import resolved
from plan.scenes import SCENES
from yade_scripts.bounds import eq21_bound, pwave_bound  # the formulas the YADE scripts use


def _key(path):
    return ".".join(str(p) for p in path) or "<top level>"


def _allowed(schema):
    """Human-readable allowed range or values of one schema node."""
    if "enum" in schema:
        return "one of " + ", ".join(repr(v) for v in schema["enum"])
    if "const" in schema:
        return repr(schema["const"])
    lo = schema.get("minimum", schema.get("exclusiveMinimum"))
    hi = schema.get("maximum", schema.get("exclusiveMaximum"))
    if lo is None and hi is None:
        return schema.get("description") or schema.get("type", "see config/schema.yaml")
    left = "(" if "exclusiveMinimum" in schema or lo is None else "["
    right = ")" if "exclusiveMaximum" in schema or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def _did_you_mean(error):
    """'; did you mean ...' for each unexpected key that is close to an allowed one ('' if none is)."""
    import difflib

    allowed = list((error.schema.get("properties") or {}))
    hints = []
    for name in sorted(set(error.instance) - set(allowed)):
        close = difflib.get_close_matches(str(name), allowed, n=1, cutoff=0.6)
        if close:
            hints.append(f"'{name}': did you mean '{close[0]}'?")
    return "; " + "; ".join(hints) if hints else ""


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _yaml_float(text):
    """The spelling of a number that YAML 1.1 (PyYAML, Snakemake's reader) takes as a float: 1.0e+6, not 1e6."""
    mantissa, _, exponent = text.lower().partition("e")
    if not exponent:
        return text
    if "." not in mantissa:
        mantissa += ".0"
    return f"{mantissa}e{exponent if exponent[0] in '+-' else '+' + exponent}"


def _message(error):
    key = _key(error.absolute_path)
    if error.validator == "required":
        missing = error.message.split("'")[1]
        return f"config key '{_key(list(error.absolute_path) + [missing])}' is missing (required)"
    if error.validator == "additionalProperties":
        return f"config key '{key}': {error.message}{_did_you_mean(error)} (allowed keys are listed in config/schema.yaml)"
    if error.validator == "type" and isinstance(error.instance, str) and _is_number(error.instance):
        return (f"config key '{key}': {error.message}; YAML reads {error.instance} as text: write the exponent with a "
                f"sign and a decimal point, e.g. {_yaml_float(error.instance)}")
    if error.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "enum", "const", "oneOf"):
        return f"config key '{key}': {error.instance!r} is outside the allowed range {_allowed(error.schema)}"
    if error.validator in ("minItems", "maxItems"):
        return f"config key '{key}': {error.instance!r} has the wrong length ({error.message})"
    if error.validator == "uniqueItems":
        return f"config key '{key}': {error.instance!r} repeats a value; allowed: each value once"
    return f"config key '{key}': {error.message}"


def validate_config(config, ladder=True):
    """Raise ConfigError listing every problem; checks the schema, then cross-key rules.

    ladder=False leaves out the ladder's cross-key rules (its base runs name runs of the user's data):
    the workflow checks those only when a ladder job is requested (`require`)."""
    with open(SCHEMA) as f:
        schema = yaml.safe_load(f)
    validator = jsonschema.Draft7Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    # dt_fraction above 1 is judged by time_step_problems (message with dt and the bound; the override)
    errors = [e for e in errors if not _dt_above_one(e)]
    problems = [_message(e) for e in errors] + time_step_problems(config)
    for name, spec in (config.get("packings") or {}).items():
        rr = spec.get("radius_range")
        if isinstance(rr, list) and len(rr) == 2 and all(isinstance(r, (int, float)) for r in rr) and rr[0] > rr[1]:
            problems.append(f"config key 'packings.{name}.radius_range': {rr} is inverted; "
                            "allowed is [rmin, rmax] with 0 < rmin <= rmax")
        dims = spec.get("dims")
        want = {"cylinder": 2, "box": 3, "slab": 3}.get(spec.get("shape"))
        if want and isinstance(dims, list) and len(dims) != want:
            problems.append(f"config key 'packings.{name}.dims': a {spec['shape']} takes {want} dimensions, got {dims}")
        elif want and isinstance(rr, list) and len(rr) == 2 and rr[0] > 0 and all(d > 0 for d in dims):
            problems += empty_volume_problems(name, spec["shape"], dims, rr[0])
    for scene in config.get("scenes", []):
        if scene not in config:
            problems.append(f"config key '{scene}' is missing (required because scenes lists it)")
            continue
        packing = config[scene].get("packing")
        if packing is not None and packing not in (config.get("packings") or {}):
            problems.append(f"config key '{scene}.packing': {packing!r} is not one of the packings "
                            f"{sorted(config.get('packings') or {})}")
    # Brazilian test: every disc named in brazilian.packings is a cylinder packing (axis z = disc axis).
    for k, name in enumerate((config.get("brazilian") or {}).get("packings") or []):
        spec = (config.get("packings") or {}).get(name)
        if spec is None:
            problems.append(f"config key 'brazilian.packings[{k}]': {name!r} is not one of the packings "
                            f"{sorted(config.get('packings') or {})}")
        elif spec.get("shape") != "cylinder":
            problems.append(f"config key 'brazilian.packings[{k}]': {name!r} has shape {spec.get('shape')!r}; "
                            "allowed is 'cylinder' (a disc: [radius, thickness])")
    if not problems and "uniaxial_compression" in config.get("scenes", []):
        try:
            uniaxial_compression.parameter_sets(config)
        except ConfigError as e:
            problems.append(str(e))
    if not problems and "calving" in config.get("scenes", []):
        problems += calving_problems(config)
    if not problems and ladder:
        problems += ladder_problems(config)
    if not problems:
        problems += stability_problems(config)
    if not problems:
        problems += calibration_problems(config)
    if not problems:
        from plan import uncertainty

        problems += uncertainty.problems(config)
    if not problems:
        from plan import claims

        problems += claims.problems(config)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    # A study of one's own that inherits config.yaml's seed-scatter cases runs a default case of its own: said at
    # start, beside Snakemake's own lines (stderr: a dry run's job list on stdout stays as it is).
    import sys

    from plan import uncertainty

    for note in uncertainty.notes(config):
        print(f"note: {note}", file=sys.stderr)


def empty_volume_problems(name, shape, dims, rmin):
    """A container too small for one sphere of radius rmin (both packers would return no particle)."""
    if shape == "cylinder":
        radius, height = dims
        sizes = {"2 x radius": 2 * radius, "height": height}
    else:  # a slab's spheres lie in the x-y plane: its depth lz does not bound them
        sizes = dict(zip(("lx", "ly") if shape == "slab" else ("lx", "ly", "lz"), dims))
    smallest = min(sizes, key=sizes.get)
    if 2 * rmin <= sizes[smallest]:
        return []
    return [f"config key 'packings.{name}.radius_range': rmin {rmin:g} m gives no particle in this {shape} "
            f"({smallest} = {sizes[smallest]:g} m); allowed range 0 < 2 rmin <= {smallest}, i.e. rmin <= "
            f"{sizes[smallest] / 2:g} m"]


# ------------------------------------------------------------------------------------------------
# Time-step pre-flight: the study's bound (Eq. 21) and YADE's P-wave estimate for each run's
# stiffest material and smallest particle, before any job starts. The YADE scripts check again
# (dem.time_step.choose_time_step) and may only lower dt further (the bonded network's bound).


def time_step_bound(materials):
    """Tightest pre-flight bound over (label, density, young, rmin, rmax) tuples.

    Returns a dict: bound = min(Eq. 21, P-wave) of the tightest material, with both and its label."""
    best = None
    for label, density, young, rmin, rmax in materials:
        eq21, pwave = eq21_bound(density, young, rmin, rmax), pwave_bound(density, young, rmin)
        entry = {"bound": min(eq21, pwave), "eq21": eq21, "pwave": pwave, "label": label, "density": density,
                 "young": young, "rmin": rmin, "rmax": rmax}
        if best is None or entry["bound"] < best["bound"]:
            best = entry
    return best


def dt_refusal(key, fraction, bound, allow_key):
    """The message refusing dt = fraction x bound above the bound (names dt, the bound and the keys)."""
    return (f"config key '{key}': {fraction} gives dt = {fraction * bound['bound']:.4g} s, above the stability "
            f"bound {bound['bound']:.4g} s = min(Eq. 21 {bound['eq21']:.4g} s, YADE P-wave estimate "
            f"{bound['pwave']:.4g} s) of {bound['label']} (E = {bound['young']:.4g} Pa, rho = {bound['density']:.4g} "
            f"kg/m3, Rmin = {bound['rmin']:.4g} m, Rmax = {bound['rmax']:.4g} m); allowed range (0, 1], "
            f"or set '{allow_key}: true' (stability studies only)")


def scene_materials(config, scene):
    """(label, density, young, rmin, rmax) of every particle material a scene's runs use."""
    return SCENES[scene].materials(config)




def _dt_above_one(error):
    """A schema error that only says a scene's dt_fraction is above 1 (time_step_problems judges those)."""
    path = list(error.absolute_path)
    return (error.validator == "maximum" and len(path) == 2 and path[0] in SCENES and path[1] == "dt_fraction"
            and isinstance(error.instance, (int, float)) and error.instance > 1)


def time_step_problems(config):
    """Every scene's dt_fraction against the bound: above 1 only with the scene's allow_dt_above_bound."""
    problems = []
    for scene in SCENES:
        section = config.get(scene)
        if not isinstance(section, dict):
            continue
        fraction = section.get("dt_fraction")
        if not isinstance(fraction, (int, float)) or fraction <= 1.0 or section.get("allow_dt_above_bound") is True:
            continue
        key, allow = f"{scene}.dt_fraction", f"{scene}.allow_dt_above_bound"
        try:
            bound = time_step_bound(scene_materials(config, scene))
        except Exception:  # another key is broken (reported on its own): no bound to quote
            bound = None
        if bound is None:
            problems.append(f"config key '{key}': {fraction} puts dt above the stability bound (Eq. 21, YADE "
                            f"P-wave estimate); allowed range (0, 1], or set '{allow}: true' (stability studies only)")
        else:
            problems.append(dt_refusal(key, fraction, bound, allow))
    return problems


# ------------------------------------------------------------------------------------------------
# Stability sweep (rules/stability.smk, docs/stability.md): compression runs at dt_factors x the bound.


def stability_problems(config):
    """Cross-key rules of the stability sweep: its packing exists; dt factors above 1 need the override."""
    sweep = config.get("stability")
    if not sweep:
        return []
    problems = []
    packings = config.get("packings") or {}
    if sweep["packing"] not in packings:
        return [f"config key 'stability.packing': {sweep['packing']!r} is not one of the packings {sorted(packings)}"]
    rmin, rmax = packings[sweep["packing"]]["radius_range"]
    if sweep["run_cases"] != "all":
        unknown = [c for c in sweep["run_cases"] if c not in sweep["cases"]]
        if unknown:
            problems.append(f"config key 'stability.run_cases': {unknown} are not cases of stability.cases "
                            f"{sorted(sweep['cases'])}")
    materials = []
    for case in sweep["cases"]:  # parameter ranges: config/schema.yaml (definitions.stability_params)
        p = stability.case_params(sweep, case)
        materials.append((f"case {case}", p["density"], p["young_Pa"], rmin, rmax))
    bound = time_step_bound(materials)
    if not sweep["allow_dt_above_bound"]:
        for k, factor in enumerate(sweep["dt_factors"]):
            if factor > 1.0:
                problems.append(dt_refusal(f"stability.dt_factors[{k}]", factor, bound, "stability.allow_dt_above_bound"))
    return problems


def calibration_problems(config):
    """Cross-key rules of every calibration (config `calibration.<name>`; rules/calibration.smk, docs/calibration.md).

    Checked at start, before any run: every target is produced by a scene and has a value (or comes from the
    truth set) and one uncertainty; prior ranges have min < max (their bounds: config/schema.yaml); each micro
    parameter is either calibrated or fixed (density always fixed); truth names a parameter set; the packings
    named are cylinders."""
    from plan.calibration_spec import MATERIAL, TARGET_SCENES, calibrated, target_list

    problems = []
    packings = config.get("packings") or {}
    for name, spec in (config.get("calibration") or {}).items():
        key = f"calibration.{name}"
        truth = (spec.get("truth") or {}).get("set")
        for target, t in spec["targets"].items():
            tkey = f"{key}.targets.{target}"
            if target not in TARGET_SCENES:
                problems.append(f"config key '{tkey}': no scene produces {target!r}; allowed targets are "
                                f"{target_list()}")
                continue
            if truth is None and "value" not in t:
                problems.append(f"config key '{tkey}.value' is missing (required without '{key}.truth')")
            if truth is not None and "value" in t:
                problems.append(f"config key '{tkey}.value': {t['value']!r} given with '{key}.truth' (the truth "
                                "set's own macro value is the target); give one of the two")
            if ("uncertainty" in t) == ("relative_uncertainty" in t):
                problems.append(f"config key '{tkey}': give exactly one of 'uncertainty' (SI) and "
                                "'relative_uncertainty'")
            elif "uncertainty" in t and "value" not in t:
                problems.append(f"config key '{tkey}.uncertainty': an absolute uncertainty needs a value; with "
                                f"'{key}.truth' give 'relative_uncertainty'")
        ess = spec.get("ess_target", 0.3)
        if spec["samples"] * ess < 2:
            problems.append(f"config key '{key}.samples': {spec['samples']} samples x ess_target {ess} < 2; GrainLearning's "
                            "mixture model needs the weight of an iteration on two samples or more: allowed are samples "
                            f">= {math.ceil(2 / ess - 1e-9)} at this ess_target")
        for param, prior in spec["parameters"].items():
            if prior["min"] >= prior["max"]:
                problems.append(f"config key '{key}.parameters.{param}': min {prior['min']} >= max {prior['max']}; "
                                "allowed is min < max")
        fixed = spec.get("fixed") or {}
        both = [p for p in calibrated(spec) if p in fixed]
        if both:
            problems.append(f"config key '{key}.fixed': {both} are calibrated ('{key}.parameters'); leave them out "
                            "of fixed")
        if truth is None:
            missing = [p for p in MATERIAL if p not in fixed and p not in spec["parameters"]]
            if missing:
                problems.append(f"config key '{key}.fixed': values of {missing} are missing (every micro "
                                "parameter not calibrated, and density, must be fixed)")
        elif "uniaxial_compression" in config:
            sets = uniaxial_compression.parameter_sets(config, selected=False).index
            if truth not in sets:
                problems.append(f"config key '{key}.truth.set': {truth!r} is not a set_id of "
                                f"uniaxial_compression.parameter_sets ({len(sets)} sets, e.g. {list(sets)[:3]})")
        defaults = {"compression_packing": (config.get("uniaxial_compression") or {}).get("packing"),
                    "brazilian_packing": ((config.get("brazilian") or {}).get("packings") or [None])[0]}
        for pkey, default in defaults.items():
            pname = spec.get(pkey, default)
            scene = "uniaxial_compression" if pkey == "compression_packing" else "brazilian"
            if scene not in {TARGET_SCENES.get(t) for t in spec["targets"]}:
                continue
            if pname not in packings:
                problems.append(f"config key '{key}.{pkey}': {pname!r} is not one of the packings {sorted(packings)}")
            elif packings[pname].get("shape") != "cylinder":
                problems.append(f"config key '{key}.{pkey}': {pname!r} is a {packings[pname].get('shape')}, "
                                "not a cylinder")
    return problems


def radius_ratio_problems(config):
    """Cross-key rules of the radius-ratio runs: packings that exist and are cylinders, sets that exist."""
    spec = config.get("radius_ratio") or {}
    problems = []
    packings = config.get("packings") or {}
    for k, name in enumerate(spec.get("packings", [])):
        if name not in packings:
            problems.append(f"config key 'radius_ratio.packings[{k}]': {name!r} is not one of the packings {sorted(packings)}")
        elif packings[name]["shape"] != "cylinder":
            problems.append(f"config key 'radius_ratio.packings[{k}]': {name!r} is a {packings[name]['shape']}, "
                            "not a cylinder")
    sets = uniaxial_compression.parameter_sets(config, selected=False).index
    unknown = [s for s in spec.get("sets", []) if s not in sets]
    if unknown:
        problems.append(f"config key 'radius_ratio.sets': {unknown} are not set_id values of "
                        f"uniaxial_compression.parameter_sets; set them to some of {list(sets)}")
    return problems


def ladder_problems(config):
    """Cross-key rules of the ladder: each scene is run by the study, its base run exists, and every axis
    contains the default config's value (radius scale 1, the scene's dt_fraction, rate factor 1)."""
    ladder = config.get("ladder") or {}
    problems = []
    for scene in ladder.get("scenes", []):
        spec = ladder.get(scene)
        key = f"ladder.{scene}"
        if spec is None:
            problems.append(f"config key '{key}' is missing (required because ladder.scenes lists it)")
            continue
        if scene not in config.get("scenes", []):
            problems.append(f"config key 'ladder.scenes': {scene!r} is not in scenes {config.get('scenes')}")
            continue
        runs = SCENES[scene].runs(config, every=True)
        if spec["run"] not in runs:
            problems.append(f"config key '{key}.run': {spec['run']!r} is not one of the scene's runs; "
                            f"set it to one of {runs}")
        for axis, default in (("radius_scales", 1.0), ("dt_fractions", config[scene]["dt_fraction"]),
                              ("rate_factors", 1.0)):
            if not any(abs(v - default) < 1e-12 for v in spec[axis]):
                problems.append(f"config key '{key}.{axis}': {spec[axis]} must contain the default config's "
                                f"value {default} (the base rung)")
    return problems


def calving_problems(config):
    """The calving scene's blocks: both 3-D (box) or both planar (slab), equally deep, the ice long enough for the
    longest overhang."""
    section = config[calving.NAME]
    packings = config.get("packings") or {}
    names = {"ice_packing": section["ice_packing"], "water_packing": section["water_packing"]}
    for key, name in names.items():
        if name not in packings:
            return [f"config key 'calving.{key}': {name!r} is not one of the packings {sorted(packings)}"]
    shapes = {key: packings[name]["shape"] for key, name in names.items()}
    if set(shapes.values()) not in ({"box"}, {"slab"}):
        return ["config keys 'calving.ice_packing' and 'calving.water_packing' must name packings of one shape, both "
                f"box (3-D blocks) or both slab (planar), got {shapes['ice_packing']} and {shapes['water_packing']}"]
    ice, water = packings[names["ice_packing"]], packings[names["water_packing"]]
    if ice["dims"][2] != water["dims"][2]:
        return [f"config keys 'packings.{names['ice_packing']}.dims' and 'packings.{names['water_packing']}.dims': "
                f"the ice and the water must be equally deep (lz), got {ice['dims'][2]} and {water['dims'][2]} m"]
    geometry = section["geometry"]
    need = geometry["right_wall_x"] - geometry["ledge_edge_x"] + max(section["overhangs_m"])
    if min(section["overhangs_m"]) <= section["main_body_margin_m"]:
        return [f"config key 'calving.overhangs_m': every overhang must be longer than calving.main_body_margin_m "
                f"({section['main_body_margin_m']} m, the fracture zone's half-width), got {min(section['overhangs_m'])} m"]
    if ice["dims"][0] < need:
        return [f"config key 'packings.{names['ice_packing']}.dims': the ice block is {ice['dims'][0]} m long; "
                f"main body + longest overhang need {need} m"]
    return receiver_level_problems(section["receivers"]["water"], water["dims"][1])


def receiver_level_problems(receivers, water_height):
    """Each water receiver stands at one level, depth below the settled surface or above_bottom above the tank
    bottom, inside the water block (the scene refuses a point outside the settled water: yade_scripts/calving_scene.py)."""
    problems = []
    for k, rec in enumerate(receivers):
        levels = [key for key in ("depth", "above_bottom") if key in rec]
        if len(levels) != 1:
            problems.append(f"config key 'calving.receivers.water.{k}': give exactly one of depth (below the settled "
                            f"surface) and above_bottom (above the tank bottom), got {levels or 'neither'}")
        elif rec[levels[0]] >= water_height:
            problems.append(f"config key 'calving.receivers.water.{k}.{levels[0]}': {rec[levels[0]]} is outside the "
                            f"allowed range [0, {water_height}) (the water block is {water_height} m high)")
    return problems


def engine_problems(config):
    """Cross-key rules of the engine comparison: GenGeo packings (ESyS reads their .geo) and runs the YADE side has."""
    engine = engine_comparison.section(config)
    problems = []
    packings = config.get("packings") or {}
    scenes = config.get("scenes", [])
    known = uniaxial_compression.runs(config)
    for k, (name, set_id) in enumerate(engine.get("compression", [])):
        spec = resolved(config, packings[name]) if name in packings else None
        where = f"config key 'engine_comparison.compression[{k}]'"
        if spec is None:
            problems.append(f"{where}: {name!r} is not one of the packings")
        elif spec["shape"] != "cylinder" or spec["packer"] != "gengeo":
            problems.append(f"{where}: {name!r} must be a GenGeo cylinder (ESyS reads its .geo)")
        if set_id not in known:
            problems.append(f"{where}: {set_id!r} is not a set of uniaxial_compression.sets (the YADE records "
                            "come from its rules)")
    for k, name in enumerate(engine.get("brazilian", [])):
        if name not in brazilian.runs(config):
            problems.append(f"config key 'engine_comparison.brazilian[{k}]': {name!r} is not one of brazilian.packings "
                            "(the YADE record comes from rule brazilian_run)")
        elif resolved(config, packings[name])["packer"] != "gengeo":
            problems.append(f"config key 'engine_comparison.brazilian[{k}]': {name!r} must be a GenGeo packing")
    stretch = engine.get("stretching") or {}
    if stretch.get("models"):
        models = stretching.models(config) if "stretching" in scenes else {}
        for m in stretch["models"]:
            if m not in models:
                problems.append(f"config key 'engine_comparison.stretching.models': {m!r} is not a model that "
                                "stretching.run_models runs")
        for v in stretch.get("velocities", []):
            if "stretching" in scenes and v not in stretching.velocities(config):
                problems.append(f"config key 'engine_comparison.stretching.velocities': {v} is not one of "
                                "stretching's calibration_velocity and velocities")
        if "stretching" in scenes and config["stretching"]["calibration_velocity"] not in stretch.get("velocities", []):
            problems.append("config key 'engine_comparison.stretching.velocities' must hold stretching.calibration_velocity "
                            "(the pull that gives macro E)")
    if engine.get("calving"):
        scenarios = calving.runs(config, every=True) if "calving" in config else []
        for k, scenario in enumerate(engine["calving"]):
            if scenario not in scenarios:
                problems.append(f"config key 'engine_comparison.calving[{k}]': {scenario!r} is not a scenario of the "
                                f"calving section (calving.heights_m x calving.overhangs_m: {scenarios})")
        if "calving" not in scenes:
            problems.append("config key 'engine_comparison.calving' needs the calving scene in `scenes` (the YADE "
                            "records come from rule calving_run)")
        else:
            ice = resolved(config, packings[config["calving"]["ice_packing"]])
            if ice["packer"] != "gengeo" or ice["shape"] != "box":
                problems.append("config key 'engine_comparison.calving': the calving ice packing "
                                f"{config['calving']['ice_packing']!r} must be a GenGeo box (ESyS reads its .geo; its "
                                "scene is 3-D)")
    compared = ({p for p, _ in engine.get("compression", [])} | set(engine.get("brazilian", []))
                | ({config["stretching"]["packing"]} if stretch.get("models") and "stretching" in config else set()))
    for k, name in enumerate((engine.get("scatter") or {}).get("packings", [])):
        if name not in compared:
            problems.append(f"config key 'engine_comparison.scatter.packings[{k}]': {name!r} is not a packing the "
                            f"comparison runs ESyS on (one of {sorted(compared)})")
    return problems


def calibrate_problems(config):
    """`snakemake calibrate` needs a calibration to run."""
    if config.get("calibration"):
        return []
    return ["config key 'calibration' names no calibration; give one, e.g. --configfile config/calibration_identify.yaml "
            "(README \"Calibration\")"]


def sample_size_problems(config):
    """Cross-key rules of the sample-size study: a set that exists, rmin <= rmax, GenGeo (ESyS reads the .geo)."""
    spec = config.get("sample_size") or {}
    problems = []
    sets = uniaxial_compression.parameter_sets(config, selected=False).index
    if spec.get("set_id") not in sets:
        problems.append(f"config key 'sample_size.set_id': {spec.get('set_id')!r} is not a set_id of "
                        f"uniaxial_compression.parameter_sets; set it to one of {list(sets)}")
    rmin, rmax = spec.get("radius_range", [1.0, 1.0])
    if not 0 < rmin <= rmax:
        problems.append(f"config key 'sample_size.radius_range': {[rmin, rmax]} must satisfy 0 < rmin <= rmax")
    unknown = sorted(set(spec.get("overrides") or {}) - set(uniaxial_compression.RUN_KEYS))
    if unknown:
        problems.append(f"config key 'sample_size.overrides': {unknown} are not compression run keys "
                        f"({', '.join(uniaxial_compression.RUN_KEYS)})")
    if "esys" in spec.get("engines", []) and not config.get("engine_comparison", {}).get("esys"):
        problems.append("config key 'engine_comparison.esys' is missing: sample_size's ESyS runs take its settings")
    return problems


def calving_cohesion_problems(config):
    """Cross-key rules of the cohesion search (plan/calving_cohesion.py): scenarios of the calving section, cohesions
    with distinct file labels (their ranges and uniqueness: config/schema.yaml)."""
    from plan import calving_cohesion

    return calving_cohesion.problems(config)


# The optional studies' rules, checked when one of their jobs (or target) is requested: target -> (its name, the check).
DEFERRED = {"ladder": ("the ladder (`snakemake ladder`)", ladder_problems),
            "radius_ratio": ("`snakemake radius_ratio`", radius_ratio_problems),
            "engine_comparison": ("`snakemake engine_comparison`", engine_problems),
            "calibrate": ("`snakemake calibrate`", calibrate_problems),
            "sample_size": ("`snakemake sample_size`", sample_size_problems),
            "calving_cohesion": ("`snakemake calving_cohesion`", calving_cohesion_problems)}


def require(study, config):
    """Raise ConfigError if the config does not fit the optional study's runs."""
    what, check = DEFERRED[study]
    problems = check(config)
    if problems:
        raise ConfigError(f"invalid configuration for {what}:\n  " + "\n  ".join(problems))
