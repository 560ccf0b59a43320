"""Error against run time of the resolution ladder (rungs defined in plan/ladder.py).

    python -m analysis.error_vs_runtime --records results/runs/ladder/*/*.h5 \
        --ladder '{"uniaxial_compression": {"reference": "r0.7_dt0.25_v0.5", "base": "r1_dt0.5_v1", "tolerance": 0.05}}' \
        --benchmarks results/benchmarks/ladder --tables results/tables --figures results/figures \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

Every rung is one record of a scene's own script (results/runs/ladder/<scene>/<rung>.h5, rung id
r<radius scale>_dt<dt fraction>_v<rate factor>). For each scene's key outputs the error of a rung is
relative to the scene's finest rung (smallest particles, smallest dt fraction, slowest loading at once),
and, where one exists, to an analytic value. Wall time and memory come from Snakemake's benchmark files
(results/benchmarks/ladder/<scene>/<rung>.tsv), i.e. the whole job including YADE's start-up.
Writes error_vs_runtime.csv (one row per scene, output and rung), error_vs_runtime_cheapest.csv (per
scene and output the cheapest rung within the tolerance of the reference, and whether the default
config's rung is) and one log-log figure per scene.

    python -m analysis.error_vs_runtime --records results/runs/ladder/calving/*.h5 --ladder '{"calving": ...}' \
        --benchmarks results/benchmarks/ladder --tables results/tables --figures results/figures \
        --keep-other-scenes KEPT_DIR

reruns one scene's ladder alone: the rows of every other scene come from the two tables in KEPT_DIR (a copy of the
committed ones; Snakemake deletes a rule's outputs before it runs, so this is a command of its own, not the rule's).
"""
import json
import os
import re
import sys

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from analysis import brazilian, uniaxial  # noqa: E402
from analysis.calving import receiver_series  # noqa: E402
from analysis.records import engine_model, read_record  # noqa: E402
from analysis.stretching import macro_young  # noqa: E402
from analysis.tables import (PROVENANCE_COLUMNS, check_tables, provenance, save_figure, table_parser,  # noqa: E402
                             write_table)

RUNG = re.compile(r"r(?P<scale>[0-9.e+-]+)_dt(?P<dt>[0-9.e+-]+)_v(?P<rate>[0-9.e+-]+?)(?:_s(?P<seed>[0-9]+))?$")


def compression_outputs(path, record):
    r = uniaxial.analyse(path)
    return {"macro_young_Pa": r.get("macro_young_Pa"), "macro_poisson": r.get("macro_poisson"),
            "peak_stress_Pa": r.get("peak_stress_Pa")}


def brazilian_outputs(path, record):
    r = brazilian.analyse(path)
    return {"Pmax_N": r["Pmax_N"], "d_c_m": r["d_c_m"]}


def stretching_outputs(path, record, young_fit=(0.3, 0.8)):
    s = record.series
    young, _, _ = macro_young(s.strain.values, s.stress.values, tuple(young_fit))
    return {"macro_young_Pa": young, "strength_Pa": float(s.stress.max())}


def calving_outputs(path, record):
    """Peak |a| of water R1 and ice R1 (neighbourhood receivers and, where recorded, the particle nearest to each
    point: the one-particle receiver of before), impact and fall times."""
    a, s = record.attrs, record.series
    peaks = {}
    for medium in ("water", "ice"):
        key = f"{medium}_R1"
        label = "R1" if medium == "water" else "ice_R1"
        t, ax, ay, az = receiver_series(record, medium, "R1")
        peaks[f"{label}_peak_acceleration_m_s2"] = float(np.sqrt(ax ** 2 + ay ** 2 + az ** 2).max())
        if key + "_single_ax" in s:
            single = np.sqrt(sum(s[f"{key}_single_a{q}"].to_numpy() ** 2 for q in "xyz"))
            peaks[f"{label}_single_peak_acceleration_m_s2"] = float(single.max())
    return {**peaks,
            "impact_time_s": float(a["t_impact"]),
            "fall_time_s": float(a["t_impact"] - a["t_crack"])}  # first bond break to first contact


OUTPUTS = {"uniaxial_compression": compression_outputs, "brazilian": brazilian_outputs,
           "stretching": stretching_outputs, "calving": calving_outputs}


def analytic(scene, output, record):
    """Analytic value of an output where one exists: the free-fall time of the calving block."""
    # The impact time counts from the release (t = 0): free fall from the ledge, sqrt(2h/g), is its lower bound.
    # Not the fall time, which counts from the first bond break: the overhang sags and gains speed before that.
    if scene == "calving" and output == "impact_time_s":
        return float(record.attrs["t_free_fall"])
    return float("nan")


def loading_rate(scene, record):
    """The loading rate the rung ran at, in the scene's own measure (label, value)."""
    a, p = record.attrs, record.params
    if scene in ("uniaxial_compression", "brazilian"):
        return "v/c", float(a["velocity_over_c"])
    if scene == "stretching":
        return "clamp velocity m/s", float(p["velocity"])
    return "gravity m/s2", float(p["gravity"])


