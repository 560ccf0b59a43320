"""Calving tables, claims and figures beside the study's Tables 14 and 15 (Section 5.3).

    python -m analysis.calving_tables --records results/runs/calving/*.h5 --reference reference \
        --tables results/tables --figures results/figures [--main-event-fraction 0.25] [--onset-fraction 0.2] \
        [--scatter results/tables/seed_scatter.csv] [--ladder results/tables/error_vs_runtime.csv]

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

from scipy import stats  # noqa: E402

from analysis import calving, claim_stats  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.tables import claims_frame, save_figure, table_parser, write_table  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402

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


def claims(metrics, summaries, table14, figures_dir, scatter=None, ladder=None):
    """The Section 5.3 claims. `scatter`: an analysis.uncertainty.SeedScatter (None or empty: no seed scatter);
    `ladder`: the error_vs_runtime.csv rows of the calving scene (None: no ladder run). Every verdict that reads peaks
    carries the ladder's resolution error of R1's peak (default rung against the finest) beside the seed scatter,
    and says 'undecided' where the bands overlap."""
    ok = metrics[metrics.status == "ok"]
    water = ok[ok.medium == "water"]
    ice = ok[ok.medium == "ice"]
    study = study_peaks(table14)
    okc = summaries[summaries.status == "ok"]
    n_scen = okc.shape[0]
    fig = lambda name: os.path.join(os.path.basename(figures_dir.rstrip("/")), f"calving_{name}.png")  # noqa: E731
    unc = Bands(scatter, ladder, okc)
    range_ours = ranges_text(okc)
    rows = []

    def row(claim, study_, ours, uncertainty, verdict, test, note, range_study=STUDY_RANGE):
        rows.append({"claim": claim, "study": study_, "ours": ours, "uncertainty": uncertainty,
                     "range_study": range_study, "range_ours": range_ours, "verdict": verdict, "test": test,
                     "note": note})

    def peak_series(frame, medium, receivers, key):
        """[(values, bands)] of peak |a| along `receivers` per scenario."""
        out = []
        for scen, g in frame.groupby(key):
            g = g.set_index("receiver")
            if all(r in g.index for r in receivers):
                v = [float(g.loc[r, "peak_abs"]) for r in receivers]
                out.append((v, [unc.peak(medium, r, scen, x) for r, x in zip(receivers, v)]))
        return out

    # 1. surface attenuation with distance; alternative: no order (a random order gives R1 > R2 > R3 in 1/6)
    s_strict, s_near, s_total = surface_order(study)
    series = peak_series(water, "water", SURFACE, "scenario")
    kinds = [series_kind(v, b) for v, b in series]
    row("Along the surface the acceleration decreases with distance from the impact (R1 > R2 > R3)",
        f"Table 14 peak |a|: R1 > R2 > R3 in {fraction_text(s_strict, s_total)} scenarios, "
        f"R1 largest in {fraction_text(s_near, s_total)}",
        f"peak |a| R1 > R2 > R3 beyond the bands in {kinds.count('decreasing')}/{len(kinds)} scenarios, against it "
        f"in {kinds.count('increasing') + kinds.count('neither')}, undecided {kinds.count('undecided')} "
        f"({fig('surface_attenuation')})",
        unc.peak_text("water"),
        order_verdict(kinds, "decreasing", ORDER_CHANCE_3),
        f"a step counts when the two peaks differ by more than the sum of their bands; reproduced if >= "
        f"{ORDER_SHARE:.2g} of the scenarios are ordered and a random order (chance 1/6 each) is rejected "
        f"(binomial p <= {ALPHA:g}); not reproduced if > 1/3 contradict it; else undecided",
        ("R1-R3 at " + ", ".join(f"{d:.2f}" for d in water.groupby("receiver").depth_or_height.mean()
                                 .reindex(list(SURFACE))) + " m below the settled surface; distance from "
         "the first ice-water contact; the ladder measured R1's peak only: its error is applied to every receiver"))

    # 2. no monotonic dependence on volume or height; alternative: a monotonic one
    for over, others, label in (("volume_m3", ("height_m", "receiver"), "volume"),
                                ("height_m", ("volume_m3", "receiver"), "height")):
        sc = trend_counts(study, "peak", over, others)
        kinds = trend_kinds(water, "water", over, others, unc)
        row(f"No monotonic dependence of the water receivers' acceleration on the {label}",
            (f"Table 14 peak |a| (R1-R6) vs {label}: {sc['increasing']} increasing, {sc['decreasing']} "
             f"decreasing, {sc['neither']} neither of {sum(sc.values())} series (text: no clear relation"
             + ("; larger volume gives smaller or equal surface acceleration)" if label == "volume" else ")")),
            (f"beyond the bands: {kinds.count('increasing')} increasing, {kinds.count('decreasing')} decreasing, "
             f"{kinds.count('neither')} up and down, {kinds.count('undecided')} undecided of {len(kinds)} series "
             f"({fig('peaks_vs_volume_height')})"),
            unc.peak_text("water"),
            no_trend_verdict(kinds),
            "a step counts when two peaks differ by more than the sum of their bands; reproduced if neither trend "
            "holds in more than half of the series and >= 1/3 go provably up and down (a monotonic dependence "
            "gives none); not reproduced if one trend holds in more than 2/3; else undecided",
            "three values per series: a random order is monotonic in 1/3 of series")

    # 3. arrival time grows with distance along the surface; alternative: no order
    s_good, s_tot = arrival_order(study, "start", ["height_m", "volume_m3"])
    series = []
    for scen, g in water.groupby("scenario"):
        g = g.set_index("receiver")
        if all(r in g.index for r in SURFACE):
            v = [float(g.loc[r, "peak_time"]) for r in SURFACE]
            if all(math.isfinite(x) for x in v):
                series.append((v, [unc.time("water", r, "peak_after_trigger", scen) for r in SURFACE]))
    kinds = [series_kind(v, b) for v, b in series]
    row("Along the surface the main shock arrives later with distance (R1 < R2 < R3)",
        f"Table 14 main-event starts R1 < R2 < R3 in {fraction_text(s_good, s_tot)} scenarios with all three given",
        f"time of peak |a| R1 < R2 < R3 beyond the bands in {kinds.count('increasing')}/{len(kinds)} scenarios, "
        f"against it in {kinds.count('decreasing') + kinds.count('neither')}, undecided "
        f"{kinds.count('undecided')} ({fig('onset_times')})",
        unc.time_text("water", "peak_after_trigger"),
        order_verdict(kinds, "increasing", ORDER_CHANCE_3),
        "as the attenuation claim, on the times of peak |a| with bands of one sampling interval + the seed band",
        "ours: time of the largest |a| after first contact (the main shock; which collision is largest is "
        "resolution-sensitive and the ladder has no peak-time output); the study gives only windows")

    # 4. deep receivers see the event at about R1's time; alternative: they lag as the surface does
    s_close, s_tot, _ = deep_close(study, "start", ["height_m", "volume_m3"])
    close = far = total = 0
    ratios = []
    for scen, g in water.groupby("scenario"):
        g = g.set_index("receiver")
        need = SURFACE + DEEP
        if not all(r in g.index for r in need) or not all(math.isfinite(g.loc[r, "peak_time"]) for r in need):
            continue
        b = {r: unc.time("water", r, "peak_after_trigger", scen) for r in need}
        spread = g.loc["R3", "peak_time"] - g.loc["R1", "peak_time"]
        lag = {d: abs(g.loc[d, "peak_time"] - g.loc["R1", "peak_time"]) for d in DEEP}
        worst = max(DEEP, key=lambda d: lag[d])
        den_lo, den_hi = spread - b["R3"] - b["R1"], spread + b["R3"] + b["R1"]
        num_lo, num_hi = max(0.0, lag[worst] - b[worst] - b["R1"]), lag[worst] + b[worst] + b["R1"]
        total += 1
        if spread > 0:
            ratios.append(lag[worst] / spread)
        if den_lo > 0 and num_hi / den_lo <= DEEP_RATIO:
            close += 1
        elif den_hi > 0 and num_lo / den_hi > DEEP_RATIO:
            far += 1
    row("Deep receivers (R4-R6) see the event at about R1's time",
        (f"Table 14 starts: max |t(R4..R6) - t(R1)| <= 0.5 (t(R3) - t(R1)) in {fraction_text(s_close, s_tot)} "
         f"scenarios (deep windows mostly open at 20 s, before R1's)"),
        (f"same test on peak times, beyond the bands: close in {fraction_text(close, total)} scenarios, far in "
         f"{far}; median ratio {np.median(ratios) if ratios else float('nan'):.2f} ({fig('onset_times')})"),
        unc.time_text("water", "peak_after_trigger"),
        share_verdict(close, far, total),
        f"ratio = largest deep-receiver delay from R1 over the R1-R3 surface delay; close if its upper bound "
        f"(times moved by their bands) <= {DEEP_RATIO:g}, far if its lower bound > {DEEP_RATIO:g}; reproduced if "
        f">= {ORDER_SHARE:.2g} of the scenarios are close, not reproduced if > 1/3 are far, else undecided",
        "times of peak |a|: resolution-sensitive, the ladder has no peak-time output")

    # 5. ice receivers: onset delayed with distance from the fracture; alternative: no delay
    ordered = total = 0
    delays, bands = [], []
    for scen, g in ice.groupby("scenario"):
        g = g.set_index("receiver")
        if not all(r in g.index for r in ICE):
            continue
        v = [g.loc[r, "onset_after_trigger"] for r in ICE]
        if not all(math.isfinite(x) for x in v):
            continue
        b = [unc.time("ice", r, "onset_after_trigger", scen) for r in ICE]
        total += 1
        ordered += all(y >= x for x, y in zip(v, v[1:])) and v[-1] - v[0] > b[0] + b[-1]
        delays.append(v)
        bands.append(b[0] + b[-1])
    mean_delays = np.mean(delays, axis=0) if delays else np.full(len(ICE), np.nan)
    tf = calving.time_factor(summaries.gravity.iloc[0]) if len(summaries) else float("nan")
    spread = (mean_delays[-1] - mean_delays[0]) * tf
    spread_band = float(np.max(bands)) * tf if bands else float("nan")
    spread_verdict = claim_stats.within_verdict(spread, STUDY_ICE_ONSET_SPREAD_S, ICE_SPREAD_TOLERANCE, spread_band)
    order_ok = total and ordered / total >= ORDER_SHARE
    verdict = ("not testable here" if not total else "reproduced" if order_ok and spread_verdict == "reproduced"
               else "partly reproduced" if order_ok or spread_verdict == "reproduced" else "not reproduced")
    row("Ice receivers start to oscillate with a delay growing with distance from the fracture",
        ("Figs. 64-66 (h = 5 m): R1 from ~5-10 s, R2 from 20-30 s, R3 from ~40 s, R4 from 30-60 s "
         f"(R4 about {STUDY_ICE_ONSET_SPREAD_S:g} s after R1)"),
        (f"onset after the first bond break non-decreasing R1..R4 with R4 - R1 beyond the bands in {fraction_text(ordered, total)} "
         "scenarios; mean onsets " + ", ".join(f"{x:.3f}" for x in mean_delays) + " s; R4 - R1 = "
         + claim_stats.band_text(spread, spread_band, "{:.2f}") + " study-s") if delays else "no ice onsets",
        unc.time_text("ice", "onset_after_trigger") + " (x 31.6 into study-s)",
        verdict,
        f"reproduced if >= {ORDER_SHARE:.2g} of the scenarios are ordered and the study's R4 - R1 "
        f"({STUDY_ICE_ONSET_SPREAD_S:g} s) is inside ours +- ({ICE_SPREAD_TOLERANCE:g} x the study's + the band); "
        "partly: one of the two",
        (f"onset: first sample after the first bond break with |a| >= calving.analysis.onset_fraction x the "
         f"receiver's own peak after it (the start of shaking on a seismogram drawn to its own scale), resolution one "
         f"sampling interval ({summaries.sample_interval_s.iloc[0] * 1e3:.1f} ms); ice receivers (mass centres) "
         + ", ".join(f"{d:.1f}" for d in ice.groupby("receiver").distance_m.mean().reindex(list(ICE)))
         + f" m behind the cliff edge ({fig('onset_times')})")
        if len(summaries) else "")

    # 6. ice amplitudes independent of distance and volume (Table 15 text); alternative: they fall off
    kinds = [series_kind(v, b) for v, b in peak_series(ice, "ice", ICE, "scenario")]
    kinds_v = trend_kinds(ice, "ice", "volume_m3", ("height_m", "receiver"), unc)
    row("Ice signals depend neither on the falling volume nor on the distance from the fracture",
        "Section 5.3.2 below Table 15 (Table 15 ranges do not fall off from R1 to R4)",
        (f"peak |a| beyond the bands along R1..R4: {kinds.count('decreasing')} decreasing, "
         f"{kinds.count('increasing')} increasing, {kinds.count('neither')} up and down, {kinds.count('undecided')} "
         f"undecided of {len(kinds)} scenarios; over the volumes: {kinds_v.count('decreasing')} decreasing, "
         f"{kinds_v.count('increasing')} increasing, {kinds_v.count('neither')} up and down, "
         f"{kinds_v.count('undecided')} undecided of {len(kinds_v)} series"),
        unc.peak_text("ice"),
        both_verdict(no_trend_verdict(kinds), no_trend_verdict(kinds_v)),
        "as the water receivers' 'no monotonic dependence', once over the series along R1..R4 (per scenario) and "
        "once over the volumes (per height and receiver): reproduced if both are, not reproduced if either is not",
        "a fall-off from R1 to R4 in most scenarios would contradict the study's 'no dependence on distance'")

    # 7. design goals (Section 5.2); alternative: the goal fails in some scenario
    margin = summaries.main_body_margin_m.iloc[0] if len(summaries) else float("nan")
    kept_band = [unc.summary_band("main_body_kept_fraction", r.scenario, r.main_body_kept_fraction)
                 for r in okc.itertuples()]
    share_band = [unc.summary_band("largest_fragment_share", r.scenario, r.largest_fragment_share)
                  for r in okc.itertuples()]
    kept = [decide(k - KEPT_FRACTION, b) for k, b in zip(okc.main_body_kept_fraction, kept_band)]
    pieces = [breaks_into_pieces(f, s, b) for f, s, b in zip(okc.falling_fragments_ge3, okc.largest_fragment_share, share_band)]
    detached = [bool(d) for d in okc.detached]
    for claim, outcomes, ours, what in (
        ("The overhang breaks off under its own weight", detached,
         f"detached in {fraction_text(sum(detached), n_scen)} scenarios; first bond break "
         f"{okc.t_crack.min():.3f}-{okc.t_crack.max():.3f} s after release", "detached (yes/no: no band)"),
        ("The main body does not collapse", kept,
         f">= {KEPT_FRACTION:.0%} of the main body (>= {margin:g} m behind the edge) still bonded together in "
         f"{fraction_text(sum(k is True for k in kept), n_scen)}, undecided in {sum(k is None for k in kept)}; "
         f"kept {okc.main_body_kept_fraction.min():.3f}-{okc.main_body_kept_fraction.max():.3f}",
         unc.summary_text("main_body_kept_fraction")),
        ("The block breaks into pieces on hitting the water", pieces,
         f"in {fraction_text(sum(p is True for p in pieces), n_scen)} scenarios, undecided in "
         f"{sum(p is None for p in pieces)}; largest fragment {okc.largest_fragment_share.min():.2f}-"
         f"{okc.largest_fragment_share.max():.2f} of the fallen particles", unc.summary_text("largest_fragment_share")),
    ):
        row(claim, "design goal of the model (Section 5.2, Fig. 52)", ours, what,
            goal_verdict(outcomes) if n_scen else "not testable here",
            "reproduced if the goal holds in every scenario, partly in at least half, else not reproduced; a "
            "scenario within the seed band of the threshold (kept fraction 0.95, largest fragment 0.8) is "
            "undecided, and so is the verdict when the undecided scenarios could change it",
            f"snapshots: {fig('snapshots_<scenario>')}")

    # 8. contact time = free fall + break-off; alternative: contact at the free-fall time (no break-off time)
    imp = impact_table(okc)
    if len(imp):
        per_h = imp.groupby("height_m").mean(numeric_only=True)
        ours = "; ".join(f"h={h:g}: {r.t_impact_s:.2f} s (free fall {r.t_free_fall_s:.2f}, delay "
                         f"{r.impact_minus_free_fall_s:.2f} s = " + claim_stats.band_text(
                             r.impact_minus_free_fall_in_study_units_s, unc.impact(h, r.t_impact_s) * tf, "{:.1f}")
                         + " study-s)" for h, r in per_h.iterrows())
        study_delay = {h: STUDY_CONTACT_S[h] - calving.study_free_fall(h) for h in (3, 5, 10)}
        verdicts = {}
        for h, r in per_h.iterrows():
            key = study_key(h)
            if key in study_delay:
                verdicts[key] = delay_verdict(r.impact_minus_free_fall_in_study_units_s, study_delay[key],
                                              unc.impact(h, r.t_impact_s) * tf)
        row("Contact time = free fall from the fall height + the time to break off",
            ("contact at 36, 41, 55 s (3, 5, 10 m); free fall under the scripts' 9.81 mm/s2 takes "
             + ", ".join(f"{calving.study_free_fall(h):.1f}" for h in (3, 5, 10)) + " s, leaving "
             + ", ".join(f"{d:.1f}" for d in study_delay.values()) + " s to break off"),
            ours + f" ({fig('impact_times')})",
            unc.impact_text(),
            combine_heights(list(verdicts.values())) if verdicts
            else "not applicable (no fall height of the study's: 3, 5, 10 m)",
            f"per height: the study's delay inside ours +- ({DELAY_TOLERANCE:g} x the study's + the band), and zero "
            "delay (contact at the free-fall time) outside ours +- the band, else undecided; reproduced at >= 2 of "
            "the heights run, not reproduced if most are not",
            "per height: " + ", ".join(f"{h} m {v}" for h, v in verdicts.items()) + "; means over the volumes per "
            "height; study-s = our s x sqrt(g / g_study) = 31.6",
            range_study="heights 3, 5, 10 m (Section 5.2)")
    return claims_frame(rows)


# thresholds of the claims, fixed before any comparison
ALPHA = 0.05                 # a random order must be rejected at this level
ORDER_SHARE = 2 / 3          # an order claim needs this share of the scenarios ordered beyond the bands
ORDER_CHANCE_3 = 1 / 6       # chance of one given order of three values
DEEP_RATIO = 0.5             # deep receivers 'at about R1's time': delay <= 0.5 x the R1-R3 delay
ICE_SPREAD_TOLERANCE = 0.5   # R4 - R1 onset within 50 % of the study's 25 s
DELAY_TOLERANCE = 0.5        # break-off delay within 50 % of the study's
KEPT_FRACTION = 0.95         # 'main body does not collapse': >= 95 % still bonded
PIECE_SHARE = 0.8            # 'breaks into pieces': largest fragment < 80 % of the fallen particles ...
MIN_PIECES = 2               # ... or at least two fragments of >= 3 particles


def breaks_into_pieces(fragments_ge3, largest_share, band=0.0):
    """Design goal 3: True, False, or None (the largest fragment's share within `band` of PIECE_SHARE)."""
    if fragments_ge3 >= MIN_PIECES:
        return True
    return decide(PIECE_SHARE - largest_share, band)
STUDY_RANGE = "heights 3, 5, 10 m x volumes 180, 200, 220 m3 (overhangs 9-11 m; Tables 14, 15)"
LADDER_PEAK, LADDER_IMPACT = "R1_peak_acceleration_m_s2", "impact_time_s"
NO_LADDER = "no ladder run (snakemake ladder)"


def ladder_error(ladder, output, runs_model=None):
    """(relative error of `output` between the ladder's default rung and its finest, text); NaN without it."""
    if ladder is None or not len(ladder):
        return float("nan"), NO_LADDER
    f = ladder[ladder.scene == "calving"] if "scene" in ladder else ladder
    f = f[f.output == output]
    base = f[f.role.astype(str).str.startswith("default")]
    ref = f[f.role.astype(str).str.startswith("reference")]
    if not len(base) or not len(ref):
        return float("nan"), f"the ladder has no default and finest rung of {output}"
    b, r = float(base.value.iloc[0]), float(ref.value.iloc[0])
    rel = abs(b - r) / abs(r) if r else float("nan")
    model = f.engine_model.iloc[0] if "engine_model" in f else "yade"  # tables before the column: YADE's model
    same = "as these runs" if model == runs_model else "not these runs' model"
    return rel, (f"ladder {output}: default rung {base.rung.iloc[0]} vs finest {ref.rung.iloc[0]} "
                 f"{100 * rel:.0f} % (engine_model {model}, {same})")


class Bands:
    """The uncertainty bands of the claims: SEED_SD_FACTOR x the seed sd, plus the ladder's resolution error where
    the ladder measured the quantity."""

    def __init__(self, scatter, ladder, summaries):
        self.scatter = scatter if scatter is not None else SeedScatter()
        model = summaries.engine_model.iloc[0] if len(summaries) and "engine_model" in summaries else None
        self.peak_rel, self.peak_ladder = ladder_error(ladder, LADDER_PEAK, model)
        self.impact_rel, self.impact_ladder = ladder_error(ladder, LADDER_IMPACT, model)
        self.sample = float(summaries.sample_interval_s.iloc[0]) if len(summaries) else 0.0
        self.summaries = summaries

    def _seed(self, quantity, case, value):
        sd = self.scatter.band("calving", quantity, case, value) if len(self.scatter) else float("nan")
        return sd if math.isfinite(sd) else 0.0

    def peak(self, medium, receiver, scenario, value):
        ladder = self.peak_rel if math.isfinite(self.peak_rel) else 0.0
        return abs(value) * ladder + self._seed(f"{medium}_{receiver}_peak_abs", scenario, value)

    def time(self, medium, receiver, key, scenario):
        return self.sample + self._seed(f"{medium}_{receiver}_{key}", scenario, None)

    def impact(self, height, t_impact):
        ladder = self.impact_rel if math.isfinite(self.impact_rel) else 0.0
        cases = self.summaries[self.summaries.height_m == height].scenario if "scenario" in self.summaries else []
        seed = max([self._seed("t_impact", c, t_impact) for c in cases] or [0.0])
        return abs(t_impact) * ladder + seed

    def summary_band(self, quantity, scenario, value):
        return self._seed(quantity, scenario, value)

    def _seed_text(self, quantity):
        return self.scatter.text("calving", quantity) if len(self.scatter) else \
            "no seed scatter measured (snakemake uncertainty)"

    def peak_text(self, medium):
        return (f"peak |a| +- ({self.peak_ladder if math.isfinite(self.peak_rel) else NO_LADDER}) + 2 x seed sd "
                f"({self._seed_text(f'{medium}_R1_peak_abs')}, R1's shown)")

    def time_text(self, medium, key):
        return (f"+- one sampling interval ({1e3 * self.sample:.1f} ms) + 2 x seed sd "
                f"({self._seed_text(f'{medium}_R1_{key}')}, R1's shown); no ladder output for receiver times")

    def impact_text(self):
        return f"t_impact +- ({self.impact_ladder}) + 2 x seed sd ({self._seed_text('t_impact')})"

    def summary_text(self, quantity):
        return f"2 x seed sd ({self._seed_text(quantity)})"


def ranges_text(summaries):
    if not len(summaries):
        return "no scenario"
    return (f"heights {', '.join(f'{h:g}' for h in sorted(set(summaries.height_m)))} m x overhangs "
            f"{', '.join(f'{o:g}' for o in sorted(set(summaries.overhang_m)))} m (volumes "
            f"{summaries.volume_m3.min():g}-{summaries.volume_m3.max():g} m3), {len(summaries)} scenarios")


def decide(margin, band):
    """True if margin > band, False if margin < -band, None (undecided) in between."""
    return True if margin > band else False if margin < -band else None


def series_kind(values, bands):
    """'increasing' / 'decreasing' when every step is beyond the two values' bands in one direction, 'neither' when
    steps go provably up and down, else 'undecided'."""
    steps = [decide(b - a, ba + bb) for a, b, ba, bb in zip(values, values[1:], bands, bands[1:])]
    if steps and all(s is True for s in steps):
        return "increasing"
    if steps and all(s is False for s in steps):
        return "decreasing"
    if True in steps and False in steps:
        return "neither"
    return "undecided"


def trend_kinds(frame, medium, over, groups, unc):
    kinds = []
    for _, g in frame.groupby(list(groups)):
        g = g.sort_values(over)
        if len(g) >= 3:
            v = g.peak_abs.to_numpy(float)
            kinds.append(series_kind(v, [unc.peak(medium, r, s, x) for r, s, x in zip(g.receiver, g.scenario, v)]))
    return kinds


def order_verdict(kinds, want, chance):
    if not kinds:
        return "not testable here"
    n, good = len(kinds), kinds.count(want)
    against = sum(k not in (want, "undecided") for k in kinds)
    p = float(stats.binom.sf(good - 1, n, chance))
    if good / n >= ORDER_SHARE and p <= ALPHA:
        return "reproduced"
    if against / n > 1 / 3:
        return "not reproduced"
    if good / n >= ORDER_SHARE:
        return claim_stats.undecided(f"{good}/{n} ordered cannot reject a random order (p = {p:.2f})")
    return claim_stats.undecided(f"the bands overlap in {kinds.count('undecided')} of {n} scenarios")


def no_trend_verdict(kinds):
    if not kinds:
        return "not testable here"
    n = len(kinds)
    top = max(kinds.count("increasing"), kinds.count("decreasing")) / n
    if top > 2 / 3:
        return "not reproduced"
    if top <= 0.5 and kinds.count("neither") / n >= 1 / 3:
        return "reproduced"
    return claim_stats.undecided(f"the bands overlap in {kinds.count('undecided')} of {n} series")


def both_verdict(a, b):
    """A claim of two parts: reproduced if both are, not reproduced if either is not, else the open part."""
    if "not reproduced" in (a, b):
        return "not reproduced"
    if a == b == "reproduced":
        return "reproduced"
    return a if a != "reproduced" else b


def share_verdict(good, bad, total):
    if not total:
        return "not testable here"
    if good / total >= ORDER_SHARE:
        return "reproduced"
    if bad / total > 1 / 3:
        return "not reproduced"
    return claim_stats.undecided(f"the bands overlap in {total - good - bad} of {total} scenarios")


def goal_verdict(outcomes):
    n = len(outcomes)
    yes, open_ = sum(o is True for o in outcomes), sum(o is None for o in outcomes)
    low, high = verdict_share(yes / n, 1.0, 0.5), verdict_share((yes + open_) / n, 1.0, 0.5)
    return low if low == high else claim_stats.undecided(f"{open_} scenarios within the seed band of the threshold")


def delay_verdict(ours, study, band):
    if claim_stats.within_verdict(ours, study, DELAY_TOLERANCE, band) != "reproduced":
        return "not reproduced"
    if abs(ours) <= band:
        return claim_stats.undecided(f"the band +-{band:.1f} study-s holds zero delay too")
    return "reproduced"


def combine_heights(verdicts):
    good = verdicts.count("reproduced")
    bad = verdicts.count("not reproduced")
    if good >= min(2, len(verdicts)):
        return "reproduced"
    if bad > len(verdicts) / 2:
        return "not reproduced"
    why = [v for v in verdicts if v.startswith("undecided")]
    return why[0] if why else claim_stats.undecided("the heights disagree")


def surface_order(frame):
    """Study's Table 14: scenarios with R1 > R2 > R3 strictly, with R1 largest, of those with all three."""
    strict = nearest_max = total = 0
    for _, g in frame.groupby(["height_m", "volume_m3"]):
        g = g.set_index("receiver")
        if not all(r in g.index for r in SURFACE):
            continue
        v = [g.loc[r, "peak"] for r in SURFACE]
        total += 1
        strict += v[0] > v[1] > v[2]
        nearest_max += v[0] >= max(v[1], v[2])
    return strict, nearest_max, total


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
    cl = claims(metrics, summaries, table14, a.figures, SeedScatter.from_csv(a.scatter), read_ladder(a.ladder))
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
