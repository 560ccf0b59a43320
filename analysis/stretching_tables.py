"""Uniaxial stretching: Tables 10-12 analogs, claims and figures (study Section 4.4, Figs. 32-46).

    python -m analysis.stretching_tables --records results/runs/stretching/*.h5 --reference reference \
        --tables results/tables --figures results/figures --analysis '{"young_fit": [0.3, 0.8], ...}'
        [--scatter results/tables/seed_scatter.csv] [--tier NAME=CSV ...] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

Writes stretching_k_to_young.{csv,md} (Table 10: macro E of the calibration pull beside the study's),
stretching_strength.{csv,md} (Table 11: dynamic strength per model and velocity, with energies and the
strains of their peaks), stretching_crack_types.{csv,md} (Table 12: crack type and crack clusters),
stretching_claims.{csv,md} (the Section 4.4.3 claims: analysis/claims/stretching.py, which imports nothing from
this module) and the figures stretching_{k_to_young, stress_strain, kinetic_energy,
potential_energy, bonds, broken_bonds, max_energies, snapshots}.png. Unstable runs are listed (status)
but never enter a fit or a claim.

Any normalK list tabulates (README "Your own material"): a model is the study's only if its name and normalK
are those of Table 10; any other model gets empty study columns and the verdict (match) "no study value", and
a claim about the study's models A-C or E-G that no run has says "not applicable (why)".
"""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis import stretching  # noqa: E402
from analysis.claims import record  # noqa: E402
from analysis.claims import stretching as stretching_claims  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.tables import provenance, save_figure, table_parser, tiers, write_table  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402

MPA = 1e-6
NO_STUDY = "no study value"


def is_study_twin(model, normal_k, study_young):
    """True if `model` is one of Table 10's with the study's normalK."""
    return bool(model in study_young.index
                and abs(float(study_young.loc[model, "k_normalK"]) - normal_k) <= 1e-9 * abs(normal_k))


def mark_twins(runs, study_young):
    """Flag each run whose model is one of Table 10's with the study's normalK (row['study_twin'])."""
    for r in runs:
        r["row"]["study_twin"] = is_study_twin(r["row"]["model"], r["row"]["normalK"], study_young)
    return runs


def load_runs(paths, thresholds):
    runs = []
    for path in paths:
        record = read_record(path)
        row = stretching.summary(record, thresholds)
        row["run_id"] = os.path.splitext(os.path.basename(path))[0]
        row["solid_fraction"] = record.attrs.get("packing", {}).get("solid_fraction", float("nan"))
        runs.append({"row": row, "record": record})
    order = {m: k for k, m in enumerate(sorted({r["row"]["model"] for r in runs},
                                                key=lambda m: min(x["row"]["normalK"] for x in runs
                                                                  if x["row"]["model"] == m)))}
    runs.sort(key=lambda r: (order[r["row"]["model"]], r["row"]["velocity_mm_s"]))
    return runs


def study_tables(reference):
    young = pd.read_csv(os.path.join(reference, "table10_stretching_k_to_young.csv")).set_index("model")
    strength = pd.read_csv(os.path.join(reference, "table11_stretching_strength_MPa.csv")).set_index("velocity_mm_s")
    types = pd.read_csv(os.path.join(reference, "table12_stretching_crack_types.csv")).set_index("velocity_mm_s")
    return young, strength, types


def study_value(table, velocity_mm_s, model):
    key = int(round(velocity_mm_s))
    if abs(velocity_mm_s - key) > 1e-9 or key not in table.index or model not in table.columns:
        return np.nan if table is not None and table.dtypes.iloc[0] != object else ""
    return table.loc[key, model]


