"""The seed scatter behind the verdicts (rules/uncertainty.smk, `snakemake uncertainty`, part of the default target):
runs of the default study repeated on GenGeo packings of other seeds, the scatter between realizations that every
claim's uncertainty is made of (analysis/uncertainty.py, analysis/claim_stats.py).

A case is a run id of its scene (a compression set, a Brazilian disc's packing, a stretching run, a calving
scenario); each seed of `uncertainty.seeds` repacks the scene's packing(s) with that seed, everything else equal.
Calving repacks the ice only (the water is the default study's settled tank: a new tank costs its own settling).

A study of one's own (its own parameter sets, discs, models or scenarios) with no `uncertainty:` block of its own
inherits config.yaml's, which names the study's runs: those of them this config does not run are left out, and where
none of a scene's is left the scatter takes a default case of the config's own runs and says so (`notes`, printed
when the config is checked). An `uncertainty:` block that names runs of the config is taken as it is.
"""
import functools

from plan.config import enabled, load, results, table


def section(config):
    return config.get("uncertainty") or {}


def seeds(config):
    return [int(s) for s in section(config).get("seeds", [])]


def scenes(config):
    from plan.scenes import SCENES

    if not seeds(config):
        return []
    return [s for s in SCENES if enabled(config, s) and cases(config, s)]


def cases(config, scene):
    """The scene's cases: those the section names, the study's runs this config does not run left out (`_resolved`)."""
    return _resolved(config, scene)[0]


@functools.lru_cache(maxsize=None)
def _study_runs(scene):
    """The runs of config.yaml's study: what the shipped configs' `uncertainty:` blocks name."""
    from plan.scenes import SCENES

    return tuple(SCENES[scene].runs(load(), every=True))


def default_case(config, scene):
    """The case of a study of one's own whose `uncertainty:` block names none of its runs: the middle one of the
    scene's runs, in the config's order (one's own CSV's rows, discs, models, scenarios). The other cases take the
    scene's pooled relative scatter (analysis/uncertainty.py); the middle of a sweep stands for its range better than
    an end of it, and a list of one or two gives its first."""
    from plan.scenes import SCENES

    runs = SCENES[scene].runs(config)
    return runs[(len(runs) - 1) // 2] if runs else None


def _resolved(config, scene):
    """(cases, note): the cases the section names, less the study's runs this config does not run (a block inherited
    from config.yaml by a study of one's own); where that leaves none, the default case. `note` says what was done
    (None when the section is taken as it is). A name that is no run of the study nor of the config stays: `problems`
    refuses it."""
    from plan.scenes import SCENES

    named = [str(c) for c in section(config).get(scene, [])]
    runs = SCENES[scene].runs(config)
    inherited = [c for c in named if c not in runs and c in _study_runs(scene)]
    if not inherited:
        return named, None
    kept = [c for c in named if c not in inherited]
    where = (f"config key 'uncertainty.{scene}' names {', '.join(inherited)}: the study's runs (config.yaml), "
             f"which this config does not run")
    choose = f"'uncertainty.{scene}: [...]' names others, [] none"
    if kept:
        return kept, f"seed scatter of {scene}: {where}; it takes {', '.join(kept)} only ({choose})"
    case = default_case(config, scene)
    if case is None:
        return [], f"seed scatter of {scene}: {where}, and this config runs none: no seed scatter"
    which = "its only run" if len(runs) == 1 else f"the middle one of its {len(runs)} runs, in their order"
    return [case], f"seed scatter of {scene}: {where}; it takes {case} instead, {which} ({choose})"


def notes(config):
    """What the seed scatter took in place of the section's cases (see `_resolved`), one line a scene."""
    from plan.scenes import SCENES

    if not seeds(config):
        return []
    out = [_resolved(config, s)[1] for s in SCENES if enabled(config, s)]
    return [note for note in out if note]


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
