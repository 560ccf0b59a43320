"""The records' side of a calibration (workflow venv): pre-flight, macro values, targets, posterior, figure, table.

    python -m analysis.calibration preflight --spec SPEC --proposed P.csv --out samples.csv
    python -m analysis.calibration collect --spec SPEC [--samples samples.csv] --records R.h5 ... --out outputs.csv
    python -m analysis.calibration targets --spec SPEC [--truth truth/outputs.csv] --out targets.csv
    python -m analysis.calibration posterior --spec SPEC --targets T --weights W ... --states S ... \\
        --iterations-out iterations.csv --posterior-out posterior.csv --figure F.png
    python -m analysis.calibration verify-samples --spec SPEC --posterior posterior.csv --out samples.csv
    python -m analysis.calibration table --spec SPEC --targets T --posterior P --iterations I --verify O --csv C --md M

GrainLearning's own steps (proposals, weights, the stop rule) are analysis/calibration_gl.py (.venv-gl). The macro
values are the scenes' own (analysis/uniaxial.py, analysis/brazilian.py; plan/calibration_spec.py lists them).
Definitions:
- pre-flight: a sample is a parameter set like any other: its micro parameters in the ranges of a parameter-set row
  (plan.uniaxial_compression.PARAMETER_SET_RANGES, here in SI) and dt = dt_fraction x min(Eq. 21, P-wave) of its material on the
  scene's packing, refused above the bound unless the scene's allow_dt_above_bound (plan.checks.dt_refusal).
  A refused sample is not run and gets weight 0.
- a sample has a value when every scene it needs gave a stable record ('ok') and, if peak_stress_Pa is a target,
  its compression run failed (stopped after its peak): the peak of a run that reached the strain cap is no strength.
- posterior: GrainLearning's, i.e. the last iteration's samples with their weights (mean, standard deviation;
  the 90 % interval from the weighted empirical distribution: the smallest sample values whose cumulative weight
  reaches 5 % and 95 %, coarse with few samples).
- relative error: (calibrated - target) / target; for the identifiability check also (posterior mean - truth) / truth.
"""
import argparse
import json
import math
import os
import re

import numpy as np
import pandas as pd

from analysis.tables import add_provenance_argument, check_records, write_table
from plan.calibration_spec import MATERIAL, TARGET_COLUMNS, TARGET_SCENES, calibrated

RANGES = {"density": (0.0, None), "young_Pa": (0.0, None), "poisson": (-1.0, 0.5), "cohesion_Pa": (0.0, None),
          "tan_angle": (None, None)}  # plan.uniaxial_compression.PARAMETER_SET_RANGES in SI: (lo exclusive, hi inclusive)
RECORD_PATH = re.compile(r".*/runs/(?P<scene>[a-z_]+)/(?P<sample>[A-Za-z0-9_]+)\.h5$")


def read_spec(text):
    return json.loads(open(text).read() if not text.lstrip().startswith("{") else text)


def material_of(spec, row):
    """The full SI material of a sample: fixed values, then the sample's calibrated ones."""
    m = dict(spec["fixed"])
    m.update({p: float(row[p]) for p in calibrated(spec)})
    return m


# ------------------------------------------------------------------------------------------------- pre-flight
def preflight_problems(spec, material):
    from plan.checks import dt_refusal, time_step_bound

    problems = []
    for p, (lo, hi) in RANGES.items():
        v = material[p]
        if not (math.isfinite(v) and (lo is None and v >= 0 or lo is not None and v > lo) and (hi is None or v <= hi)):
            problems.append(f"{p} {v:g} outside the allowed range of a parameter set")
    bounds = {}
    if problems:
        return problems, bounds
    for scene, s in spec["scenes"].items():
        rmin, rmax = s["radius_range"]
        bound = time_step_bound([(f"sample on {s['packing']}", material["density"], material["young_Pa"], rmin, rmax)])
        bounds[scene] = bound["bound"]
        if s["dt_fraction"] > 1 and not s["allow_dt_above_bound"]:
            problems.append(dt_refusal(f"{scene}.dt_fraction", s["dt_fraction"], bound, f"{scene}.allow_dt_above_bound"))
    return problems, bounds


