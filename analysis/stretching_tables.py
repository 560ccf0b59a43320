"""Uniaxial stretching: Tables 10-12 analogs, claims and figures (study Section 4.4, Figs. 32-46).

    python -m analysis.stretching_tables --records results/runs/stretching/*.h5 --reference reference \
        --tables results/tables --figures results/figures --analysis '{"young_fit": [0.3, 0.8], ...}'

Writes stretching_k_to_young.{csv,md} (Table 10: macro E of the calibration pull beside the study's),
stretching_strength.{csv,md} (Table 11: dynamic strength per model and velocity, with energies and the
strains of their peaks), stretching_crack_types.{csv,md} (Table 12: crack type and crack clusters),
stretching_claims.csv and the figures stretching_{k_to_young, stress_strain, kinetic_energy,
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
from analysis.records import read_record  # noqa: E402
from analysis.tables import claims_frame, save_figure, table_parser, write_table  # noqa: E402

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
# Claims


def verdict(good, partly):
    return "reproduced" if good else "partly reproduced" if partly else "not reproduced"


def claims(strength, cracks, young, study_strength, study_types):
    ok = strength[strength.status == "ok"]
    speeds = sorted(v for v in ok.velocity_mm_s.unique()
                    if abs(v - round(v)) < 1e-9 and int(round(v)) in study_strength.index)
    twins = set(ok.model[ok.study_twin]) if "study_twin" in ok else set(ok.model)
    weak = [m for m in ("A", "B", "C") if m in twins]
    stiff = [m for m in ("E", "F", "G") if m in twins]
    # the claims about the study's models: 'not applicable' without any of its models or velocities
    no_speed = None if speeds else "not applicable (no pull at a velocity of the study's Table 11: 5, 10, 50 mm/s)"
    not_applicable = ("not applicable (no model of the study's Table 10 with its normalK)" if not twins else
                      "not applicable (no pull at a velocity of the study's Table 11: 5, 10, 50 mm/s)"
                      if not speeds else None)
    pulls = ok[ok.velocity_mm_s.isin(speeds)]
    rows = []

    def by(model, velocity, column):
        sel = ok[(ok.model == model) & (ok.velocity_mm_s == velocity)][column]
        return float(sel.iloc[0]) if len(sel) else np.nan

    # 1. strength weakly dependent on k for the weak models
    ratios = {v: max(by(m, v, "strength_MPa") for m in weak) / min(by(m, v, "strength_MPa") for m in weak)
              for v in speeds} if len(weak) >= 2 else {}
    study_ratios = {v: study_strength.loc[int(v), weak].max() / study_strength.loc[int(v), weak].min() for v in speeds}
    good = bool(ratios) and all(x <= 1.25 for x in ratios.values())
    partly = bool(ratios) and any(x <= 1.25 for x in ratios.values())
    rows.append({
        "claim": "strength weakly dependent on k for weak models A-C (Table 11, Fig. 32-34)",
        "study": "max/min strength over A-C: " + ", ".join(f"{v:g} mm/s {study_ratios[v]:.3f}" for v in speeds),
        "ours": ", ".join(f"{v:g} mm/s {ratios[v]:.3g}" for v in speeds) if ratios else "fewer than two weak models",
        "verdict": not_applicable or (verdict(good, partly) if ratios else "not testable here"),
        "note": "weak = max/min <= 1.25 at a velocity; figure stretching_stress_strain.png; normalK of C is 10 x A's",
    })
    # 2. strength almost linear in velocity for the weak models
    slopes = {m: stretching.power_law_slope([v for v in speeds], [by(m, v, "strength_MPa") for v in speeds]) for m in weak}
    study_slopes = {m: stretching.power_law_slope(speeds, [study_strength.loc[int(v), m] for v in speeds]) for m in weak}
    good = bool(slopes) and all(0.8 <= s <= 1.2 for s in slopes.values())
    partly = bool(slopes) and any(s >= 0.3 for s in slopes.values())
    rows.append({
        "claim": "strength almost linear in velocity for weak models A-C (dynamic strengthening, Table 11)",
        "study": "log-log slope of strength vs velocity: " + ", ".join(f"{m} {s:.2f}" for m, s in study_slopes.items()),
        "ours": ", ".join(f"{m} {s:.2f}" for m, s in slopes.items()) if slopes else "no weak model",
        "verdict": not_applicable or (verdict(good, partly) if len(speeds) >= 2 and slopes else "not testable here"),
        "note": "linear = slope in [0.8, 1.2] for every weak model; partly: some slope >= 0.3; "
                "figure stretching_stress_strain.png",
    })
    # 3. strong increase of strength with k for the stiff models
    if len(stiff) >= 2 and speeds:
        first, last = stiff[0], stiff[-1]
        ours_ratio = {v: by(last, v, "strength_MPa") / by(first, v, "strength_MPa") for v in speeds}
        study_ratio = {v: study_strength.loc[int(v), last] / study_strength.loc[int(v), first] for v in speeds}
        k_ratio = float(ok[ok.model == last].normalK.iloc[0] / ok[ok.model == first].normalK.iloc[0])
        slowest = speeds[0]
        good = ours_ratio[slowest] >= 3
        partly = any(x >= 1.5 for x in ours_ratio.values())
        rows.append({
            "claim": f"strong increase of strength with k for stiff models {first}-{last} (Table 11)",
            "study": f"strength {last}/{first}: " + ", ".join(f"{v:g} mm/s {study_ratio[v]:.2f}" for v in speeds),
            "ours": ", ".join(f"{v:g} mm/s {ours_ratio[v]:.2f}" for v in speeds),
            "verdict": verdict(good, partly),
            "note": f"normalK ratio {k_ratio:g}; strong = ratio >= 3 at the slowest pull ({slowest:g} mm/s), "
                    "partly: >= 1.5 at some velocity",
        })
    else:
        rows.append({"claim": "strong increase of strength with k for stiff models E-G", "study": "", "ours": "",
                     "verdict": not_applicable or "not testable here",
                     "note": "fewer than two stiff models run"})
    # 4. type I for the weakest models and for high velocity
    ct = cracks[(cracks.status == "ok") & cracks.velocity_mm_s.isin(speeds)]
    ct = ct[ct.model.isin(twins)]
    weakest = ct[ct.model.isin(["A", "B"])]
    fastest = ct[ct.velocity_mm_s == max(speeds)] if speeds else ct.iloc[:0]
    share_weak = (weakest.crack_type == "I").mean() if len(weakest) else np.nan
    share_fast = (fastest.crack_type == "I").mean() if len(fastest) else np.nan
    others = ct[~ct.model.isin(["A", "B"]) & (ct.velocity_mm_s < max(speeds))] if speeds else ct.iloc[:0]
    share_other = (others.crack_type == "I").mean() if len(others) else np.nan
    matches = (ct.match == "yes").sum()
    study_fast = (study_types.loc[int(max(speeds))] == "I").mean() if speeds else np.nan
    # type I must mark the weakest models and the fastest pulls, not every run
    good = share_weak == 1 and share_fast >= 0.5 and (share_other != share_other or share_other <= 0.5)
    partly = share_weak >= 0.5 and share_fast >= 0.5
    rows.append({
        "claim": "type I cracking for the weakest models and for high velocity (Table 12)",
        "study": (f"A, B: 6/6 type I; {max(speeds):g} mm/s: {study_fast:.0%} type I; other runs: 2/10 type I"
                  if speeds else "A, B: 6/6 type I; 50 mm/s: type I mostly; other runs: 2/10 type I"),
        "ours": (f"A, B: {share_weak:.0%} type I; {max(speeds):g} mm/s: {share_fast:.0%} type I; "
                 f"other runs: {share_other:.0%} type I; type equal to the study's in {matches}/{len(ct)} runs"
                 if len(ct) else ""),
        "verdict": not_applicable or (verdict(good, partly) if len(ct) else "not testable here"),
        "note": "reproduced = A, B all type I, >= half of the fastest pulls type I and <= half of the other "
                "runs type I; partly: the first two only; classifier analysis/stretching.py (thresholds in "
                "config stretching.classifier); figures stretching_stress_strain.png, stretching_snapshots.png",
    })
    # 5. strain at the kinetic-energy peak independent of velocity and k
    cv = stretching.coefficient_of_variation(pulls.strain_at_ek_peak)
    rows.append({
        "claim": "strain at the kinetic-energy peak independent of velocity and k (Figs. 35-37)",
        "study": "'in real numbers the strain is almost the same for all simulations'",
        "ours": (f"strain at Ek peak {pulls.strain_at_ek_peak.min():.3g}-{pulls.strain_at_ek_peak.max():.3g}, "
                 f"coefficient of variation {cv:.2f} over {len(pulls)} runs"),
        "verdict": verdict(cv <= 0.2, cv <= 0.4) if cv == cv else (no_speed or "not testable here"),
        "note": "independent = coefficient of variation <= 0.2, partly <= 0.4; figure stretching_kinetic_energy.png",
    })
    # 6. max kinetic energy about linear in velocity
    ek_slopes, ek_r2 = {}, {}
    for m in sorted(set(pulls.model), key=lambda m: pulls[pulls.model == m].normalK.iloc[0]):
        sel = pulls[pulls.model == m].sort_values("velocity_mm_s")
        if len(sel) >= 2:
            ek_slopes[m] = stretching.power_law_slope(sel.velocity_mm_s, sel.max_ek_J)
        if len(sel) >= 3:
            fit = np.polyfit(sel.velocity_mm_s, sel.max_ek_J, 1, full=True)
            total = ((sel.max_ek_J - sel.max_ek_J.mean()) ** 2).sum()
            ek_r2[m] = 1 - (fit[1][0] / total if len(fit[1]) and total > 0 else 0.0)
    median = float(np.median(list(ek_slopes.values()))) if ek_slopes else np.nan
    good = ek_r2 and all(x >= 0.9 for x in ek_r2.values()) and 0.7 <= median <= 1.3
    partly = median == median and 0.5 <= median <= 1.5
    rows.append({
        "claim": "max kinetic energy about linear in velocity (Fig. 45)",
        "study": "'almost linear dependence' for every k",
        "ours": ("log-log slope " + ", ".join(f"{m} {s:.2f}" for m, s in ek_slopes.items())
                 + "; r^2 of a straight line " + ", ".join(f"{m} {x:.2f}" for m, x in ek_r2.items())),
        "verdict": verdict(bool(good), bool(partly)) if ek_slopes else (no_speed or "not testable here"),
        "note": "linear = straight-line r^2 >= 0.9 for every model and median log-log slope in [0.7, 1.3]; "
                "partly: median slope in [0.5, 1.5]; three velocities per model; figure stretching_max_energies.png",
    })
    # 7. max potential energy about constant in velocity
    spans = {}
    for m in sorted(set(pulls.model), key=lambda m: pulls[pulls.model == m].normalK.iloc[0]):
        sel = pulls[pulls.model == m]
        if len(sel) >= 2:
            spans[m] = sel.max_ep_J.max() / sel.max_ep_J.min()
    good = spans and all(x <= 1.33 for x in spans.values())
    partly = spans and np.median(list(spans.values())) <= 1.33
    rows.append({
        "claim": "max potential energy about constant in velocity (Fig. 46)",
        "study": "'almost constant'; e.g. 200 000 N/mm: about 80 000 (printed as J) at 5-50 mm/s",
        "ours": "max/min of max Epot over the velocities: " + ", ".join(f"{m} {x:.2f}" for m, x in spans.items()),
        "verdict": verdict(bool(good), bool(partly)) if spans else (no_speed or "not testable here"),
        "note": "constant = max/min <= 1.33 for every model, partly: for the median model; "
                "figure stretching_max_energies.png",
    })
    # extra: strain at the potential-energy peak independent of velocity and k; max Epot grows with k
    cv = stretching.coefficient_of_variation(pulls.strain_at_ep_peak)
    rows.append({
        "claim": "strain at the potential-energy peak independent of velocity and k (Figs. 38-40)",
        "study": "'the strain for which peak of energy occurs seems not to depend on the stretching velocity and k'",
        "ours": (f"strain at Epot peak {pulls.strain_at_ep_peak.min():.3g}-{pulls.strain_at_ep_peak.max():.3g}, "
                 f"coefficient of variation {cv:.2f}"),
        "verdict": verdict(cv <= 0.2, cv <= 0.4) if cv == cv else (no_speed or "not testable here"),
        "note": "as the kinetic-energy claim; figure stretching_potential_energy.png",
    })
    slow = pulls[pulls.velocity_mm_s == min(speeds)] if speeds else pulls.iloc[:0]
    slope = stretching.power_law_slope(slow.normalK, slow.max_ep_J)
    rows.append({
        "claim": "max potential energy strongly dependent on k (Figs. 38-40)",
        "study": "'the maximum value of potential energy strongly depends on elastic stiffness'",
        "ours": f"log-log slope of max Epot vs normalK at {min(speeds):g} mm/s: {slope:.2f}" if speeds else "",
        "verdict": verdict(slope >= 0.5, slope >= 0.2) if slope == slope else (no_speed or "not testable here"),
        "note": "strong = slope >= 0.5, partly >= 0.2; figure stretching_max_energies.png",
    })
    return claims_frame(rows)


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
    a = ap.parse_args(argv)
    analysis = json.loads(open(a.analysis).read() if os.path.exists(a.analysis) else a.analysis)
    runs = load_runs(a.records, analysis["classifier"])
    study_young, study_strength, study_types = study_tables(a.reference)
    mark_twins(runs, study_young)
    young = young_table(runs, study_young, analysis)
    strength = strength_table(runs, study_strength, young)
    cracks = crack_table(runs, study_types)
    t, f = a.tables, a.figures
    write_table(young, f"{t}/stretching_k_to_young.csv", f"{t}/stretching_k_to_young.md", float_format="%.6g")
    write_table(strength, f"{t}/stretching_strength.csv", f"{t}/stretching_strength.md", float_format="%.6g")
    write_table(cracks, f"{t}/stretching_crack_types.csv", f"{t}/stretching_crack_types.md", float_format="%.6g")
    write_table(claims(strength, cracks, young, study_strength, study_types), f"{t}/stretching_claims.csv")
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
