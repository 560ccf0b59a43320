"""GrainLearning's side of a calibration, one iteration at a time (runs in .venv-gl: GrainLearning 2.0.5, numpy < 2).

    .venv-gl/bin/python -m analysis.calibration_gl propose --spec SPEC.json --batch iter0 --out samples.csv
    .venv-gl/bin/python -m analysis.calibration_gl propose --spec SPEC.json --batch iter1 \\
        --weights iter0/weights.csv --state iter0/state.json --out samples.csv
    .venv-gl/bin/python -m analysis.calibration_gl update --spec SPEC.json --batch iter0 --outputs iter0/outputs.csv \\
        --targets targets.csv [--previous-state ...] --weights-out iter0/weights.csv --state-out iter0/state.json

Each call is one step of GrainLearning's own loop (BayesianCalibration.run_one_iteration), with its state in files
instead of in memory, so that Snakemake can run the model evaluations between the steps (rules/calibration.smk):
- propose iter0: `IterativeBayesianFilter.initialize` (Halton sequence over the priors, `generate_params_qmc`);
- update iterK: `IterativeBayesianFilter.run_inference` on the iteration's samples and the scenes' macro values
  (`SMC`: sigma chosen so that the effective sample size is `ess_target`, bounded above by the previous iteration's
  sigma, as GrainLearning carries `system.sigma_max` from one iteration to the next);
- propose iterK (K > 0): `GaussianMixtureModel.regenerate_params` trained on iteration K-1's weighted samples
  (`random_state` = seed + K, so a proposal is reproducible and a resumed calibration proposes the same samples).
Stop rule (GrainLearning's own, `BayesianCalibration.run_one_iteration`): stop when sigma < sigma_tol, counted only when
the most probable sample lies within MATCH = 2 stated uncertainties of every target (see MATCH). Here sigma_tol is
the level at which GrainLearning's likelihood covariance equals the targets' stated uncertainties: GrainLearning's
covariance is sigma x w_i / geomean(w) x target_i^2 with w_i = (u_i / target_i)^2 (`inv_obs_weight`), so at
sigma = geomean(w) it is diag(u_i^2). Below it the ensemble resolves the targets better than they are known, and the
posterior is computed at sigma_tol, i.e. with the stated uncertainties (GrainLearning's own clamp). Optionally also
stop when no posterior mean moved by more than `posterior_change_tol` x its prior range. The iteration limit is
applied by the workflow (rules/common.smk, calibration_iterations), so raising it resumes a finished calibration.
A sample without a value (refused by the pre-flight, unstable, or a compression run that did not fail while the
peak stress is a target) has weight 0: its simulated values are set 1e6 target-uncertainties away.
"""
import argparse
import json
import math
import sys
from importlib.metadata import version

import numpy as np
import pandas as pd
from grainlearning.dynamic_systems import DynamicSystem
from grainlearning.iterative_bayesian_filter import IterativeBayesianFilter
from grainlearning.sampling import GaussianMixtureModel, generate_params_qmc

from plan.calibration_spec import calibrated

FAR = 1.0e6  # a valueless sample's distance from the target, in target uncertainties
# The sigma rule counts only if the most probable sample is within MATCH stated uncertainties of every target: sigma
# also falls below sigma_tol when every sample misses the targets by far and one of them takes all the weight (the
# effective sample size cannot reach its target then); GrainLearning 2.0.5 does not tell the two apart.
MATCH = 2.0


def batch_index(batch):
    if not batch.startswith("iter") or not batch[4:].isdigit():
        raise SystemExit(f"batch {batch!r}: GrainLearning's steps take iter<k> batches")
    return int(batch[4:])


def sample_names(n):
    width = len(str(n - 1))
    return [f"s{i:0{width}d}" for i in range(n)]


def system_of(spec, param_data=None, obs=None, rel_var=None, sigma_max=1.0e6, num_samples_max=None):
    names = calibrated(spec)
    obs = np.ones((1, 1)) if obs is None else obs
    system = DynamicSystem(
        obs_data=obs, num_samples=spec["samples"], param_names=names,
        param_min=[float(spec["parameters"][p]["min"]) for p in names],
        param_max=[float(spec["parameters"][p]["max"]) for p in names],
        inv_obs_weight=None if rel_var is None else list(rel_var),
        sigma_max=sigma_max, sigma_tol=float(np.exp(np.mean(np.log(rel_var)))) if rel_var is not None else 1e-3)
    if param_data is not None:
        system.param_data = np.asarray(param_data, float)
        system.num_samples = system.param_data.shape[0]
    if num_samples_max is not None:
        system.num_samples_max = int(num_samples_max)
    return system