def preflight(spec, proposed):
    rows = []
    for _, row in proposed.iterrows():
        material = material_of(spec, row)
        problems, bounds = preflight_problems(spec, material)
        out = row.to_dict()
        out.update(material)
        out.update({f"dt_bound_{scene}_s": b for scene, b in bounds.items()})
        out["preflight"] = "ok" if not problems else "refused: " + "; ".join(problems)
        rows.append(out)
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------------------------- macro values
def scene_values(scene, path):
    if scene == "uniaxial_compression":
        from analysis.uniaxial import analyse
        r = analyse(path)
        return {"status": r["status"], "broke": bool(r["broke"]), "stop_reason": r["stop_reason"],
                "steps": r["steps"], "wall_seconds": r["wall_seconds"], "particles": r["particles"],
                **{t: r.get(TARGET_COLUMNS[t], float("nan")) for t, s in TARGET_SCENES.items() if s == scene}}
    from analysis.brazilian import analyse
    r = analyse(path)
    return {"status": r["status"], "stop_reason": r["stop_reason"], "steps": r["steps"],
            "wall_seconds": r["wall_seconds"], "particles": r["particles"],
            "tensile_strength_Pa": r["sigma_t_Pa"], "Pmax_N": r["Pmax_N"]}


def collect(spec, records, samples=None):
    """One row per sample: its parameters, each scene's status and the targets' macro values, `valid`, `status`."""
    by_sample = {}
    for path in records:
        m = RECORD_PATH.match(os.path.abspath(path))
        if not m:
            raise SystemExit(f"{path}: not a calibration record (.../runs/<scene>/<sample>.h5)")
        by_sample.setdefault(m["sample"], {})[m["scene"]] = path
    if samples is None:  # truth batch: the parameters are the records' own
        from analysis.records import read_record
        rows = []
        for sample, paths in by_sample.items():
            params = read_record(next(iter(paths.values()))).params
            rows.append({"sample": sample, **{p: params[p] for p in MATERIAL}, "preflight": "ok"})
        samples = pd.DataFrame(rows)
    targets = list(spec["targets"])
    rows = []
    for _, row in samples.iterrows():
        out = row.to_dict()
        status = "ok"
        if row["preflight"] != "ok":
            status = row["preflight"]
        else:
            for scene in spec["scenes"]:
                path = by_sample.get(row["sample"], {}).get(scene)
                if path is None:
                    raise SystemExit(f"sample {row['sample']}: no {scene} record among the inputs")
                values = scene_values(scene, path)
                prefix = "compression" if scene == "uniaxial_compression" else "brazilian"
                for k in ("status", "stop_reason", "steps", "wall_seconds", "particles", "broke", "Pmax_N"):
                    if k in values:
                        out[f"{prefix}_{k}"] = values[k]
                for t in targets:
                    if TARGET_SCENES[t] == scene:
                        out[t] = values[t]
                if values["status"] != "ok" and status == "ok":
                    status = f"{values['status']} ({scene}: {values['stop_reason']})"
            if status == "ok" and "peak_stress_Pa" in targets and not out.get("compression_broke", True):
                status = f"no failure (compression stopped: {out.get('compression_stop_reason')}; peak stress is a target)"
        for t in targets:
            out.setdefault(t, float("nan"))
        out["status"] = status
        out["valid"] = status == "ok" and all(np.isfinite(float(out[t])) for t in targets)
        if status == "ok" and not out["valid"]:
            out["status"] = "no value (a macro value is not finite)"
        rows.append(out)
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------------------------- targets
def targets(spec, truth=None):
    rows = []
    for t, given in spec["targets"].items():
        if "value" in given:
            value, source = float(given["value"]), spec.get("target_source", "config")
        else:
            if truth is None or not bool(truth.valid.iloc[0]):
                raise SystemExit(f"target {t}: the truth set's run has no value ({None if truth is None else truth.status.iloc[0]})")
            value, source = float(truth[t].iloc[0]), f"the workflow's own run of set {spec['truth']['set']}"
        u = float(given["uncertainty"]) if "uncertainty" in given else float(given["relative_uncertainty"]) * abs(value)
        rows.append({"target": t, "scene": TARGET_SCENES[t], "value": value, "uncertainty": u,
                     "relative_uncertainty": u / abs(value), "source": source})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------------------------- posterior
