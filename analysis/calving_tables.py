"""Calving tables, claims and figures beside the study's Tables 14 and 15 (Section 5.3).

    python -m analysis.calving_tables --records results/runs/calving/*.h5 --reference reference \
        --tables results/tables --figures results/figures [--main-event-fraction 0.25] [--onset-fraction 0.2]

Writes calving_receivers.{csv,md} (per scenario and receiver: acceleration range, main event window,
impact time, ours in SI and mapped to the study's units, the study's values beside), calving_impact.{csv,md}
(first-contact time vs free fall and the study's contact times), calving_claims.csv, and the figures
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
from analysis.records import read_record  # noqa: E402
from analysis.tables import claims_frame, save_figure, table_parser, write_table  # noqa: E402

MM = calving.MM
STUDY_CONTACT_S = {3: 36.0, 5: 41.0, 10: 55.0}  # Section 5.2
SURFACE, DEEP, ICE = ("R1", "R2", "R3"), ("R4", "R5", "R6"), ("R1", "R2", "R3", "R4")
STUDY_ICE_ONSET_SPREAD_S = 25.0  # Section 5.3.2: R4 starts ~20-30 s after R1 (200 and 220 m3, h = 5 m)


NO_STUDY = "no study value"


def study_key(x):
    """The study's integer height or volume if x is exactly one (3.2 m is no twin of 3 m), else None."""
    return int(round(x)) if abs(x - round(x)) < 1e-9 else None


def scenario_name(h, v):
    return f"h={h:g} m, V={v:g} m3"


def load(paths, main_event_fraction, onset_threshold):
    records, summaries, rows = [], [], []
    for path in paths:
        rec = read_record(path)
        summary = calving.scenario_summary(rec)
        summary["scenario"] = os.path.splitext(os.path.basename(path))[0]
        records.append(rec)
        summaries.append(summary)
        for m in calving.receiver_metrics(rec, main_event_fraction, onset_threshold):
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


# ---------------------------------------------------------------------------------------------------
# Claims


def fraction_text(n, total):
    return f"{n}/{total}"


def verdict_share(share, full=2 / 3, part=1 / 3):
    if not math.isfinite(share):
        return "not testable here"
    return "reproduced" if share >= full else ("partly reproduced" if share >= part else "not reproduced")


def study_peaks(table14):
    t = table14.copy()
    t["peak"] = np.maximum(t.acc_min_mm_s2.abs(), t.acc_max_mm_s2.abs())
    t["start"] = [calving.parse_window(w)[0] for w in t.main_event_s]
    return t


def trend_counts(frame, value, over, groups):
    """Counts of strictly increasing / decreasing / neither series of `value` along `over` within `groups`."""
    counts = {"increasing": 0, "decreasing": 0, "neither": 0}
    for _, g in frame.groupby(list(groups)):
        g = g.sort_values(over)
        if len(g) >= 3:
            counts[calving.monotonic(g[value].to_numpy())] += 1
    return counts