def benchmark(benchmarks, scene, rung):
    """(wall s, CPU s, max RSS MB) of a rung's job, from its Snakemake benchmark file."""
    path = os.path.join(benchmarks, scene, f"{rung}.tsv")
    if not os.path.exists(path):
        return float("nan"), float("nan"), float("nan")
    b = pd.read_csv(path, sep="\t").iloc[0]
    return float(b["s"]), float(b.get("cpu_time", float("nan"))), float(b["max_rss"])


def rung_rows(records, ladder, benchmarks):
    """One row per (scene, rung, output) with the value and the run's cost; errors are added later."""
    rows = []
    for path in records:
        scene = os.path.basename(os.path.dirname(path))
        rung = os.path.basename(path)[:-3]
        match = RUNG.match(rung)
        if scene not in ladder or match is None:
            raise SystemExit(f"{path}: not a ladder record (expected .../<scene>/r<scale>_dt<f>_v<rate>.h5)")
        record = read_record(path)
        a = record.attrs
        extra = {"young_fit": ladder[scene]["young_fit"]} if "young_fit" in ladder[scene] else {}
        values = OUTPUTS[scene](path, record, **extra)
        wall, cpu, rss = benchmark(benchmarks, scene, rung)
        rate_label, rate_value = loading_rate(scene, record)
        for output, value in values.items():
            rows.append({
                "scene": scene, "output": output, "rung": rung,
                "particles": int(a["particles"]), "radius_scale": float(match["scale"]),
                "dt_fraction": float(match["dt"]), "dt_s": float(a["dt"]),
                "dt_limited_by": a.get("dt_limited_by", ""),
                "rate_factor": float(match["rate"]), "loading_rate": rate_value, "loading_rate_unit": rate_label,
                "packing_seed": int(match["seed"]) if match["seed"] else int(record.params.get("seed", -1)),
                "engine_model": engine_model(a, record.params),
                "steps": int(a["steps"]), "value": value, "analytic": analytic(scene, output, record),
                "wall_s": wall, "cpu_s": cpu, "max_rss_mb": rss,
                "status": a.get("status", ""), "stop_reason": a.get("stop_reason", ""),
            })
    return pd.DataFrame(rows)


def reading(default_error, scatter, tolerance):
    """What the default rung's error means, read against the tolerance and the realization scatter."""
    if not np.isfinite(default_error):
        return "default rung has no value (see its stop_reason)"
    if default_error <= tolerance:
        return "default within tolerance"
    if not np.isfinite(scatter):
        return "default outside tolerance (no seed rungs to compare the scatter with)"
    if default_error <= scatter:
        return "default outside tolerance but within the scatter between packings (realization dominates)"
    return "default outside tolerance and outside the scatter between packings: not converged at the default"


def add_errors(frame, ladder):
    """Reference value (the finest rung's), relative errors, and the cheapest rung within tolerance."""
    frame = frame.copy()
    frame["reference"] = np.nan
    frame["role"] = ""
    for scene, spec in ladder.items():
        in_scene = frame.scene == scene
        frame.loc[in_scene & (frame.rung == spec["reference"]), "role"] = "reference (finest)"
        frame.loc[in_scene & (frame.rung == spec["base"]), "role"] = "default config"
        frame.loc[in_scene & frame.rung.str.startswith(spec["base"] + "_s"), "role"] = "other seed"
        for output in frame.loc[in_scene, "output"].unique():
            sel = in_scene & (frame.output == output)
            ref = frame.loc[sel & (frame.rung == spec["reference"]) & (frame.status == "ok"), "value"]
            if len(ref):
                frame.loc[sel, "reference"] = float(ref.iloc[0])
    frame["relative_error"] = (frame.value - frame.reference).abs() / frame.reference.abs()
    frame["relative_error_analytic"] = (frame.value - frame.analytic).abs() / frame.analytic.abs()
    frame.loc[frame.status != "ok", ["relative_error", "relative_error_analytic"]] = np.nan  # never a data point
    frame["cheapest_within_tolerance"] = False
    cheapest = []
    for (scene, output), group in frame.groupby(["scene", "output"], sort=False):
        tolerance = ladder[scene]["tolerance"]
        base = group[group.rung == ladder[scene]["base"]]
        seeds = group[group.role == "other seed"]
        # realization scatter: how far the base rung's value moves on packings of other seeds
        scatter = (float(((seeds.value - base.value.iloc[0]).abs() / abs(base.value.iloc[0])).max())
                   if len(seeds) and len(base) else np.nan)
        ok = group[(group.rung != ladder[scene]["reference"]) & (group.role != "other seed")
                   & (group.relative_error <= tolerance)]
        best = ok.loc[ok.wall_s.idxmin()] if len(ok) and ok.wall_s.notna().any() else None
        if best is not None:
            frame.loc[best.name, "cheapest_within_tolerance"] = True
        reference = group[group.rung == ladder[scene]["reference"]]
        cheapest.append({
            "scene": scene, "output": output, "tolerance": tolerance,
            "cheapest_rung": best.rung if best is not None else "none within tolerance",
            "cheapest_particles": best.particles if best is not None else np.nan,
            "cheapest_dt_fraction": best.dt_fraction if best is not None else np.nan,
            "cheapest_rate_factor": best.rate_factor if best is not None else np.nan,
            "cheapest_wall_s": best.wall_s if best is not None else np.nan,
            "cheapest_relative_error": best.relative_error if best is not None else np.nan,
            "default_rung": ladder[scene]["base"],
            "default_relative_error": float(base.relative_error.iloc[0]) if len(base) else np.nan,
            "default_within_tolerance": bool(len(base) and base.relative_error.iloc[0] <= tolerance),
            "default_wall_s": float(base.wall_s.iloc[0]) if len(base) else np.nan,
            "seed_scatter": scatter,
            "reading": reading(float(base.relative_error.iloc[0]) if len(base) else np.nan, scatter, tolerance),
            "reference_rung": ladder[scene]["reference"],
            "reference_wall_s": float(reference.wall_s.iloc[0]) if len(reference) else np.nan,
        })
    return frame, pd.DataFrame(cheapest)


