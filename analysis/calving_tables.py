"""Calving tables, claims and figures beside the study's Tables 14 and 15 (Section 5.3).

    python -m analysis.calving_tables --records results/runs/calving/*.h5 --reference reference \
        --tables results/tables --figures results/figures [--main-event-fraction 0.25] [--onset-fraction 0.2] \
        [--scatter results/tables/seed_scatter.csv] [--ladder results/tables/error_vs_runtime.csv]

Writes calving_receivers.{csv,md} (per scenario and receiver: acceleration range, main event window,
impact time, ours in SI and mapped to the study's units, the study's values beside), calving_impact.{csv,md}
(first-contact time vs free fall and the study's contact times), calving_claims.{csv,md} and
calving_claims_designs.csv (the claims: analysis/claims/calving.py, which imports this module; it is imported here
only inside main()), and the figures
calving_seismograms_<scenario>.png, calving_snapshots_<scenario>.png, calving_surface_attenuation.png,
calving_peaks_vs_volume_height.png, calving_onset_times.png, calving_impact_times.png.
Unstable runs are listed with status 'unstable' and never enter a claim.

Any heights and volumes tabulate (README "Your own material"): a scenario is the study's only if its height
(3, 5, 10 m) and volume (180, 200, 220 m3) are exactly the study's; any other row gets empty study columns
and the verdict "no study value", and a claim that needs the study's scenarios says "not applicable (why)".
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from analysis import calving  # noqa: E402
from analysis.claims import record  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.tables import save_figure, table_parser, tiers, write_table  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402

MM = calving.MM
STUDY_CONTACT_S = {3: 36.0, 5: 41.0, 10: 55.0}  # Section 5.2
SURFACE, DEEP = ("R1", "R2", "R3"), ("R4", "R5", "R6")


NO_STUDY = "no study value"


def study_key(x):
    """The study's integer height or volume if x is exactly one (3.2 m is no twin of 3 m), else None."""
    return int(round(x)) if abs(x - round(x)) < 1e-9 else None


def scenario_name(h, v):
    return f"h={h:g} m, V={v:g} m3"


def load(paths, main_event_fraction, onset_fraction):
    records, summaries, rows = [], [], []
    for path in paths:
        rec = read_record(path)
        summary = calving.scenario_summary(rec)
        summary["scenario"] = os.path.splitext(os.path.basename(path))[0]
        records.append(rec)
        summaries.append(summary)
        for m in calving.receiver_metrics(rec, main_event_fraction, onset_fraction):
            m.update({k: summary[k] for k in ("scenario", "height_m", "overhang_m", "volume_m3", "status",
                                              "t_impact", "gravity")})
            rows.append(m)
    order = sorted(range(len(summaries)), key=lambda k: (summaries[k]["height_m"], summaries[k]["volume_m3"]))
    records = [records[i] for i in order]
    summaries = [summaries[i] for i in order]
    metrics = pd.DataFrame(rows)
    if len(metrics):
        metrics = metrics.sort_values(["height_m", "volume_m3", "medium", "receiver"],
                                      key=lambda c: c.map({"water": 0, "ice": 1}) if c.name == "medium" else c)
    return records, pd.DataFrame(summaries), metrics


def peak_ratio(m, study):
    """Our peak |a| mapped to the study's units over the study's peak |a| (Tables 14, 15) of one receiver."""
    ours = max(abs(calving.to_study_acceleration(m.acc_min, m.gravity)),
               abs(calving.to_study_acceleration(m.acc_max, m.gravity))) * MM
    return ours / max(abs(study.acc_min_mm_s2), abs(study.acc_max_mm_s2))


