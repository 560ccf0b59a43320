"""Error against run time (rules/ladder.smk, `snakemake ladder`): one base run per scene, varied along three axes
(particle size, dt fraction, loading rate) one at a time, plus the finest rung of all three at once (the
reference) and the base rung on packings of other seeds (the scatter between realizations).
"""
import hashlib
import os

from plan.config import figure, results, table
from plan.packings import resolved, spec_file


def spec(config, scene):
    return (config.get("ladder") or {})[scene]


def scenes(config):
    from plan.scenes import SCENES

    return [s for s in (config.get("ladder") or {}).get("scenes", []) if s in SCENES and s in config["scenes"]]


def rung_id(scale, dt_fraction, rate, seed=None):
    rung = f"r{scale:g}_dt{dt_fraction:g}_v{rate:g}"
    return rung if seed is None else f"{rung}_s{seed}"


def base(config, scene):
    """(radius scale, dt fraction, rate factor) of the scene's base rung: the default config's run."""
    return 1.0, float(config[scene]["dt_fraction"]), 1.0


def rungs(config, scene):
    """Rung id -> (radius scale, dt fraction, rate factor, packing seed or None for the config's own)."""
    s = spec(config, scene)
    b = base(config, scene)
    out = {}
    for axis, values in enumerate((s["radius_scales"], s["dt_fractions"], s["rate_factors"])):
        for value in values:
            rung = list(b)
            rung[axis] = float(value)
            out[rung_id(*rung)] = tuple(rung) + (None,)
    finest = (min(s["radius_scales"]), min(s["dt_fractions"]), min(s["rate_factors"]))
    out[rung_id(*finest)] = finest + (None,)
    for seed in s.get("seeds", []):
        out[rung_id(*b, seed)] = b + (int(seed),)
    return out


def reference_rung(config, scene):
    s = spec(config, scene)
    return rung_id(min(s["radius_scales"]), min(s["dt_fractions"]), min(s["rate_factors"]))


def base_packings(config, scene):
    """Config names of the packings a ladder scene scales (a Brazilian run names its own packing)."""
    from plan.scenes import SCENES

    return [spec(config, scene)["run"]] if scene == "brazilian" else SCENES[scene].packings(config)


def packing_spec(config, name, scale, seed=None):
    """The packing `name` with every radius times `scale` (and another seed); packer and its settings kept."""
    out = resolved(config, config["packings"][name])
    out["radius_range"] = [r * scale for r in out["radius_range"]]
    if seed is not None:
        out["seed"] = seed
    return out


def packing_specs(config):
    """The rungs' packings (rule `packing` makes them like the config's own)."""
    out = []
    for scene in scenes(config):
        for name in base_packings(config, scene):
            if name not in config["packings"]:
                continue  # a base run that is no packing: checks.ladder_problems says so if a ladder job is requested
            for scale, _, _, seed in rungs(config, scene).values():
                out.append(packing_spec(config, name, scale, seed))
    return out


def packing_file(config, scene, rung, which=0):
    """The packing of a rung (`which` indexes base_packings)."""
    scale, _, _, seed = rungs(config, scene)[rung]
    return spec_file(config, packing_spec(config, base_packings(config, scene)[which], scale, seed))


def water_settled(config, rung):
    from plan import calving

    scale, _, _, seed = rungs(config, "calving")[rung]
    if scale == 1.0 and seed is None:
        return calving.water_settled(config)  # the default study's own settled water
    water = packing_spec(config, config["calving"]["water_packing"], scale, seed)
    return calving.water_settled_file(config, water, folder="packings/ladder")


def run_params(config, scene, rung):
    """The base run's own parameters with the rung's radius scale, dt fraction, rate and seed."""
    from plan.scenes import SCENES

    scale, dt_fraction, rate, seed = rungs(config, scene)[rung]
    params = SCENES[scene].ladder_params(config, spec(config, scene)["run"], scale, rate)
    params.update(spec(config, scene).get("overrides", {}))
    params.update({"dt_fraction": dt_fraction, "ladder_rung": rung, "ladder_radius_scale": scale,
                   "ladder_rate_factor": rate})
    if seed is not None:
        params["seed"] = seed
    return params


def analysis_params(config):
    """What analysis/error_vs_runtime.py needs per scene besides the records."""
    out = {}
    for scene in scenes(config):
        out[scene] = {"reference": reference_rung(config, scene), "base": rung_id(*base(config, scene)),
                      "tolerance": config["ladder"]["tolerance"]}
        if scene == "stretching":
            out[scene]["young_fit"] = config["stretching"]["young_fit"]
    return out


def records(config, scene):
    return [results(config, "runs", "ladder", scene, f"{rung}.h5") for rung in rungs(config, scene)]


def benchmarks(config, scene):
    return [results(config, "benchmarks", "ladder", scene, f"{rung}.tsv") for rung in rungs(config, scene)]


def outputs(config):
    if not scenes(config):
        return []
    return ([table(config, name, ext) for name in ("error_vs_runtime", "error_vs_runtime_cheapest") for ext in ("csv", "md")]
            + [figure(config, f"error_vs_runtime_{scene}") for scene in scenes(config)])


def table_on_disk(config):
    """The error-against-run-time table as `snakemake ladder` left it on disk, or '' (none made yet, or no ladder):
    the table scripts whose claims carry the ladder's resolution error read it. Not an input of theirs, so that the
    default target never runs the ladder; `table_digest` makes a rerun ladder rerun them."""
    path = outputs(config)[0] if outputs(config) else ""
    return path if path and os.path.exists(path) else ""


def table_digest(config):
    """The content hash of `table_on_disk` ('' without one): a param of the tables that read it."""
    path = table_on_disk(config)
    if not path:
        return ""
    with open(path, "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()[:12]
