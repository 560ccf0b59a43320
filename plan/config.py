"""The config as the workflow sees it: loading (the merge Snakemake does), where files live, the error type.

Every plan function takes the merged config dict (Snakemake's `config`, or `load(...)` here) and nothing else:
paths in it are relative to the workflow's folder, ROOT.
"""
import copy
import os

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CONFIG = os.path.join(ROOT, "config", "config.yaml")
SCHEMA = os.path.join(ROOT, "config", "schema.yaml")


class ConfigError(ValueError):
    """A config value outside its allowed range (raised before any simulation starts)."""


def merged(base, update):
    """`base` updated by `update`, dictionaries merged key by key and everything else replaced (Snakemake's rule for
    --configfile over `configfile:`); neither argument is changed."""
    out = copy.deepcopy(base)
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def load(*configfiles, overrides=None):
    """config/config.yaml with each of `configfiles` merged over it in turn, then `overrides` (a dict, as --config)."""
    with open(DEFAULT_CONFIG) as f:
        config = yaml.safe_load(f)
    for path in configfiles:
        with open(path if os.path.isabs(path) else os.path.join(ROOT, path)) as f:
            config = merged(config, yaml.safe_load(f) or {})
    return merged(config, overrides or {})


def in_root(path):
    """A path of the config (relative to the workflow's folder) as an absolute path."""
    return path if os.path.isabs(path) else os.path.join(ROOT, path)


def enabled(config, scene):
    """Whether the default target builds `scene` (config key `scenes`)."""
    return scene in config["scenes"]


def results(config, *parts):
    """A path under results_dir, as the rules name it (relative to the workflow's folder unless results_dir is not)."""
    return "/".join((config["results_dir"],) + parts)


def table(config, name, ext):
    return results(config, "tables", f"{name}.{ext}")


def claims_tables(config, prefix):
    """A scene's claims table, its Markdown twin and its designs (analysis/claims/record.py write)."""
    return [table(config, f"{prefix}_claims", "csv"), table(config, f"{prefix}_claims", "md"),
            table(config, f"{prefix}_claims_designs", "csv")]


def figure(config, name):
    return results(config, "figures", f"{name}.png")


def study_reference_files(config, *names):
    """The study's own tables (CSV under reference_dir) that a table rule compares with."""
    return [os.path.join(config["reference_dir"], name) for name in names]


# Slurm's SIGTERM comes this long before a job's time limit (at most a quarter of its runtime): a run that
# checkpoints saves within a step (46 us per interaction, analysis/cost/checkpoint_times.csv: up to about 200 s for the
# paper's cylinder) and exits, and the job is resubmitted. Signalled at the limit itself, a run that ends in the seconds before slurmctld's next check
# is reported TIMEOUT although it wrote its record, and Snakemake deletes that record and reruns it from step 0.
SIGNAL_BEFORE_LIMIT_S = 300


def resources(config, rule):
    """Per-rule resources from the config (`resources.<rule>`), falling back to `resources.default`; on Slurm
    (slurm_extra) SIGTERM comes SIGNAL_BEFORE_LIMIT_S before the time limit unless the config's slurm_extra says."""
    out = dict(config["resources"]["default"])
    out.update(config["resources"].get(rule, {}))
    out.pop("retries", None)  # rule directives, not resources (`retries`, `threads`)
    out.pop("threads", None)
    if "runtime" in out:
        out.setdefault("slurm_extra", f"--signal=TERM@{min(SIGNAL_BEFORE_LIMIT_S, 60 * int(out['runtime']) // 4)}")
    return out


def threads(config, rule):
    """A YADE run's OpenMP threads: `resources.<rule>.threads`, else `resources.default.threads`, else `yade.threads`.

    One number reaches Snakemake (the job's threads), Slurm (--cpus-per-task, from the threads) and YADE (-j)."""
    for section in (config["resources"].get(rule, {}), config["resources"]["default"]):
        if "threads" in section:
            return int(section["threads"])
    return int(config["yade"]["threads"])


def retries(config, rule):
    """`resources.<rule>.retries`, or None: the profile's `retries` then applies (Snakemake's rule default)."""
    return config["resources"].get(rule, {}).get("retries")


def engine_model_params(config):
    """The DEM model every YADE run takes (`engine_model`, and with esys how ESyS's rule is applied), flat."""
    rule = config["esys_rule"]
    return {"engine_model": config["engine_model"], "esys_rule": rule["check"],
            "esys_rule_index_growth": rule["index_growth"], "esys_rule_index_growth_intact": rule["index_growth_intact"],
            "esys_rule_index_growth_near": rule["index_growth_near"], "esys_rule_near_steps": rule["near_steps"],
            "esys_rule_safety": rule["safety"], "esys_rule_margin": rule["margin"],
            "esys_rule_max_interval": rule["max_interval"]}


# What a table made from no engine run says in its engine_model column (packings, GenGeo counts, the settings audit).
NO_ENGINE = "none"


def table_provenance(config, engine=True):
    """What made a table under results/tables: the DEM model of the YADE runs it reads (`engine_model`; NO_ENGINE for
    a table made from no engine run, engine=False) and the packing tier of the config (`tier`). Every table carries
    both as columns (analysis/tables.py write_table), and a table script refuses a record of another model."""
    return {"engine_model": config["engine_model"] if engine else NO_ENGINE, "tier": config["tier"]}
