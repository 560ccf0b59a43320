"""Calibration (rules/calibration.smk, docs/calibration.md): micro parameters from target macro values.

Per calibration <name> and batch (iter0, iter1, ..., truth, verify) the files live in results/calibration/<name>/<batch>/:
samples.csv (GrainLearning's proposal after the pre-flight; checkpoint), runs/<scene>/<sample>.h5 (the scenes' own
rules), outputs.csv (the macro values), weights.csv and state.json (GrainLearning's update; checkpoint). Only the
lookups of Snakemake's checkpoints (a batch's samples.csv, an iteration's state.json) stay in rules/common.smk.
"""
import json
import os

import pandas as pd

from plan import brazilian, uniaxial_compression
from plan.calibration_spec import calibrated, resolved, scenes_of
from plan.config import figure, in_root, results, table

SCENE_PACKING_KEYS = {"uniaxial_compression": "compression_packing", "brazilian": "brazilian_packing"}


def folder(config, name, *parts):
    return results(config, "calibration", name, *parts)


def calibrations(config):
    return {name: resolved(spec) for name, spec in (config.get("calibration") or {}).items()}


def grainlearning_python(config):
    return in_root(config["grainlearning"]["python"])


def packing_name(config, name, scene):
    default = (config["uniaxial_compression"]["packing"] if scene == "uniaxial_compression"
               else config["brazilian"]["packings"][0])
    return calibrations(config)[name].get(SCENE_PACKING_KEYS[scene], default)


def truth(config, name):
    """SI material of the calibration's truth set (identifiability check), or None."""
    spec = calibrations(config)[name]
    if not spec.get("truth"):
        return None
    return uniaxial_compression.set_material(config, spec["truth"]["set"])


def spec(config, name):
    """Everything the calibration's steps need (the steps get the parts they use)."""
    out = dict(calibrations(config)[name], name=name)
    truth_ = truth(config, name)
    fixed = {k: v for k, v in (truth_ or {}).items() if k not in calibrated(out)}
    fixed.update(out["fixed"])
    out["fixed"] = fixed
    if truth_:
        out["truth_material"] = truth_
    scenes = {}
    for scene in scenes_of(out):
        packing = packing_name(config, name, scene)
        scenes[scene] = {"packing": packing, "radius_range": config["packings"][packing]["radius_range"],
                         "dt_fraction": config[scene]["dt_fraction"],
                         "allow_dt_above_bound": config[scene]["allow_dt_above_bound"]}
    out["scenes"] = scenes
    return out


def step_spec(config, name, keys):
    """The spec's `keys` only (what a step uses, so that changing, e.g., the iteration limit reruns no proposal)."""
    full = spec(config, name)
    return {k: full[k] for k in ("name", "parameters") + tuple(keys) if k in full}


def iteration(batch):
    return int(batch[4:]) if batch.startswith("iter") and batch[4:].isdigit() else None


def propose_inputs(config, name, batch):
    k = iteration(batch)
    if k is None or k == 0:
        return {}
    previous = folder(config, name, f"iter{k - 1}")
    return {"weights": f"{previous}/weights.csv", "state": f"{previous}/state.json"}


def run_material(config, name, batch, sample):
    """SI material of one calibration run: the truth set, or the sample's row of its batch's samples.csv."""
    if batch == "truth":
        return truth(config, name)
    path = folder(config, name, batch, "samples.csv")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: the run's samples are not proposed yet")
    row = pd.read_csv(path).set_index("sample").loc[sample]
    return {k: float(row[k]) for k in ("density", "young_Pa", "poisson", "cohesion_Pa", "tan_angle")}


def _sample_keys(name, batch, sample):
    return {"calibration": name, "calibration_batch": batch, "calibration_sample": sample}


def uniaxial_params(config, name, batch, sample):
    """The compression scene's own run parameters with the sample's micro parameters (SI)."""
    packing = packing_name(config, name, "uniaxial_compression")
    params = uniaxial_compression.run_params(config, f"{name}_{batch}_{sample}",
                                             material=run_material(config, name, batch, sample), packing=packing)
    params.update(_sample_keys(name, batch, sample))
    return params


def brazilian_params(config, name, batch, sample):
    """The Brazilian scene's own run parameters on the calibration's disc with the sample's micro parameters."""
    disc = packing_name(config, name, "brazilian")
    params = brazilian.run_params(config, disc)
    params.update(run_material(config, name, batch, sample))
    params.update({"run_id": f"{name}_{batch}_{sample}", "packing_name": disc, **_sample_keys(name, batch, sample)})
    return params


def records(config, name, batch, samples_table=None):
    """Records of a batch's runs: every scene the targets need, for every sample the pre-flight passed."""
    if batch == "truth":
        samples = ["truth"]
    else:
        table_ = pd.read_csv(samples_table)
        samples = list(table_["sample"][table_.preflight == "ok"])
    return [folder(config, name, batch, "runs", scene, f"{sample}.h5")
            for sample in samples for scene in scenes_of(calibrations(config)[name])]


def targets_inputs(config, name):
    return {"truth": folder(config, name, "truth", "outputs.csv")} if calibrations(config)[name].get("truth") else {}


def update_inputs(config, name, batch):
    k = iteration(batch)
    inputs = {"outputs": folder(config, name, batch, "outputs.csv"), "targets": folder(config, name, "targets.csv")}
    if k:
        inputs["previous_state"] = folder(config, name, f"iter{k - 1}", "state.json")
    return inputs


def iterations_until_stop(config, name, state_file):
    """Iterations 0..K of a calibration, K the first whose GrainLearning update met the stop rule (its state.json) or
    the last of `max_iterations`. `state_file(k)` gives iteration k's state.json once its update ran (in the workflow:
    Snakemake's checkpoint, which postpones the planning of what follows until then)."""
    ks = []
    for k in range(calibrations(config)[name]["max_iterations"]):
        ks.append(k)
        with open(state_file(k)) as f:
            if json.load(f)["stop"]:
                break
    return ks


def posterior_inputs(config, name, iterations):
    return {"targets": folder(config, name, "targets.csv"),
            "weights": [folder(config, name, f"iter{k}", "weights.csv") for k in iterations],
            "states": [folder(config, name, f"iter{k}", "state.json") for k in iterations]}


def table_inputs(config, name):
    return {"targets": folder(config, name, "targets.csv"), "posterior": folder(config, name, "posterior.csv"),
            "iterations": folder(config, name, "iterations.csv"), "verify": folder(config, name, "verify", "outputs.csv")}


def outputs(config):
    out = []
    for name in calibrations(config):
        out += [table(config, f"calibration_{name}", "csv"), table(config, f"calibration_{name}", "md"),
                folder(config, name, "iterations.csv"), folder(config, name, "posterior.csv"),
                figure(config, f"calibration_{name}")]
    return out
