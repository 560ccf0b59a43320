"""Calving tables, claims and figures beside the study's Tables 14 and 15 (Section 5.3).

    python -m analysis.calving_tables --records results/runs/calving/*.h5 --reference reference \
        --tables results/tables --figures results/figures [--main-event-fraction 0.25] [--onset-fraction 0.2] \
        [--scatter results/tables/seed_scatter.csv] [--ladder results/tables/error_vs_runtime.csv] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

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
from analysis.tables import provenance, save_figure, table_parser, tiers, write_table  # noqa: E402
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
    # one acceleration scale for every panel (sharey): the receivers' amplitudes compare by eye
    fig, axes = plt.subplots(n, 2, figsize=(12, 1.8 * n), sharex=True, sharey=True, squeeze=False)
    for col, group in enumerate((water, ice)):
        for k in range(n):
            ax = axes[k, col]
            if k >= len(group):
                ax.axis("off")
                continue
            if k == len(group) - 1:  # the column's last panel: its time axis labelled
                ax.xaxis.set_tick_params(labelbottom=True)
            r = group[k]
            t, axx, ayy, azz = calving.receiver_series(rec, r["medium"], r["name"])
            ax.plot(t, axx, lw=0.6, label="a_x")
            ax.plot(t, ayy, lw=0.6, label="a_y")
            ax.plot(t, azz, lw=0.6, label="a_z")
            for tt, style in ((summary["t_crack"], ":"), (summary["t_impact"], "--")):
                if math.isfinite(tt):
                    ax.axvline(tt, color="k", ls=style, lw=0.8)
            ax.set_ylabel("a (m/s$^2$)")
            ax.set_title(f"{r['medium']} {r['name']} (x={r['x0']:.1f} m, y={r['y0']:.1f} m)", fontsize=8)
            ax.yaxis.set_tick_params(labelleft=True)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    fig.supxlabel("time after release (s); dotted: first bond break, dashed: first contact with water", fontsize=9)
    fig.suptitle(f"Receivers, {scenario_name(summary['height_m'], summary['volume_m3'])}: acceleration "
                 "(g = 9.81 m/s$^2$), all panels on one scale")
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
        ax.set_xlabel("x, horizontal (m)")
        ax.set_ylabel("y, vertical (m)")
    fig.suptitle(f"Calving, {scenario_name(summary['height_m'], summary['volume_m3'])}: ice white, water blue")
    fig.tight_layout()
    save_figure(fig, path)


MARKERS = ("o", "^", "s", "D", "v", "P", "X")
LINE_STYLES = ("-", "--", ":", "-.")


def scenario_styles(frame):
    """{scenario: (colour, marker, line style)}: the colour names the height, marker and line style the volume, so
    no two scenarios (a height and a volume each) look alike."""
    heights = sorted(frame.height_m.unique()) if len(frame) else []
    volumes = sorted(frame.volume_m3.unique()) if len(frame) else []
    palette = (plt.get_cmap("tab10")(np.arange(len(heights))) if len(heights) <= 10
               else plt.get_cmap("viridis")(np.linspace(0, 0.9, len(heights))))
    colour = {h: tuple(c) for h, c in zip(heights, palette)}
    look = {v: (MARKERS[k % len(MARKERS)], LINE_STYLES[(k // len(MARKERS)) % len(LINE_STYLES)])
            for k, v in enumerate(volumes)}
    return {scen: (colour[h], *look[v]) for scen, h, v in
            frame[["scenario", "height_m", "volume_m3"]].drop_duplicates().itertuples(index=False)}


def style_legend(ax, frame, style, **kwargs):
    """One legend entry per height (colour) and per volume (marker, line style), not one per scenario."""
    handles = []
    for h in sorted(frame.height_m.unique()):
        scen = frame[frame.height_m == h].scenario.iloc[0]
        handles.append(matplotlib.lines.Line2D([], [], color=style[scen][0], lw=2, label=f"h = {h:g} m"))
    for v in sorted(frame.volume_m3.unique()):
        scen = frame[frame.volume_m3 == v].scenario.iloc[0]
        handles.append(matplotlib.lines.Line2D([], [], color="k", marker=style[scen][1], ls=style[scen][2], ms=4,
                                               lw=0.8, label=f"V = {v:g} m3"))
    ax.legend(handles=handles, fontsize=7, **kwargs)


def attenuation_figure(water, style, path):
    """Peak |a| of the water receivers against their distance from the first contact: surface receivers (R1-R3)
    and deep ones (R4-R6) side by side on one scale, one line a scenario."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True, sharey=True, squeeze=False)
    for ax, group, name in zip(axes[0], (SURFACE, DEEP), ("surface receivers R1-R3", "deep receivers R4-R6")):
        for scen, g in water.groupby("scenario", sort=False):
            gg = g[g.receiver.isin(group)].sort_values("distance_m")
            colour, marker, ls = style[scen]
            ax.plot(gg.distance_m, gg.peak_abs, color=colour, marker=marker, ls=ls, ms=4, lw=0.9)
        ax.set_yscale("log")
        ax.set_xlabel("horizontal distance from the first contact (m)")
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_ylabel("peak |a| (m/s$^2$)")
    if len(water):
        style_legend(axes[0, 1], water, style, ncol=2)
    fig.suptitle("Water receivers: attenuation with distance (g = 9.81 m/s$^2$)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def peaks_figure(water, study, path):
    """Peak |a| of water R1 (surface) and R4 (deep) against the volume and the height, ours beside the study's
    Table 14. The study ran under g = 9.81 mm/s^2 with 1/1000 of our E and cohesion: by the dynamic similarity of
    analysis/calving.py its mm/s^2 are our m/s^2, so both rows share one scale."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharey=True)
    rows = ((water.assign(peak=water.peak_abs), "ours (m/s$^2$, g = 9.81 m/s$^2$)"),
            (study, "study, Table 14 (mm/s$^2$ under its g = 9.81 mm/s$^2$: our m/s$^2$ by similarity)"))
    for row, (frame, who) in enumerate(rows):
        for col, (over, by) in enumerate((("volume_m3", "height_m"), ("height_m", "volume_m3"))):
            ax = axes[row, col]
            values = sorted(frame[by].unique())
            palette = plt.get_cmap("tab10")(np.arange(len(values)) % 10)
            for (rc, b), g in frame.groupby(["receiver", by]):
                if rc not in ("R1", "R4"):
                    continue
                g = g.sort_values(over)
                ax.plot(g[over], g.peak, "o-" if rc == "R1" else "s--", ms=4, lw=0.9,
                        color=palette[values.index(b)],
                        label=f"{rc}, {by.split('_')[0]} = {b:g} {'m' if by == 'height_m' else 'm3'}")
            ax.set_xlabel(over.replace("_m3", " (m3)").replace("_m", " (m)"))
            ax.set_ylabel("peak |a| (m/s$^2$)" if row == 0 else "peak |a| (mm/s$^2$, study)")
            ax.yaxis.set_tick_params(labelleft=True)
            ax.set_yscale("log")
            ax.set_title(who, fontsize=8)
            ax.grid(alpha=0.3, which="both")
            if ax.lines:
                ax.legend(fontsize=6, ncol=2, title="R1 surface (o-), R4 deep (s--)", title_fontsize=6)
    fig.tight_layout()
    save_figure(fig, path)


def summary_figures(metrics, summaries, table14, figures):
    ok = metrics[metrics.status == "ok"]
    water = ok[ok.medium == "water"]
    style = scenario_styles(ok)
    attenuation_figure(water, style, os.path.join(figures, "calving_surface_attenuation.png"))
    peaks_figure(water, study_peaks(table14), os.path.join(figures, "calving_peaks_vs_volume_height.png"))
    # onset times
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for scen, g in water.groupby("scenario"):
        axes[0].plot(g.distance_m, g.peak_after_trigger, style[scen][1], color=style[scen][0], ms=4, label=scen)
        for _, r in g.iterrows():
            axes[0].annotate(r.receiver, (r.distance_m, r.peak_after_trigger), fontsize=5)
    axes[0].set_xlabel("horizontal distance from the first contact (m)")
    axes[0].set_ylabel("time of peak |a| after first contact (s)")
    axes[0].set_title("water receivers")
    ice = ok[ok.medium == "ice"]
    for scen, g in ice.groupby("scenario"):
        g = g.sort_values("distance_m")
        colour, marker, ls = style[scen]
        axes[1].plot(g.distance_m, g.onset_after_trigger, color=colour, marker=marker, ls=ls, ms=4, lw=0.8)
    axes[1].set_xlabel("distance behind the cliff edge (m)")
    axes[1].set_ylabel("onset after the first bond break (s)")
    axes[1].set_title("ice receivers")
    if len(ice):
        style_legend(axes[1], ice, style)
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
    made_with = provenance(a)
    table14 = pd.read_csv(os.path.join(a.reference, "table14_calving_water_receivers.csv"))
    table15 = pd.read_csv(os.path.join(a.reference, "table15_calving_glacier_receivers.csv"))
    records, summaries, metrics = load(a.records, a.main_event_fraction, a.onset_fraction)
    rec_table = receivers_table(metrics, table14, table15)
    write_table(rec_table, os.path.join(a.tables, "calving_receivers.csv"), os.path.join(a.tables, "calving_receivers.md"),
                provenance=made_with)
    imp = impact_table(summaries)
    write_table(imp, os.path.join(a.tables, "calving_impact.csv"), os.path.join(a.tables, "calving_impact.md"),
                provenance=made_with)
    claims = calving_claims.claims(metrics, summaries, table14, a.figures, SeedScatter.from_csv(a.scatter),
                                   read_ladder(a.ladder))
    cl = record.write(claims, os.path.join(a.tables, "calving_claims.csv"),
                      "Glacier calving: the study's claims (Section 5.3)", tiers=tiers(a.tier), provenance=made_with)
    for rec, (_, summary) in zip(records, summaries.iterrows()):
        seismogram_figure(rec, summary, os.path.join(a.figures, f"calving_seismograms_{summary['scenario']}.png"))
        snapshot_figure(rec, summary, os.path.join(a.figures, f"calving_snapshots_{summary['scenario']}.png"))
    summary_figures(metrics, summaries, table14, a.figures)
    print(rec_table.to_string(max_rows=200))
    print(imp.to_string())
    print(cl.to_string())


if __name__ == "__main__":
    main()