def receivers_table(metrics, table14, table15):
    ref = pd.concat([table14.assign(medium="water"), table15.assign(medium="ice")], ignore_index=True)
    ref = ref.set_index(["medium", "height_m", "volume_m3", "receiver"])
    out = []
    for _, m in metrics.iterrows():
        key = (m.medium, study_key(m.height_m), study_key(m.volume_m3), m.receiver)
        study = ref.loc[key] if None not in key and key in ref.index else None
        g = m.gravity
        ok = m.status == "ok"
        val = (lambda x: x) if ok else (lambda x: float("nan"))
        tf = calving.time_factor(g)
        out.append({
            "height_m": m.height_m, "volume_m3": m.volume_m3, "medium": m.medium, "receiver": m.receiver,
            "acc_min_mm_s2": val(m.acc_min * MM), "acc_max_mm_s2": val(m.acc_max * MM),
            "main_event_start_s": val(m.main_event_start), "main_event_end_s": val(m.main_event_end),
            "impact_s": val(m.t_impact),
            "study_acc_min_mm_s2": study.acc_min_mm_s2 if study is not None else float("nan"),
            "study_acc_max_mm_s2": study.acc_max_mm_s2 if study is not None else float("nan"),
            "study_main_event_s": (study.main_event_s if study is not None and "main_event_s" in study.index
                                   and isinstance(study.main_event_s, str) else ""),
            "acc_min_in_study_units_mm_s2": val(calving.to_study_acceleration(m.acc_min, g) * MM),
            "acc_max_in_study_units_mm_s2": val(calving.to_study_acceleration(m.acc_max, g) * MM),
            "main_event_in_study_units_s": (f"{m.main_event_start * tf:.0f}-{m.main_event_end * tf:.0f}"
                                            if ok and math.isfinite(m.main_event_start) else ""),
            "impact_in_study_units_s": val(m.t_impact * tf),
            "onset_after_trigger_s": val(m.onset_after_trigger),
            "peak_after_trigger_s": val(m.peak_after_trigger),
            "distance_m": m.distance_m,
            "peak_abs_mm_s2": val(m.peak_abs * MM),
            "status": m.status,
            "verdict": NO_STUDY if study is None else "unstable here" if not ok else
            f"peak |a| {peak_ratio(m, study):.3g} x the study's (its units)",
        })
    return pd.DataFrame(out)


def impact_table(summaries):
    rows = []
    for _, s in summaries.iterrows():
        g = s.gravity
        tf = calving.time_factor(g)
        h = s.height_m
        study = STUDY_CONTACT_S.get(study_key(h), float("nan"))
        study_ff = calving.study_free_fall(h)
        rows.append({
            "height_m": h, "volume_m3": s.volume_m3, "status": s.status, "engine_model": s.engine_model,
            "t_crack_s": s.t_crack, "t_detach_s": s.t_detach, "t_impact_s": s.t_impact,
            "t_free_fall_s": s.t_free_fall,
            "crack_plus_free_fall_s": s.t_crack + s.t_free_fall,
            "impact_minus_free_fall_s": s.t_impact - s.t_free_fall,
            "t_impact_in_study_units_s": s.t_impact * tf,
            "study_contact_s": study,
            "study_free_fall_s": study_ff,
            "study_contact_minus_free_fall_s": study - study_ff,
            "impact_minus_free_fall_in_study_units_s": (s.t_impact - s.t_free_fall) * tf,
            "detached": s.detached, "main_body_kept_fraction": s.main_body_kept_fraction,
            "falling_fragments_ge3": s.falling_fragments_ge3, "largest_fragment_share": s.largest_fragment_share,
            "falling_bonds_broken_share": s.falling_bonds_broken / s.falling_bonds if s.falling_bonds else float("nan"),
            "bonds_broken": s.bonds_broken_final, "bonds_initial": s.bonds_initial,
            "particles": s.particles, "steps": s.steps, "wall_seconds": s.wall_seconds,
            "verdict": NO_STUDY if not math.isfinite(study) else
            f"delay {(s.t_impact - s.t_free_fall) * tf:.3g} study-s against the study's {study - study_ff:.3g}",
        })
    return pd.DataFrame(rows)


def study_peaks(table14):
    t = table14.copy()
    t["peak"] = np.maximum(t.acc_min_mm_s2.abs(), t.acc_max_mm_s2.abs())
    t["start"] = [calving.parse_window(w)[0] for w in t.main_event_s]
    return t


# ---------------------------------------------------------------------------------------------------
# Figures


def seismogram_figure(rec, summary, path):
    rcv = rec.attrs["receivers"]
    water = [r for r in rcv if r["medium"] == "water"]
    ice = [r for r in rcv if r["medium"] == "ice"]
    n = max(len(water), len(ice))
    fig, axes = plt.subplots(n, 2, figsize=(12, 1.8 * n), sharex=True, squeeze=False)
    for col, group in enumerate((water, ice)):
        for k in range(n):
            ax = axes[k, col]
            if k >= len(group):
                ax.axis("off")
                continue
            r = group[k]
            t, axx, ayy, azz = calving.receiver_series(rec, r["medium"], r["name"])
            ax.plot(t, axx * MM, lw=0.6, label="a_x")
            ax.plot(t, ayy * MM, lw=0.6, label="a_y")
            ax.plot(t, azz * MM, lw=0.6, label="a_z")
            for tt, style in ((summary["t_crack"], ":"), (summary["t_impact"], "--")):
                if math.isfinite(tt):
                    ax.axvline(tt, color="k", ls=style, lw=0.8)
            ax.set_ylabel("mm/s$^2$")
            ax.set_title(f"{r['medium']} {r['name']} (x={r['x0']:.1f} m, y={r['y0']:.1f} m)", fontsize=8)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    axes[0, 0].legend(fontsize=7, loc="upper right")
    for col in range(2):
        axes[-1, col].set_xlabel("time after release (s); dotted: first bond break, dashed: first contact with water")
    fig.suptitle(f"Receivers, {scenario_name(summary['height_m'], summary['volume_m3'])}")
    fig.tight_layout()
    save_figure(fig, path)