def young_table(runs, study_young, analysis):
    rows = []
    to_pa = analysis["modulus_to_Pa"]
    for r in runs:
        row, rec = r["row"], r["record"]
        if abs(row["velocity_mm_s"] - 1e3 * analysis["calibration_velocity"]) > 1e-9:
            continue
        ok = row["status"] == "ok"
        young, r2, (e0, e1) = stretching.macro_young(rec.series.strain, rec.series.stress, analysis["young_fit"]) \
            if ok else (np.nan, np.nan, (np.nan, np.nan))
        model = row["model"]
        twin = row.get("study_twin", model in study_young.index)
        study_e = float(study_young.loc[model, "macro_young_GPa"]) if twin else np.nan
        c = stretching.wave_speed(young, analysis["density"], row["solid_fraction"])
        rows.append({
            "engine_model": row.get("engine_model", "yade"),
            "model": model, "normalK": row["normalK"], "normalK_Pa": row["normalK"] * to_pa,
            "E_GPa": young * 1e-9, "E_study_GPa": study_e, "E_over_study": young * 1e-9 / study_e,
            "E_over_normalK": young / (row["normalK"] * to_pa),
            "E_over_normalK_study": study_e * 1e9 / (row["normalK"] * to_pa),
            "fit_r2": r2, "fit_strain_from": e0, "fit_strain_to": e1,
            "wave_speed_m_s": c, "calibration_v_over_c": 1e-3 * row["velocity_mm_s"] / c,
            "calibration_strength_MPa": row["strength_Pa"] * MPA if ok else np.nan,
            "calibration_strain_at_peak": row["strain_at_peak"] if ok else np.nan,
            "status": row["status"],
            "verdict": NO_STUDY if not twin else f"{young * 1e-9 / study_e:.3g} x the study's E" if ok
            else "unstable here",
        })
    return pd.DataFrame(rows)


def strength_table(runs, study_strength, young):
    speeds = dict(zip(young.model, young.wave_speed_m_s)) if len(young) else {}
    rows = []
    for r in runs:
        row = r["row"]
        ok = row["status"] == "ok"
        twin = row.get("study_twin", True)
        study = study_value(study_strength, row["velocity_mm_s"], row["model"]) if twin else np.nan
        c = speeds.get(row["model"], np.nan)
        rows.append({
            "engine_model": row.get("engine_model", "yade"),
            "model": row["model"], "normalK": row["normalK"], "velocity_mm_s": row["velocity_mm_s"],
            "v_over_c": 1e-3 * row["velocity_mm_s"] / c,
            "strength_MPa": row["strength_Pa"] * MPA if ok else np.nan,
            "strength_study_MPa": study,
            "strength_over_study": row["strength_Pa"] * MPA / study if ok and study == study else np.nan,
            "strain_at_peak": row["strain_at_peak"] if ok else np.nan,
            "split_strain": row["split_strain"] if ok else np.nan,
            "strain_at_ek_peak": row["strain_at_ek_peak"] if ok else np.nan,
            "strain_at_ep_peak": row["strain_at_ep_peak"] if ok else np.nan,
            "max_ek_J": row["max_ek_J"] if ok else np.nan,
            "max_ep_J": row["max_ep_J"] if ok else np.nan,
            "bonds_initial": row["bonds_initial"], "bonds_broken": row["bonds_broken"],
            "steps": row["steps"], "dt_s": row["dt"], "cpu_s": row["cpu_seconds"],
            "status": row["status"], "stop_reason": row["stop_reason"], "study_twin": twin,
            "verdict": NO_STUDY if not study == study else (f"{row['strength_Pa'] * MPA / study:.3g} x the study's "
                                                             "strength" if ok else "unstable here"),
        })
    return pd.DataFrame(rows)


def crack_table(runs, study_types):
    rows = []
    for r in runs:
        row = r["row"]
        ok = row["status"] == "ok"
        study = study_value(study_types, row["velocity_mm_s"], row["model"]) if row.get("study_twin", True) else ""
        study = study if isinstance(study, str) else ""
        ours = row["crack_type"] if ok else "unstable"
        rows.append({
            "engine_model": row.get("engine_model", "yade"),
            "model": row["model"], "normalK": row["normalK"], "velocity_mm_s": row["velocity_mm_s"],
            "crack_type": ours, "crack_type_study": study,
            "match": ("yes" if ours == study else "no") if study else NO_STUDY,
            "main_drop": row["m_main_drop"], "burst": row["m_burst"], "spread": row["m_spread"],
            "pre_peak": row["m_pre_peak"], "noise": row["m_noise"],
            "bonds_broken": row["bonds_broken"], "crack_clusters": row["crack_clusters"],
            "crack_clusters_ge3": row["crack_clusters_ge3"], "largest_cluster_share": row["largest_cluster_share"],
            "fragments_ge10": row["fragments_ge10"], "status": row["status"],
        })
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------------------------
# Figures