def claims(metrics, summaries, table14, figures_dir):
    ok = metrics[metrics.status == "ok"]
    water = ok[ok.medium == "water"]
    ice = ok[ok.medium == "ice"]
    study = study_peaks(table14)
    n_scen = summaries[summaries.status == "ok"].shape[0]
    fig = lambda name: os.path.join(os.path.basename(figures_dir.rstrip("/")), f"calving_{name}.png")  # noqa: E731
    rows = []

    # 1. surface attenuation with distance
    def surface_order(frame, value, key):
        strict = nearest_max = total = 0
        for _, g in frame.groupby(key):
            g = g.set_index("receiver")
            if not all(r in g.index for r in SURFACE):
                continue
            v = [g.loc[r, value] for r in SURFACE]
            total += 1
            strict += v[0] > v[1] > v[2]
            nearest_max += v[0] >= max(v[1], v[2])
        return strict, nearest_max, total
    s_strict, s_near, s_total = surface_order(study, "peak", ["height_m", "volume_m3"])
    o_strict, o_near, o_total = surface_order(water.assign(peak=water.peak_abs), "peak", ["scenario"])
    share = o_strict / o_total if o_total else float("nan")
    rows.append({
        "claim": "Along the surface the acceleration decreases with distance from the impact (R1 > R2 > R3)",
        "study": f"Table 14 peak |a|: R1 > R2 > R3 in {fraction_text(s_strict, s_total)} scenarios, "
                 f"R1 largest in {fraction_text(s_near, s_total)}",
        "ours": f"peak |a| R1 > R2 > R3 in {fraction_text(o_strict, o_total)} scenarios, R1 largest in "
                f"{fraction_text(o_near, o_total)} ({fig('surface_attenuation')})",
        "verdict": verdict_share(share) if o_total else "not testable here",
        "note": ("R1-R3 at " + ", ".join(f"{d:.2f}" for d in water.groupby("receiver").depth_or_height.mean()
                                         .reindex(list(SURFACE))) + " m below the settled surface; distance from "
                 "the first ice-water contact"),
    })

    # 2. no monotonic dependence on volume or height
    for over, others, label in (("volume_m3", ("height_m", "receiver"), "volume"),
                                ("height_m", ("volume_m3", "receiver"), "height")):
        sc = trend_counts(study, "peak", over, others)
        oc = trend_counts(water.assign(peak=water.peak_abs), "peak", over, others)
        total = sum(oc.values())
        top = max(oc["increasing"], oc["decreasing"]) / total if total else float("nan")
        verdict = ("not testable here" if not total else
                   "reproduced" if top <= 0.5 else ("not reproduced" if top > 2 / 3 else "partly reproduced"))
        rows.append({
            "claim": f"No monotonic dependence of the water receivers' acceleration on the {label}",
            "study": (f"Table 14 peak |a| (R1-R6) vs {label}: {sc['increasing']} increasing, {sc['decreasing']} "
                      f"decreasing, {sc['neither']} neither of {sum(sc.values())} series (text: no clear relation"
                      + ("; larger volume gives smaller or equal surface acceleration)" if label == "volume" else ")")),
            "ours": (f"{oc['increasing']} increasing, {oc['decreasing']} decreasing, {oc['neither']} neither of "
                     f"{total} series ({fig('peaks_vs_volume_height')})"),
            "verdict": verdict,
            "note": "three values per series: a random order is monotonic in 1/3 of series; reproduced when neither "
                    "trend holds in more than half of the series, not reproduced when one holds in more than 2/3",
        })

    # 3. arrival time grows with distance along the surface
    def arrival_order(frame, col, key):
        good = total = 0
        for _, g in frame.groupby(key):
            g = g.set_index("receiver")
            if not all(r in g.index for r in SURFACE):
                continue
            v = [g.loc[r, col] for r in SURFACE]
            if not all(math.isfinite(x) for x in v):
                continue
            total += 1
            good += v[0] < v[1] < v[2]
        return good, total
    s_good, s_tot = arrival_order(study, "start", ["height_m", "volume_m3"])
    o_good, o_tot = arrival_order(water, "peak_time", ["scenario"])
    rows.append({
        "claim": "Along the surface the main shock arrives later with distance (R1 < R2 < R3)",
        "study": f"Table 14 main-event starts R1 < R2 < R3 in {fraction_text(s_good, s_tot)} scenarios with all three given",
        "ours": f"time of peak |a| R1 < R2 < R3 in {fraction_text(o_good, o_tot)} scenarios ({fig('onset_times')})",
        "verdict": verdict_share(o_good / o_tot) if o_tot else "not testable here",
        "note": "ours: time of the largest |a| after first contact (the main shock); the study gives only windows",
    })

    # 4. deep receivers see the event at about R1's time
    def deep_close(frame, col, key):
        close = total = 0
        ratios = []
        for _, g in frame.groupby(key):
            g = g.set_index("receiver")
            need = SURFACE + DEEP
            if not all(r in g.index for r in need) or not all(math.isfinite(g.loc[r, col]) for r in need):
                continue
            spread = g.loc["R3", col] - g.loc["R1", col]
            if not spread > 0:
                continue
            r = max(abs(g.loc[d, col] - g.loc["R1", col]) for d in DEEP) / spread
            ratios.append(r)
            total += 1
            close += r <= 0.5
        return close, total, ratios
    s_close, s_tot, s_rat = deep_close(study, "start", ["height_m", "volume_m3"])
    o_close, o_tot, o_rat = deep_close(water, "peak_time", ["scenario"])
    rows.append({
        "claim": "Deep receivers (R4-R6) see the event at about R1's time",
        "study": (f"Table 14 starts: max |t(R4..R6) - t(R1)| <= 0.5 (t(R3) - t(R1)) in {fraction_text(s_close, s_tot)} "
                  f"scenarios (deep windows mostly open at 20 s, before R1's)"),
        "ours": (f"same test on peak times: {fraction_text(o_close, o_tot)} scenarios; median ratio "
                 f"{np.median(o_rat) if o_rat else float('nan'):.2f} ({fig('onset_times')})"),
        "verdict": verdict_share(o_close / o_tot) if o_tot else "not testable here",
        "note": "ratio = largest deep-receiver delay from R1 over the R1-R3 surface delay",
    })

    # 5. ice receivers: onset delayed with distance from the fracture
    good = total = 0
    delays = []
    for _, g in ice.groupby("scenario"):
        g = g.set_index("receiver")
        if not all(r in g.index for r in ICE):
            continue
        v = [g.loc[r, "onset_after_trigger"] for r in ICE]
        if not all(math.isfinite(x) for x in v):
            continue
        total += 1
        good += all(b >= a for a, b in zip(v, v[1:])) and v[-1] > v[0]
        delays.append(v)
    mean_delays = np.mean(delays, axis=0) if delays else np.full(len(ICE), np.nan)
    tf = calving.time_factor(summaries.gravity.iloc[0]) if len(summaries) else float("nan")
    spread_study_units = (mean_delays[-1] - mean_delays[0]) * tf
    ordered = good / total if total else float("nan")
    # The study's R4 starts 20-30 s after its R1 (Figs. 65-66); an order with a spread far below that is
    # only half of the finding.
    verdict = verdict_share(ordered) if total else "not testable here"
    if verdict == "reproduced" and not spread_study_units >= 0.5 * STUDY_ICE_ONSET_SPREAD_S:
        verdict = "partly reproduced"
    rows.append({
        "claim": "Ice receivers start to oscillate with a delay growing with distance from the fracture",
        "study": ("Figs. 64-66 (h = 5 m): R1 from ~5-10 s, R2 from 20-30 s, R3 from ~40 s, R4 from 30-60 s "
                  f"(R4 about {STUDY_ICE_ONSET_SPREAD_S:g} s after R1)"),
        "ours": (f"onset after release non-decreasing R1..R4 (and R4 > R1) in {fraction_text(good, total)} "
                 f"scenarios; mean onsets " + ", ".join(f"{x:.3f}" for x in mean_delays) + " s; R4 - R1 = "
                 f"{spread_study_units:.2f} study-s" if delays else "no ice onsets"),
        "verdict": verdict,
        "note": ("onset: first |a| >= the onset threshold after release, resolution one sampling interval "
                 f"({summaries.sample_interval_s.iloc[0] * 1e3:.1f} ms); ice receivers "
                 + ", ".join(f"{d:.1f}" for d in ice.groupby("receiver").distance_m.mean().reindex(list(ICE)))
                 + " m behind the cliff edge; our delays are elastic-wave travel times, the study's R4 - R1 is "
                 f"{STUDY_ICE_ONSET_SPREAD_S / spread_study_units:.0f} x ours in its units ({fig('onset_times')})"),
    })

    # 6. ice amplitudes independent of distance (Table 15 text)
    dec = total = 0
    for _, g in ice.groupby("scenario"):
        g = g.set_index("receiver")
        if all(r in g.index for r in ICE):
            total += 1
            dec += calving.monotonic([g.loc[r, "peak_abs"] for r in ICE]) == "decreasing"
    rows.append({
        "claim": "Ice signals depend neither on the falling volume nor on the distance from the fracture",
        "study": "Section 5.3.2 below Table 15 (Table 15 ranges do not fall off from R1 to R4)",
        "ours": f"peak |a| strictly decreasing R1..R4 in {fraction_text(dec, total)} scenarios",
        "verdict": ("not testable here" if not total else
                    "reproduced" if dec / total <= 0.5 else ("not reproduced" if dec / total > 2 / 3 else "partly reproduced")),
        "note": "decreasing in most scenarios would contradict the study's 'no dependence on distance'",
    })

    # 7. design goals (Section 5.2)
    okc = summaries[summaries.status == "ok"]
    n_det = int(okc.detached.sum())
    margin = summaries.main_body_margin_m.iloc[0] if len(summaries) else float("nan")
    n_main = int((okc.main_body_kept_fraction >= 0.95).sum())
    broke = (okc.falling_fragments_ge3 >= 2) | (okc.largest_fragment_share < 0.8)
    n_break = int(broke.sum())
    for claim, n, ours in (
        ("The overhang breaks off under its own weight", n_det,
         f"detached in {fraction_text(n_det, n_scen)} scenarios; first bond break "
         f"{okc.t_crack.min():.3f}-{okc.t_crack.max():.3f} s after release"),
        ("The main body does not collapse", n_main,
         f">= 95 % of the main body (>= {margin:g} m behind the edge) still bonded together in "
         f"{fraction_text(n_main, n_scen)}; "
         f"kept {okc.main_body_kept_fraction.min():.3f}-{okc.main_body_kept_fraction.max():.3f}"),
        ("The block breaks into pieces on hitting the water", n_break,
         f"in {fraction_text(n_break, n_scen)} scenarios; largest fragment {okc.largest_fragment_share.min():.2f}-"
         f"{okc.largest_fragment_share.max():.2f} of the fallen particles"),
    ):
        rows.append({"claim": claim, "study": "design goal of the model (Section 5.2, Fig. 52)", "ours": ours,
                     "verdict": verdict_share(n / n_scen, full=1.0, part=0.5) if n_scen else "not testable here",
                     "note": f"snapshots: {fig('snapshots_<scenario>')}"})

    # 8. contact time = free fall + break-off
    imp = impact_table(okc)
    if len(imp):
        ours = "; ".join(f"h={r.height_m:g}: {r.t_impact_s:.2f} s (free fall {r.t_free_fall_s:.2f}, delay "
                         f"{r.impact_minus_free_fall_s:.2f} s = {r.impact_minus_free_fall_in_study_units_s:.0f} study-s)"
                         for _, r in imp.groupby("height_m").mean(numeric_only=True).reset_index().iterrows())
        study_delay = [STUDY_CONTACT_S[h] - calving.study_free_fall(h) for h in (3, 5, 10)]
        ours_delay = imp.groupby("height_m").impact_minus_free_fall_in_study_units_s.mean()
        common = [(h, d) for h, d in zip((3, 5, 10), study_delay) if h in ours_delay.index]
        close = np.mean([abs(ours_delay[h] - d) <= 0.5 * d for h, d in common]) if common else float("nan")
        rows.append({
            "claim": "Contact time = free fall from the fall height + the time to break off",
            "study": ("contact at 36, 41, 55 s (3, 5, 10 m); free fall under the scripts' 9.81 mm/s2 takes "
                      + ", ".join(f"{calving.study_free_fall(h):.1f}" for h in (3, 5, 10)) + " s, leaving "
                      + ", ".join(f"{d:.1f}" for d in study_delay) + " s to break off"),
            "ours": ours + f" ({fig('impact_times')})",
            "verdict": verdict_share(close) if common
            else "not applicable (no fall height of the study's: 3, 5, 10 m)",
            "note": "means over the volumes per height; study-s = our s x sqrt(g / g_study) = 31.6; reproduced when "
                    "our mapped delay is within 50 % of the study's at 2 of 3 heights",
        })
    return claims_frame(rows)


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
            ax.plot(t, azz * MM, lw=0.6, label="a_z (0: planar)")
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
    axes[1].set_ylabel("onset after release (s)")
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