def weighted_quantile(values, weights, q):
    order = np.argsort(values)
    v, w = np.asarray(values, float)[order], np.asarray(weights, float)[order]
    cdf = np.cumsum(w) / np.sum(w)
    return float(v[min(np.searchsorted(cdf, q - 1e-12), len(v) - 1)])


def posterior(spec, weights_paths, state_paths):
    frames = [pd.read_csv(p) for p in weights_paths]
    states = [json.load(open(p)) for p in state_paths]
    iterations = pd.concat(frames, ignore_index=True)
    last, state = frames[-1], states[-1]
    limit = len(states) >= spec["max_iterations"] and not state["stop"]
    stop_reason = state["stop_reason"] if state["stop"] else f"iteration limit ({spec['max_iterations']})" if limit else "?"
    runs = int(sum((f.preflight == "ok").sum() for f in frames))
    rows = []
    for p in calibrated(spec):
        w, v = last.weight.to_numpy(float), last[p].to_numpy(float)
        mean = float(w @ v)
        rows.append({"parameter": p, "mean": mean, "std": float(np.sqrt(w @ (v - mean) ** 2)),
                     "q05": weighted_quantile(v, w, 0.05), "q95": weighted_quantile(v, w, 0.95),
                     "prior_min": spec["parameters"][p]["min"], "prior_max": spec["parameters"][p]["max"],
                     "truth": spec.get("truth_material", {}).get(p, float("nan"))})
    post = pd.DataFrame(rows)
    provenance = {"calibration": spec["name"], "iterations": len(states), "runs": runs,
                  "samples_per_iteration": spec["samples"], "stop_reason": stop_reason,
                  "sigma_last": state["sigma"], "sigma_tol": state["sigma_tol"], "ess_last": state["ess"],
                  "ess_target": spec["ess_target"], "seed": spec["seed"], "gmm_components": spec["gmm_components"],
                  "grainlearning_version": state["grainlearning_version"], "numpy_version_gl": state["numpy_version"]}
    for k, v in provenance.items():
        post[k] = v
    return iterations, post, states