def model_colors(models):
    cmap = plt.get_cmap("viridis")
    return {m: cmap(k / max(1, len(models) - 1)) for k, m in enumerate(models)}


def velocity_panels(runs, column, ylabel, path, scale=1.0, per_k=False, logy=False, scaled_too=True, title=""):
    speeds = sorted({r["row"]["velocity_mm_s"] for r in runs})
    models = list(dict.fromkeys(r["row"]["model"] for r in runs))
    colors = model_colors(models)
    cols = 2 if scaled_too else 1
    fig, axes = plt.subplots(len(speeds), cols, figsize=(5.6 * cols, 2.9 * len(speeds)), squeeze=False)
    for row_k, v in enumerate(speeds):
        for r in runs:
            row, s = r["row"], r["record"].series
            if row["velocity_mm_s"] != v or row["status"] != "ok":
                continue
            y = s[column].values * scale
            if per_k:
                y = y / (row["normalK"])
            label = f"{row['model']} (k={row['normalK']:g}, type {row['crack_type']})"
            axes[row_k, cols - 1].plot(s.strain, y, color=colors[row["model"]], lw=1.0, label=label)
            if scaled_too:
                axes[row_k, 0].plot(s.strain / s.strain.max(), y, color=colors[row["model"]], lw=1.0)
        for c in range(cols):
            ax = axes[row_k, c]
            ax.set_title(f"{v:g} mm/s", fontsize=9)
            ax.set_ylabel(ylabel, fontsize=8)
            ax.grid(alpha=0.3)
            if logy:
                ax.set_yscale("log")
        axes[row_k, cols - 1].set_xlabel("strain")
        if scaled_too:
            axes[row_k, 0].set_xlabel("strain / final strain")
        axes[row_k, cols - 1].legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def broken_rate_figure(runs, path):
    speeds = sorted({r["row"]["velocity_mm_s"] for r in runs})
    models = list(dict.fromkeys(r["row"]["model"] for r in runs))
    colors = model_colors(models)
    fig, axes = plt.subplots(1, len(speeds), figsize=(4.2 * len(speeds), 3.4), squeeze=False)
    for k, v in enumerate(speeds):
        ax = axes[0, k]
        for r in runs:
            row, s = r["row"], r["record"].series
            if row["velocity_mm_s"] != v or row["status"] != "ok":
                continue
            # bonds broken per second: breaks over 5 consecutive record intervals / their duration
            t = np.concatenate([[0.0], s.time.values])
            counts = np.convolve(s.bonds_broken.values, np.ones(5), mode="same")
            spans = np.convolve(np.diff(t), np.ones(5), mode="same")
            rate = np.where(spans > 0, counts / np.where(spans > 0, spans, 1.0), 0.0)
            ax.plot(s.time, rate, color=colors[row["model"]], lw=0.9, label=row["model"])
        ax.set_title(f"{v:g} mm/s", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("bonds broken per second")
        ax.set_yscale("symlog", linthresh=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle("Bonds broken per second, over 5 record intervals (Fig. 44 analog)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def max_energy_figure(strength, path):
    ok = strength[strength.status == "ok"]
    models = list(dict.fromkeys(ok.model))
    colors = model_colors(models)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for m in models:
        sel = ok[ok.model == m].sort_values("velocity_mm_s")
        k = sel.normalK.iloc[0]
        axes[0].plot(sel.velocity_mm_s, sel.max_ek_J, "o-", color=colors[m], label=f"{m} (k={k:g})")
        axes[1].plot(sel.velocity_mm_s, sel.max_ep_J, "o-", color=colors[m], label=f"{m} (k={k:g})")
    for ax, what in zip(axes, ("max kinetic energy (J), Fig. 45", "max bond potential energy (J), Fig. 46")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("clamp velocity (mm/s)")
        ax.set_ylabel(what)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def young_figure(runs, young, study_young, analysis, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    cal = [r for r in runs if abs(r["row"]["velocity_mm_s"] - 1e3 * analysis["calibration_velocity"]) < 1e-9
           and r["row"]["status"] == "ok"]
    colors = model_colors([r["row"]["model"] for r in cal])
    for r in cal:
        row, s = r["row"], r["record"].series
        norm = row["normalK"] * analysis["modulus_to_Pa"]
        axes[0].plot(s.strain, s.stress / norm, color=colors[row["model"]], lw=1.0, label=row["model"])
        fit = young[young.model == row["model"]]
        if len(fit) and fit.E_GPa.iloc[0] == fit.E_GPa.iloc[0]:
            e0, e1 = fit.fit_strain_from.iloc[0], fit.fit_strain_to.iloc[0]
            sel = (s.strain >= e0) & (s.strain <= e1)
            axes[0].plot(s.strain[sel], s.stress[sel] / norm, color="red", lw=2.5, alpha=0.4)
    axes[0].set_xlabel("strain")
    axes[0].set_ylabel("stress / normalK")
    axes[0].set_title(f"calibration pulls, {1e3 * analysis['calibration_velocity']:g} mm/s (red: fitted part)",
                      fontsize=9)
    axes[0].legend(fontsize=7)
    axes[0].grid(alpha=0.3)
    axes[1].loglog(young.normalK, young.E_GPa, "o-", label="ours (YADE)")
    sel = study_young.loc[[m for m in young.model if m in study_young.index]]
    axes[1].loglog(sel.k_normalK, sel.macro_young_GPa, "s--", label="study (Table 10)")
    axes[1].set_xlabel("normalK (MPa)")
    axes[1].set_ylabel("macro Young's modulus (GPa)")
    axes[1].legend()
    axes[1].grid(alpha=0.3, which="both")
    fig.tight_layout()
    save_figure(fig, path)


def snapshot_figure(runs, path):
    """One cracked plate per crack type: final positions (x-y), fragments in colour, broken bonds red."""
    examples = {}
    for r in runs:
        row = r["row"]
        if row["status"] != "ok" or row["crack_type"] not in ("I", "II", "III"):
            continue
        best = examples.get(row["crack_type"])
        if best is None or row["velocity_mm_s"] > best["row"]["velocity_mm_s"] \
                or (row["velocity_mm_s"] == best["row"]["velocity_mm_s"] and row["normalK"] > best["row"]["normalK"]):
            examples[row["crack_type"]] = r
    kinds = [k for k in ("I", "II", "III") if k in examples]
    fig, axes = plt.subplots(1, max(1, len(kinds)), figsize=(4.6 * max(1, len(kinds)), 4.8), squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        rec, row = examples[kind]["record"], examples[kind]["row"]
        d = rec.datasets
        broken = d["bond_break_time"] >= 0
        labels = stretching.fragments(len(d["radii"]), d["bonds"], ~broken)
        _, inverse, counts = np.unique(labels, return_inverse=True, return_counts=True)
        size = counts[inverse]
        rank = {lab: k for k, lab in enumerate(np.unique(labels)[np.argsort(-counts)])}
        colour = np.array([rank[lab] if size[i] >= 10 else -1 for i, lab in enumerate(labels)], dtype=float)
        pos = d["positions_final"] * 1e3
        ax.scatter(pos[:, 0], pos[:, 1], s=(d["radii"] * 1e3 * 18) ** 2, c=np.where(colour < 0, np.nan, colour),
                         cmap="tab10", vmin=0, vmax=9, alpha=0.6, linewidths=0)
        small = colour < 0
        ax.scatter(pos[small, 0], pos[small, 1], s=4, c="k")
        mid = 0.5 * (pos[d["bonds"][broken, 0]] + pos[d["bonds"][broken, 1]])
        ax.scatter(mid[:, 0], mid[:, 1], s=3, c="red", marker="x", linewidths=0.6)
        # the plate and its clamps; particles thrown further out are not shown
        clamps = pos[d["clamp"] != 0]
        lx = d["positions_initial"][:, 0].max() * 1e3
        ax.set_xlim(-0.15 * lx, 1.15 * lx)
        ax.set_ylim(clamps[:, 1].min() - 0.05 * lx, clamps[:, 1].max() + 0.05 * lx)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm, stretching axis)")
        ax.set_title(f"type {kind}: {row['model']} at {row['velocity_mm_s']:g} mm/s\n"
                     f"{row['bonds_broken']} broken bonds (red: between their particles), "
                     f"{row['crack_clusters']} crack clusters",
                     fontsize=8)
    if not kinds:
        axes[0, 0].text(0.5, 0.5, "no cracked plate", ha="center")
    fig.suptitle("Cracked plates at the end of the run: fragments (>= 10 particles) in colour", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None):
    ap = table_parser(__doc__)
    ap.add_argument("--analysis", required=True, help="JSON: young_fit, classifier, calibration_velocity, density, "
                                                      "modulus_to_Pa")
    ap.add_argument("--scatter", help="seed-scatter table (analysis/uncertainty.py); absent or missing: none")
    a = ap.parse_args(argv)
    made_with = provenance(a)
    analysis = json.loads(open(a.analysis).read() if os.path.exists(a.analysis) else a.analysis)
    runs = load_runs(a.records, analysis["classifier"])
    study_young, study_strength, study_types = study_tables(a.reference)
    mark_twins(runs, study_young)
    young = young_table(runs, study_young, analysis)
    strength = strength_table(runs, study_strength, young)
    cracks = crack_table(runs, study_types)
    t, f = a.tables, a.figures
    write_table(young, f"{t}/stretching_k_to_young.csv", f"{t}/stretching_k_to_young.md", float_format="%.6g",
                provenance=made_with)
    write_table(strength, f"{t}/stretching_strength.csv", f"{t}/stretching_strength.md", float_format="%.6g",
                provenance=made_with)
    write_table(cracks, f"{t}/stretching_crack_types.csv", f"{t}/stretching_crack_types.md", float_format="%.6g",
                provenance=made_with)
    scatter = SeedScatter.from_csv(a.scatter)
    record.write(stretching_claims.claims(strength, cracks, young, study_strength, study_types, scatter),
                 f"{t}/stretching_claims.csv", stretching_claims.TITLE, tiers=tiers(a.tier), provenance=made_with)
    young_figure(runs, young, study_young, analysis, f"{f}/stretching_k_to_young.png")
    velocity_panels(runs, "stress", "stress / normalK", f"{f}/stretching_stress_strain.png",
                    scale=1.0 / analysis["modulus_to_Pa"], per_k=True,
                    title="Stress-strain per velocity (Figs. 32-34 analogs); legend: crack type")
    velocity_panels(runs, "Ek_linear", "kinetic energy (J)", f"{f}/stretching_kinetic_energy.png", logy=True,
                    title="Kinetic energy, linear motion (Figs. 35-37 analogs)")
    velocity_panels(runs, "E_bonds", "bond potential energy (J)", f"{f}/stretching_potential_energy.png", logy=True,
                    title="Potential energy of the bonds (Figs. 38-40 analogs)")
    velocity_panels(runs, "bonds_intact", "intact bonds", f"{f}/stretching_bonds.png",
                    title="Number of bonds (Figs. 41-43 analogs)")
    broken_rate_figure(runs, f"{f}/stretching_broken_bonds.png")
    max_energy_figure(strength, f"{f}/stretching_max_energies.png")
    snapshot_figure(runs, f"{f}/stretching_snapshots.png")
    print(young.to_string())
    print(strength[["model", "velocity_mm_s", "strength_MPa", "strength_study_MPa", "status"]].to_string())
    print(cracks[["model", "velocity_mm_s", "crack_type", "crack_type_study", "crack_clusters"]].to_string())


if __name__ == "__main__":
    main()
