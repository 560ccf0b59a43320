"""The seed scatter behind the verdicts (rules/uncertainty.smk, `snakemake uncertainty`, part of the default target):
runs of the default study repeated on GenGeo packings of other seeds, the scatter between realizations that every
claim's uncertainty is made of (analysis/uncertainty.py, analysis/claim_stats.py).

A case is a run id of its scene (a compression set, a Brazilian disc's packing, a stretching run, a calving
scenario); each seed of `uncertainty.seeds` repacks the scene's packing(s) with that seed, everything else equal.
Calving repacks the ice only (the water is the default study's settled tank: a new tank costs its own settling).
"""
from plan.config import enabled, results, table


def section(config):
    return config.get("uncertainty") or {}


def seeds(config):
    return [int(s) for s in section(config).get("seeds", [])]


def scenes(config):
    from plan.scenes import SCENES

    if not seeds(config):
        return []
    return [s for s in SCENES if section(config).get(s) and enabled(config, s)]


def cases(config, scene):
    return [str(c) for c in section(config).get(scene, [])]


def packing_name(config, scene, case):
    """The config packing a case repacks."""
    if scene == "brazilian":
        return case
    if scene == "calving":
        return config["calving"]["ice_packing"]
    return config[scene]["packing"]


def packing_spec(config, scene, case, seed):
    from plan.ladder import packing_spec as scaled

    return scaled(config, packing_name(config, scene, case), 1.0, seed)


def packing_specs(config):
    return [packing_spec(config, scene, case, seed)
            for scene in scenes(config) for case in cases(config, scene) for seed in seeds(config)]


def packing_file(config, scene, case, seed):
    from plan.packings import spec_file

    return spec_file(config, packing_spec(config, scene, case, seed))


def run_params(config, scene, case, seed):
    """The default run's own parameters on the packing of another seed."""
    from plan.scenes import SCENES

    params = SCENES[scene].run_params(config, case)
    params.update({"seed": seed, "uncertainty_case": case})
    return params


def record(config, scene, case, seed):
    return results(config, "runs", "uncertainty", scene, f"{case}_s{seed}.h5")


def runs(config):
    """[scene, case, seed, record] of every record the scatter reads: the default study's own (the config's seed) and
    the other seeds'."""
    from plan.scenes import SCENES

    out = []
    for scene in scenes(config):
        for case in cases(config, scene):
            own = config["packings"][packing_name(config, scene, case)]["seed"]
            out.append([scene, case, int(own), SCENES[scene].record(config, case)])
            out += [[scene, case, seed, record(config, scene, case, seed)] for seed in seeds(config)]
    return out


def records(config):
    return [path for *_, path in runs(config)]


def outputs(config):
    return [table(config, "seed_scatter", ext) for ext in ("csv", "md")] if scenes(config) else []


def problems(config):
    """Config errors of the section (plan.checks): every case must be a run of its scene's default study."""
    from plan.scenes import SCENES

    out, own = [], set()
    for scene in scenes(config):
        known = SCENES[scene].runs(config)
        for case in cases(config, scene):
            if case not in known:
                out.append(f"config key 'uncertainty.{scene}': {case!r} is not a run of the {scene} scene "
                           f"(allowed: {', '.join(known)}; config.yaml names the study's runs: a study of one's own "
                           f"names its own, or [] for none)")
            else:
                own.add(config["packings"][packing_name(config, scene, case)]["seed"])
    clash = sorted(own & set(seeds(config)))
    if clash:
        out.append(f"config key 'uncertainty.seeds': seed(s) {clash} are the default packings' own; allowed: others")
    return out