def gmm_of(spec, k):
    return GaussianMixtureModel.from_dict({"max_num_components": spec["gmm_components"], "random_state": spec["seed"] + k})


def propose(spec, batch, weights_path=None, state_path=None):
    """Parameter samples of iteration `batch` (a DataFrame: sample, iteration, one column per calibrated parameter)."""
    k = batch_index(batch)
    names = calibrated(spec)
    if k == 0:
        system = system_of(spec)
        ibf = IterativeBayesianFilter.from_dict({"Bayes_filter": {"ess_target": spec["ess_target"]},
                                                 "sampling": {"max_num_components": spec["gmm_components"]}})
        ibf.initialize(system)  # Halton sequence over [min, max] (GrainLearning's initial_sampling default)
        params, how = ibf.param_data_list[-1], "Halton sequence over the priors (IterativeBayesianFilter.initialize)"
        num_samples_max = system.num_samples_max
    else:
        if weights_path is None or state_path is None:
            raise SystemExit(f"{batch}: propose needs --weights and --state of iter{k - 1}")
        state = json.load(open(state_path))
        if state["stop"]:
            raise SystemExit(f"{batch}: iteration {k - 1} met the stop rule ({state['stop_reason']}); nothing to propose")
        previous = pd.read_csv(weights_path)
        system = system_of(spec, previous[names].to_numpy(), num_samples_max=state["num_samples_max"])
        system.num_samples = spec["samples"]
        weight = previous.weight.to_numpy()
        copies = np.floor(10 * len(weight) * weight).astype(int)  # GaussianMixtureModel.expand_and_normalize_weighted_samples
        kept = previous[names].to_numpy()[copies > 0]
        if len(kept) < 2 or np.any(np.ptp(kept, axis=0) == 0):
            raise SystemExit(f"{batch}: iteration {k - 1} puts its weight on fewer than two distinct samples; "
                             "GrainLearning's mixture model cannot be trained (raise samples or ess_target)")
        if len(previous) != spec["samples"]:
            raise SystemExit(f"{batch}: iter{k - 1} has {len(previous)} samples, the config {spec['samples']}")
        params = gmm_of(spec, k).regenerate_params(weight, system)
        how = (f"GaussianMixtureModel.regenerate_params on iter{k - 1}'s weighted samples (max_num_components "
               f"{spec['gmm_components']}, random_state {spec['seed'] + k})")
        num_samples_max = system.num_samples_max
    frame = pd.DataFrame(np.asarray(params, float), columns=names)
    frame.insert(0, "iteration", k)
    frame.insert(0, "sample", sample_names(len(frame)))
    frame["proposed_by"] = how
    frame["grainlearning_version"] = version("grainlearning")
    frame["num_samples_max"] = num_samples_max
    return frame