def main(argv=None):
    ap = table_parser(__doc__)
    ap.add_argument("--main-event-fraction", type=float, default=0.25)
    ap.add_argument("--onset-threshold", type=float, default=0.981, help="m/s2")
    a = ap.parse_args(argv)
    table14 = pd.read_csv(os.path.join(a.reference, "table14_calving_water_receivers.csv"))
    table15 = pd.read_csv(os.path.join(a.reference, "table15_calving_glacier_receivers.csv"))
    records, summaries, metrics = load(a.records, a.main_event_fraction, a.onset_threshold)
    rec_table = receivers_table(metrics, table14, table15)
    write_table(rec_table, os.path.join(a.tables, "calving_receivers.csv"), os.path.join(a.tables, "calving_receivers.md"))
    imp = impact_table(summaries)
    write_table(imp, os.path.join(a.tables, "calving_impact.csv"), os.path.join(a.tables, "calving_impact.md"))
    cl = claims(metrics, summaries, table14, a.figures)
    write_table(cl, os.path.join(a.tables, "calving_claims.csv"))
    for rec, (_, summary) in zip(records, summaries.iterrows()):
        seismogram_figure(rec, summary, os.path.join(a.figures, f"calving_seismograms_{summary['scenario']}.png"))
        snapshot_figure(rec, summary, os.path.join(a.figures, f"calving_snapshots_{summary['scenario']}.png"))
    summary_figures(metrics, summaries, table14, a.figures)
    print(rec_table.to_string(max_rows=200))
    print(imp.to_string())
    print(cl.to_string())


if __name__ == "__main__":
    main()