def snapshot_figure(rec, summary, path):
    keys = [k for k in ("snapshot_release", "snapshot_impact", "snapshot_end") if k in rec.datasets]
    titles = {"snapshot_release": "before release", "snapshot_impact": "first contact with the water",
              "snapshot_end": "end of the run"}
    fig, axes = plt.subplots(len(keys), 1, figsize=(10, 3.6 * len(keys)), squeeze=False)
    geo = rec.attrs["params"]["geometry"]
    for ax, k in zip(axes[:, 0], keys):
        s = rec.datasets[k]
        colours = np.where(s[:, 3] == 0, "white", "tab:blue")
        ax.add_collection(EllipseCollection(2 * s[:, 2], 2 * s[:, 2], 0, units="xy", offsets=s[:, :2],
                                            transOffset=ax.transData, facecolors=colours, edgecolors="k",
                                            linewidths=0.2))
        ledge = rec.attrs["ledge_y"]
        ax.plot([geo["left_wall_x"], geo["left_wall_x"], geo["ledge_edge_x"], geo["ledge_edge_x"], geo["right_wall_x"],
                 geo["right_wall_x"]],
                [ledge + 12, geo["tank_bottom_y"], geo["tank_bottom_y"], ledge, ledge, ledge + 12], "k-", lw=1)
        if k == "snapshot_release":  # the temporary support under the overhang, removed at release
            ax.plot([rec.attrs["tip_x"] - 1.0, geo["ledge_edge_x"]], [ledge, ledge], "k--", lw=1)
        ax.set_xlim(geo["left_wall_x"] - 1, geo["right_wall_x"] + 1)
        ax.set_ylim(geo["tank_bottom_y"] - 1, ledge + 12)
        ax.set_aspect("equal")
        t = {"snapshot_release": 0.0, "snapshot_impact": summary["t_impact"]}.get(k, float("nan"))
        ax.set_title(f"{titles[k]}" + (f" (t = {t:.2f} s)" if math.isfinite(t) else ""), fontsize=9)
    fig.suptitle(f"Calving, {scenario_name(summary['height_m'], summary['volume_m3'])}: ice white, water blue")
    fig.tight_layout()
    save_figure(fig, path)


def summary_figures(metrics, summaries, table14, figures):
    ok = metrics[metrics.status == "ok"]
    water = ok[ok.medium == "water"]
    # surface attenuation
    fig, ax = plt.subplots(figsize=(6, 4))
    for scen, g in water.groupby("scenario"):
        g = g.set_index("receiver")
        for group, style in ((SURFACE, "o-"), (DEEP, "s--")):
            gg = g.loc[[r for r in group if r in g.index]].sort_values("distance_m")
            ax.plot(gg.distance_m, gg.peak_abs * MM, style, ms=3, lw=0.8,
                    label=scen if group == SURFACE else None)
    ax.set_yscale("log")
    ax.set_xlabel("horizontal distance from the first contact (m)")
    ax.set_ylabel("peak |a| (mm/s$^2$)")
    ax.set_title("Water receivers: surface R1-R3 (o-), deep R4-R6 (s--)")
    ax.legend(fontsize=6, ncol=2)
    save_figure(fig, os.path.join(figures, "calving_surface_attenuation.png"))
    # peaks vs volume and height, ours and the study's
    study = study_peaks(table14)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for row, (frame, value, scale, who) in enumerate(((water.assign(peak=water.peak_abs * MM), "peak", 1, "ours"),
                                                      (study, "peak", 1, "study (Table 14)"))):
        for col, (over, by) in enumerate((("volume_m3", "height_m"), ("height_m", "volume_m3"))):
            ax = axes[row, col]
            for (rc, b), g in frame.groupby(["receiver", by]):
                if rc not in ("R1", "R4"):
                    continue
                g = g.sort_values(over)
                ax.plot(g[over], g[value] * scale, "o-" if rc == "R1" else "s--", ms=3, lw=0.8,
                        label=f"{rc}, {by.split('_')[0]}={b:g}")
            ax.set_xlabel(over.replace("_m3", " (m3)").replace("_m", " (m)"))
            ax.set_ylabel("peak |a| (mm/s$^2$)")
            ax.set_yscale("log")
            ax.set_title(who, fontsize=9)
            ax.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, os.path.join(figures, "calving_peaks_vs_volume_height.png"))
    # onset times
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for scen, g in water.groupby("scenario"):
        axes[0].plot(g.distance_m, g.peak_after_trigger, "o", ms=3, label=scen)
        for _, r in g.iterrows():
            axes[0].annotate(r.receiver, (r.distance_m, r.peak_after_trigger), fontsize=5)
    axes[0].set_xlabel("horizontal distance from the first contact (m)")
    axes[0].set_ylabel("time of peak |a| after first contact (s)")
    axes[0].set_title("water receivers")
    ice = ok[ok.medium == "ice"]
    for scen, g in ice.groupby("scenario"):
        g = g.sort_values("distance_m")
        axes[1].plot(g.distance_m, g.onset_after_trigger, "o-", ms=3, lw=0.8, label=scen)
    axes[1].set_xlabel("distance behind the cliff edge (m)")
    axes[1].set_ylabel("onset after the first bond break (s)")
    axes[1].set_title("ice receivers")
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, os.path.join(figures, "calving_onset_times.png"))
    # impact times
    okc = summaries[summaries.status == "ok"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    hs = np.linspace(0.5, 11, 50)
    if len(okc):
        g = okc.gravity.iloc[0]
        tf = calving.time_factor(g)
        axes[0].plot(hs, np.sqrt(2 * hs / g), "k-", lw=0.8, label="free fall sqrt(2h/g)")
        axes[0].scatter(okc.height_m, okc.t_impact, c=okc.volume_m3, cmap="viridis", label="first contact (ours)")
        axes[0].scatter(okc.height_m, okc.t_crack + okc.t_free_fall, marker="x", color="tab:red",
                        label="first bond break + free fall")
        axes[0].set_xlabel("fall height (m)")
        axes[0].set_ylabel("time after release (s)")
        axes[0].set_title("ours (g = 9.81 m/s$^2$)")
        axes[0].legend(fontsize=7)
        axes[1].plot(hs, [calving.study_free_fall(h) for h in hs], "k-", lw=0.8, label="free fall, g/1000")
        axes[1].plot(list(STUDY_CONTACT_S), list(STUDY_CONTACT_S.values()), "D", color="tab:orange",
                     label="study's contact times")
        axes[1].scatter(okc.height_m, okc.t_impact * tf, c=okc.volume_m3, cmap="viridis",
                        label="ours x sqrt(g/g_study)")
        axes[1].set_xlabel("fall height (m)")
        axes[1].set_ylabel("time (s, study units)")
        axes[1].set_title("in the study's units (its gravity 9.81 mm/s$^2$)")
        axes[1].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, os.path.join(figures, "calving_impact_times.png"))