def update(spec, batch, outputs_path, targets_path, previous_state_path=None):
    """GrainLearning's inference on one iteration: (weights DataFrame, state dict)."""
    k = batch_index(batch)
    names = calibrated(spec)
    outputs = pd.read_csv(outputs_path)
    targets = pd.read_csv(targets_path)
    obs = targets.value.to_numpy(float)
    rel_var = (targets.uncertainty.to_numpy(float) / obs) ** 2
    previous = json.load(open(previous_state_path)) if previous_state_path else None
    # GrainLearning sees every target divided by its value (obs = 1): its covariance scales with obs^2, so the
    # normalized likelihoods are the same, and a small sigma no longer gives scipy's multivariate normal a covariance
    # too ill-conditioned to accept (macro E ~ 1e10 Pa beside macro nu ~ 0.2)
    system = system_of(spec, outputs[names].to_numpy(), np.ones((len(obs), 1)), rel_var,
                       sigma_max=previous["sigma"] if previous else 1.0e6)
    valid = outputs.valid.astype(bool).to_numpy()
    if not valid.any():
        raise SystemExit(f"{batch}: no sample has a value for every target ({outputs.status.value_counts().to_dict()}); "
                         "widen or move the priors")
    sim = np.empty((len(outputs), len(obs), 1))
    for j, target in enumerate(targets.target):
        column = outputs[target].to_numpy(float)
        sim[:, j, 0] = np.where(valid, column, obs[j] + FAR * targets.uncertainty.iloc[j])
    system.set_sim_data(sim / obs[None, :, None])
    ibf = IterativeBayesianFilter.from_dict({"Bayes_filter": {"ess_target": spec["ess_target"]},
                                             "sampling": {"max_num_components": spec["gmm_components"]}})
    ibf.run_inference(system)
    weight = np.asarray(ibf.posterior, float)
    ess = float(ibf.Bayes_filter.ess[-1, 0])
    mean = weight @ system.param_data
    std = np.sqrt(weight @ (system.param_data - mean) ** 2)
    sigma, sigma_tol = float(np.ravel(system.sigma_max)[0]), float(system.sigma_tol)
    # the most probable sample's distance from every target, in stated uncertainties
    best = int(np.argmax(weight))
    z = np.abs(sim[best, :, 0] - obs) / targets.uncertainty.to_numpy(float)
    best_within = bool(valid[best] and np.all(z <= MATCH))
    reasons = []
    if sigma < sigma_tol and best_within:
        reasons.append(f"sigma {sigma:.4g} < sigma_tol {sigma_tol:.4g} (GrainLearning's normalized-sigma rule; "
                       f"sigma_tol: the targets' stated uncertainties) and the most probable sample within {MATCH:g} "
                       "uncertainties of every target")
    change = None
    if previous is not None:
        ranges = np.array([spec["parameters"][p]["max"] - spec["parameters"][p]["min"] for p in names], float)
        change = float(np.max(np.abs(mean - np.array([previous["mean"][p] for p in names])) / ranges))
        tol = spec.get("posterior_change_tol")
        if tol is not None and change < tol:
            reasons.append(f"posterior means moved by at most {change:.3g} of their prior ranges < {tol}")
    frame = outputs.copy()
    frame["weight"] = weight
    frame["iteration"] = k
    state = {
        "iteration": k, "batch": batch, "stop": bool(reasons), "stop_reason": "; ".join(reasons),
        "sigma": sigma, "sigma_tol": sigma_tol, "ess": ess, "ess_target": spec["ess_target"],
        "mean": dict(zip(names, map(float, mean))), "std": dict(zip(names, map(float, std))),
        "mean_change_over_range": change, "samples": int(len(outputs)), "valid_samples": int(valid.sum()),
        "most_probable_sample": str(outputs["sample"].iloc[best]),
        "most_probable_distance_in_uncertainties": dict(zip(targets.target, map(float, z))),
        "most_probable_within": best_within, "match_uncertainties": MATCH,
        "num_samples_max": int(outputs.num_samples_max.iloc[0]) if "num_samples_max" in outputs else spec["samples"],
        "grainlearning_version": version("grainlearning"), "numpy_version": np.__version__,
        "likelihood": "GrainLearning SMC: multivariate normal, covariance sigma x diag(w_i/geomean(w)) x target_i^2, "
                      "w_i = (uncertainty_i/target_i)^2",
    }
    return frame, state


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("propose")
    p.add_argument("--spec", required=True, help="JSON (string or file): parameters, samples, seed, gmm_components")
    p.add_argument("--batch", required=True)
    p.add_argument("--weights")
    p.add_argument("--state")
    p.add_argument("--out", required=True)
    u = sub.add_parser("update")
    u.add_argument("--spec", required=True)
    u.add_argument("--batch", required=True)
    u.add_argument("--outputs", required=True)
    u.add_argument("--targets", required=True)
    u.add_argument("--previous-state")
    u.add_argument("--weights-out", required=True)
    u.add_argument("--state-out", required=True)
    args = parser.parse_args(argv)
    text = args.spec
    spec = json.loads(open(text).read() if not text.lstrip().startswith("{") else text)
    if args.command == "propose":
        frame = propose(spec, args.batch, args.weights, args.state)
        frame.to_csv(args.out, index=False)
        print(f"{args.batch}: {len(frame)} samples ({frame.proposed_by.iloc[0]})")
    else:
        frame, state = update(spec, args.batch, args.outputs, args.targets, args.previous_state)
        frame.to_csv(args.weights_out, index=False)
        with open(args.state_out, "w") as f:
            json.dump(state, f, indent=1, sort_keys=True)
        print(f"{args.batch}: sigma {state['sigma']:.4g} (tol {state['sigma_tol']:.4g}), ESS {state['ess']:.3f}, "
              f"mean {state['mean']}, stop: {state['stop']} {state['stop_reason']}")


if __name__ == "__main__":
    sys.exit(main())
