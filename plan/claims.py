"""The claims across scenes (rules/claims.smk): every scene's claims table, the summary of all verdicts, what would
decide the undecided ones, and the further tiers whose verdicts stand beside this study's (config `claims`).
"""
import os

from plan.config import in_root, table


def tiers(config):
    """{tier name: its tables folder} of config claims.tiers (each a finished run of another config)."""
    return dict((config.get("claims") or {}).get("tiers") or {})


def tier_tables(config, prefix):
    """{tier name: that tier's <prefix>_claims.csv} for a scene's claims table (a missing one is named there)."""
    return {name: os.path.join(folder, f"{prefix}_claims.csv") for name, folder in tiers(config).items()}


def tier_inputs(config, prefix):
    """The tiers' tables of a scene that exist (inputs: a finished tier's table reruns ours when it changes)."""
    return [path for path in tier_tables(config, prefix).values() if os.path.exists(in_root(path))]


def tier_args(config, prefix):
    return " ".join(f"--tier {name}={path}" for name, path in tier_tables(config, prefix).items())


def _scenes():
    from plan.scenes import SCENES  # plan.scenes imports the scene modules, which import plan.config

    return SCENES


def scene_tables(config):
    """The claims tables of every enabled scene, in the study's order."""
    SCENES = _scenes()
    return [table(config, f"{m.PREFIX}_claims", "csv") for s, m in SCENES.items() if s in config["scenes"]]


def designs(config):
    SCENES = _scenes()
    return [table(config, f"{m.PREFIX}_claims_designs", "csv") for s, m in SCENES.items() if s in config["scenes"]]


def study_scale_configs(config):
    """The config files that price a design at the study's scale (claims.study_scale, over config/config.yaml)."""
    return list((config.get("claims") or {}).get("study_scale") or [])


def outputs(config):
    if not scene_tables(config):
        return []
    return [table(config, name, ext) for name in ("claims_summary", "claims_power") for ext in ("csv", "md")]


def problems(config):
    """A tier that is this run's own tables folder (its claims tables would be their own input), a study-scale file
    that does not exist."""
    out = []
    own = os.path.normpath(in_root(os.path.join(config["results_dir"], "tables")))
    for name, folder in tiers(config).items():
        if os.path.normpath(in_root(folder)) == own:
            out.append(f"config key 'claims.tiers.{name}': {folder!r} is this run's own tables folder; allowed is the "
                       "tables folder of another run (another results_dir)")
    for k, path in enumerate(study_scale_configs(config)):
        if not os.path.exists(in_root(path)):
            out.append(f"config key 'claims.study_scale[{k}]': {path!r} does not exist; allowed are config files "
                       "(paths relative to the workflow folder)")
    return out