def read_ladder(path):
    """The calving rows of error_vs_runtime.csv, or None when the file is absent."""
    if not path or not os.path.exists(path):
        return None
    frame = pd.read_csv(path)
    return frame[frame.scene == "calving"].reset_index(drop=True)


def main(argv=None):
    from analysis.claims import calving as calving_claims  # here, not at the top: it imports this module

    ap = table_parser(__doc__)
    ap.add_argument("--main-event-fraction", type=float, default=0.25)
    ap.add_argument("--onset-fraction", type=float, default=0.1, help="onset: |a| >= this x the receiver's peak")
    ap.add_argument("--scatter", help="seed-scatter table (analysis/uncertainty.py); absent or missing: none")
    ap.add_argument("--ladder", help="error_vs_runtime.csv (analysis/error_vs_runtime.py); absent or missing: none")
    a = ap.parse_args(argv)
    table14 = pd.read_csv(os.path.join(a.reference, "table14_calving_water_receivers.csv"))
    table15 = pd.read_csv(os.path.join(a.reference, "table15_calving_glacier_receivers.csv"))
    records, summaries, metrics = load(a.records, a.main_event_fraction, a.onset_fraction)
    rec_table = receivers_table(metrics, table14, table15)
    write_table(rec_table, os.path.join(a.tables, "calving_receivers.csv"), os.path.join(a.tables, "calving_receivers.md"))
    imp = impact_table(summaries)
    write_table(imp, os.path.join(a.tables, "calving_impact.csv"), os.path.join(a.tables, "calving_impact.md"))
    claims = calving_claims.claims(metrics, summaries, table14, a.figures, SeedScatter.from_csv(a.scatter),
                                   read_ladder(a.ladder))
    cl = record.write(claims, os.path.join(a.tables, "calving_claims.csv"),
                      "Glacier calving: the study's claims (Section 5.3)", tiers=tiers(a.tier))
    for rec, (_, summary) in zip(records, summaries.iterrows()):
        seismogram_figure(rec, summary, os.path.join(a.figures, f"calving_seismograms_{summary['scenario']}.png"))
        snapshot_figure(rec, summary, os.path.join(a.figures, f"calving_snapshots_{summary['scenario']}.png"))
    summary_figures(metrics, summaries, table14, a.figures)
    print(rec_table.to_string(max_rows=200))
    print(imp.to_string())
    print(cl.to_string())


if __name__ == "__main__":
    main()
