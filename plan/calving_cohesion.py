"""The ice cohesion from the study's three design goals (rules/calving_cohesion.smk, `snakemake
calving_cohesion`, not in the default target; docs/calving_cohesion.md): the calving scenarios `scenarios` of the
default study, each at every cohesion of `cohesions_Pa`, everything else the scenario's own (plan.calving.run_params)
except that a run stops `after_impact_s` after the impact. analysis/calving_cohesion.py reads the goals off the records
and chooses the cohesion that config `calving.ice.cohesion_Pa` takes.

A run's id is `<scenario>_C<cohesion as %g>`, e.g. h5_L10_C1e+06.
"""
from plan import calving
from plan.config import enabled, results, table

NAME = "calving_cohesion"


def section(config):
    return config.get(NAME) or {}


def scenarios(config):
    return [str(s) for s in section(config).get("scenarios", [])]


def cohesions(config):
    return [float(c) for c in section(config).get("cohesions_Pa", [])]


def label(cohesion):
    return f"{cohesion:g}"


def run_id(scenario, cohesion):
    return f"{scenario}_C{label(cohesion)}"


def runs(config):
    """Run id -> (scenario, cohesion in Pa), scenario by scenario, cohesions in the config's order."""
    return {run_id(s, c): (s, c) for s in scenarios(config) for c in cohesions(config)}


def run_params(config, scenario, cohesion):
    """The scenario's own parameters with the ice's cohesion and the time after impact replaced."""
    params = calving.run_params(config, scenario)
    params["ice"] = dict(params["ice"], cohesion_Pa=float(cohesion))
    params["after_impact_s"] = section(config)["after_impact_s"]
    params["calving_cohesion_case"] = run_id(scenario, cohesion)
    return params


def params_of(config, scenario, cohesion_label):
    """run_params of a record's wildcards (the cohesion as its %g label, which names one value of the grid)."""
    return run_params(config, *runs(config)[run_id(scenario, float(cohesion_label))])


def record(config, scenario, cohesion):
    return results(config, "runs", NAME, f"{run_id(scenario, cohesion)}.h5")


def records(config):
    return [record(config, s, c) for s, c in runs(config).values()]


def outputs(config):
    return [table(config, NAME, ext) for ext in ("csv", "md")] if runs(config) else []


def problems(config):
    """Config errors of the section (plan.checks, when `snakemake calving_cohesion` or one of its jobs is asked for):
    every scenario is a run of the config's calving section, cohesions are told apart by their file labels."""
    if not section(config):
        return [f"config key '{NAME}' is missing: `snakemake {NAME}` needs scenarios, cohesions_Pa and after_impact_s "
                "(config/config.yaml, docs/calving_cohesion.md)"]
    out = []
    known = calving.runs(config)
    if not enabled(config, calving.NAME):
        out.append(f"config key '{NAME}.scenarios': the calving scene is not in scenes {config.get('scenes')}; the "
                   "search runs the calving scene's scenarios (add calving to scenes)")
    for s in scenarios(config):
        if known and s not in known:
            out.append(f"config key '{NAME}.scenarios': {s!r} is not a scenario of the calving section "
                       f"(allowed: {', '.join(known)})")
    labels = [label(c) for c in cohesions(config)]
    clash = sorted({x for x in labels if labels.count(x) > 1})
    if clash:
        out.append(f"config key '{NAME}.cohesions_Pa': values that print alike as %g ({', '.join(clash)}) would share "
                   "a record; allowed: values that differ in their first 6 significant digits")
    return out