COLUMNS = ["scene", "output", "rung", "role", "particles", "radius_scale", "dt_fraction", "dt_s", "dt_limited_by",
           "rate_factor", "packing_seed", "engine_model", "loading_rate", "loading_rate_unit", "steps", "value", "reference", "relative_error",
           "analytic", "relative_error_analytic", "wall_s", "cpu_s", "max_rss_mb", "status", "stop_reason",
           "cheapest_within_tolerance"]


def figure(frame, scene, tolerance, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    group = frame[(frame.scene == scene) & frame.relative_error.notna()]
    outputs = list(group.output.unique())
    fig, axes = plt.subplots(1, max(1, len(outputs)), figsize=(4.2 * max(1, len(outputs)), 3.6), squeeze=False)
    floor = 1e-4  # the reference itself (error 0) and exact rungs are drawn on this floor
    styles = {"particle size": ("o", "C0"), "dt fraction": ("s", "C1"), "loading rate": ("^", "C2"),
              "finest (reference)": ("*", "C3"), "default config": ("D", "k"), "other seed": ("x", "C4")}
    for ax, output in zip(axes[0], outputs):
        rows = group[group.output == output]
        base = rows[rows.role == "default config"]
        for _, r in rows.iterrows():
            kind = (r.role if r.role else
                    "particle size" if len(base) and r.radius_scale != base.radius_scale.iloc[0] else
                    "dt fraction" if len(base) and r.dt_fraction != base.dt_fraction.iloc[0] else "loading rate")
            kind = "finest (reference)" if kind.startswith("reference") else kind
            marker, color = styles[kind]
            ax.loglog(r.wall_s, max(r.relative_error, floor), marker, color=color, label=kind)
            ax.annotate(r.rung, (r.wall_s, max(r.relative_error, floor)), fontsize=6, alpha=0.7)
        ax.axhline(tolerance, color="grey", lw=0.8, ls="--")
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=7)
        ax.set_xlabel("job wall time (s)")
        ax.set_ylabel(f"relative error of {output}")
        ax.set_title(f"{scene}: {output}", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None):
    parser = table_parser(__doc__, reference=False)
    parser.add_argument("--ladder", required=True, help="JSON: scene -> {reference, base, tolerance[, young_fit]}")
    parser.add_argument("--benchmarks", required=True, help="folder of the rungs' Snakemake benchmark files")
    parser.add_argument("--keep-other-scenes", metavar="DIR", help="take the rows of the scenes not in --ladder from "
                        "DIR/error_vs_runtime.csv and DIR/error_vs_runtime_cheapest.csv")
    args = parser.parse_args(argv)
    made_with = provenance(args)
    ladder = json.loads(args.ladder)
    frame, cheapest = add_errors(rung_rows(args.records, ladder, args.benchmarks), ladder)
    if args.keep_other_scenes:
        paths = [os.path.join(args.keep_other_scenes, f"error_vs_runtime{tail}.csv") for tail in ("", "_cheapest")]
        check_tables(paths, made_with)
        kept = [pd.read_csv(path) for path in paths]
        # the kept tables' provenance columns that the new rows do not carry are stamped again on writing
        frame, cheapest = (pd.concat([k[~k.scene.isin(list(ladder))].drop(columns=[c for c in PROVENANCE_COLUMNS
                                                                                     if c in k.columns]), new],
                                     ignore_index=True)
                           for k, new in zip(kept, (frame, cheapest)))
    frame = frame.sort_values(["scene", "output", "wall_s"])[COLUMNS]
    write_table(frame, os.path.join(args.tables, "error_vs_runtime.csv"),
                os.path.join(args.tables, "error_vs_runtime.md"), provenance=made_with)
    write_table(cheapest, os.path.join(args.tables, "error_vs_runtime_cheapest.csv"),
                os.path.join(args.tables, "error_vs_runtime_cheapest.md"), provenance=made_with)
    for scene in ladder:
        figure(frame, scene, ladder[scene]["tolerance"], os.path.join(args.figures, f"error_vs_runtime_{scene}.png"))
    print(cheapest.to_string(index=False))


if __name__ == "__main__":
    main()