def figure(spec, iterations, post, targets_frame, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from analysis.tables import save_figure

    names = list(targets_frame.target) + calibrated(spec)
    fig, axes = plt.subplots(1, len(names), figsize=(3.6 * len(names), 3.4), squeeze=False)
    valid = iterations[iterations.valid.astype(bool)]
    wmax = max(float(iterations.weight.max()), 1e-12)
    for ax, name in zip(axes[0], names):
        jitter = (np.arange(len(valid)) % 7 - 3) * 0.04
        sc = ax.scatter(valid.iteration + jitter, valid[name], c=valid.weight / wmax, cmap="viridis", vmin=0, vmax=1,
                        s=18, edgecolors="k", linewidths=0.3)
        if name in set(targets_frame.target):
            t = targets_frame.set_index("target").loc[name]
            ax.axhline(t.value, color="r", lw=1, label="target")
            ax.axhspan(t.value - t.uncertainty, t.value + t.uncertainty, color="r", alpha=0.12, label="± uncertainty")
        else:
            row = post.set_index("parameter").loc[name]
            if np.isfinite(row.truth):
                ax.axhline(row.truth, color="r", lw=1, label="truth")
            x = iterations.iteration.max() + 0.5
            ax.vlines([x], [row.q05], [row.q95], color="C3", lw=2, label="posterior 90 %")
            ax.plot([x], [row["mean"]], "s", color="C3", ms=4, label="posterior mean")
        ax.set_xlabel("iteration")
        ax.set_title(name, fontsize=9)
        ax.set_xticks(sorted(iterations.iteration.unique()))
        ax.legend(fontsize=7)
    fig.colorbar(sc, ax=axes[0, -1], label="weight / largest weight")
    fig.suptitle(f"calibration {spec['name']}: samples per iteration (GrainLearning {post.grainlearning_version.iloc[0]})",
                 fontsize=10)
    save_figure(fig, path)


def verify_samples(spec, post):
    row = {"sample": "mean", "iteration": -1}
    row.update({p: float(post.set_index("parameter").loc[p, "mean"]) for p in calibrated(spec)})
    row["proposed_by"] = "posterior mean (verification run)"
    return preflight(spec, pd.DataFrame([row]))


def table(spec, targets_frame, post, verify, iterations):
    v = verify.iloc[0]
    prov = post.iloc[0]
    rows = []
    for _, t in targets_frame.iterrows():
        got = float(v[t.target]) if bool(v.valid) else float("nan")
        rows.append({"quantity": t.target, "kind": "target (macro)", "target": t.value, "uncertainty": t.uncertainty,
                     "calibrated": got, "relative_error": (got - t.value) / t.value,
                     "within_uncertainty": "yes" if abs(got - t.value) <= t.uncertainty else "no",
                     "note": f"verification run at the posterior mean ({v.status}); target: {t.source}"})
    for _, p in post.iterrows():
        truth = p.truth
        rows.append({"quantity": p.parameter, "kind": "micro parameter", "target": truth, "uncertainty": p["std"],
                     "calibrated": p["mean"], "relative_error": (p["mean"] - truth) / truth if np.isfinite(truth) else float("nan"),
                     "within_uncertainty": ("yes" if abs(p["mean"] - truth) <= p["std"] else "no") if np.isfinite(truth) else "",
                     "note": f"posterior mean ± std, 90 % interval [{p.q05:.4g}, {p.q95:.4g}], prior "
                             f"[{p.prior_min:.4g}, {p.prior_max:.4g}]" + ("; target = the truth set's value"
                                                                        if np.isfinite(truth) else "")})
    frame = pd.DataFrame(rows)
    for k in ("calibration", "iterations", "runs", "stop_reason", "grainlearning_version", "seed"):
        frame[k] = prov[k]
    frame["scenes_per_run"] = " + ".join(spec["scenes"])
    # runs: the iterations' runs per scene-sample (GrainLearning's model evaluations); the verification run (and, for
    # an identifiability check, the truth run) come on top
    frame["extra_runs"] = ("verification" if verify.preflight.iloc[0] == "ok" else "") + (
        " + truth" if spec.get("truth") else "")
    return frame


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, options in {
        "preflight": ["proposed", "out"], "collect": ["out"], "targets": ["out"],
        "posterior": ["targets", "iterations-out", "posterior-out", "figure"],
        "verify-samples": ["posterior", "out"], "table": ["targets", "posterior", "iterations", "verify", "csv", "md"],
    }.items():
        p = sub.add_parser(name)
        p.add_argument("--spec", required=True)
        for o in options:
            p.add_argument("--" + o, required=True)
        if name == "collect":
            p.add_argument("--samples")
            p.add_argument("--records", nargs="*", default=[])
        if name in ("collect", "table"):  # the records' model is checked where they are read, stamped on the table
            add_provenance_argument(p)
        if name == "targets":
            p.add_argument("--truth")
        if name == "posterior":
            p.add_argument("--weights", nargs="+", required=True)
            p.add_argument("--states", nargs="+", required=True)
    args = parser.parse_args(argv)
    spec = read_spec(args.spec)
    if args.command == "preflight":
        frame = preflight(spec, pd.read_csv(args.proposed))
        frame.to_csv(args.out, index=False)
        print(f"{len(frame)} samples, {(frame.preflight != 'ok').sum()} refused by the pre-flight")
    elif args.command == "collect":
        check_records(args.records, args.provenance)
        frame = collect(spec, args.records, pd.read_csv(args.samples) if args.samples else None)
        frame.to_csv(args.out, index=False)
        print(frame[["sample", "status"] + list(spec["targets"])].to_string())
    elif args.command == "targets":
        frame = targets(spec, pd.read_csv(args.truth) if args.truth else None)
        frame.to_csv(args.out, index=False)
        print(frame.to_string())
    elif args.command == "posterior":
        iterations, post, _ = posterior(spec, args.weights, args.states)
        iterations.to_csv(args.iterations_out, index=False)
        post.to_csv(args.posterior_out, index=False)
        figure(spec, iterations, post, pd.read_csv(args.targets), args.figure)
        print(post.to_string())
    elif args.command == "verify-samples":
        verify_samples(spec, pd.read_csv(args.posterior)).to_csv(args.out, index=False)
    else:
        frame = table(spec, pd.read_csv(args.targets), pd.read_csv(args.posterior), pd.read_csv(args.verify),
                      pd.read_csv(args.iterations))
        write_table(frame, args.csv, args.md, provenance=args.provenance)
        print(frame.to_string())


if __name__ == "__main__":
    main()
