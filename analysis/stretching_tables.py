"""Uniaxial stretching: Tables 10-12 analogs, claims and figures (study Section 4.4, Figs. 32-46).

    python -m analysis.stretching_tables --records results/runs/stretching/*.h5 --reference reference \
        --tables results/tables --figures results/figures --analysis '{"young_fit": [0.3, 0.8], ...}'
        [--scatter results/tables/seed_scatter.csv]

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

from analysis import claim_stats, stretching  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.tables import claims_frame, save_figure, table_parser, write_table  # noqa: E402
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
# Claims
#
# Every claim's test tells the claim from a plausible alternative (analysis/claim_stats.py) and carries the seed
# scatter of the numbers it reads (analysis/uncertainty.py, `--scatter`); the thresholds below are fixed before
# any comparison. Without a seed-scatter table the intervals come from the fits' own residuals (wide with three
# points) and the uncertainty column says so.

SCENE = "stretching"
WEAK_K_SLOPE = 0.25        # 'weakly dependent on k': log-log slope of strength vs normalK inside +-0.25
STRONG_K_SLOPE = 0.5       # 'strong increase with k': slope >= 0.5 (10 x k gives >= 3.2 x strength)
STRONG_EP_SLOPE = 0.5      # 'max Epot strongly dependent on k': log-log slope of max Epot vs normalK >= 0.5
CONSTANT_SLOPE = 0.125     # 'about constant in velocity': log-log slope inside +-0.125 (5-50 mm/s: <= 1.33 x)
CV_TOLERANCE = 0.2         # 'independent of velocity and k': coefficient of variation <= 0.2 + the seed scatter
CV_PARTLY = 0.4            # ... partly: <= 0.4 + the seed scatter
TYPE_I_GROUP_SHARE = 2 / 3  # type I marks a group: at least 2/3 of its runs type I ...
TYPE_I_ALPHA = 0.05        # ... and the grouping beats shuffled labels (one-sided permutation p <= 0.05)
PERMUTATIONS = 4999
STUDY_RANGE = "models A-G, velocities 5, 10, 50 mm/s (Tables 11, 12)"


def verdict(good, partly):
    return "reproduced" if good else "partly reproduced" if partly else "not reproduced"


def case_id(model, velocity_mm_s):
    """The run id the seed-scatter table names a stretching case by: 'A_v5'."""
    return f"{model}_v{velocity_mm_s:g}"


def rel_sigmas(frame, quantity, scatter):
    """Relative seed sd of `quantity` per row (its own case, else the pooled one); None without any."""
    if scatter is None or not len(scatter):
        return None
    s = np.array([scatter.rel_sd(SCENE, quantity, case_id(m, v)) for m, v in zip(frame.model, frame.velocity_mm_s)])
    return s if np.all(np.isfinite(s)) and len(s) else None


def scatter_text(scatter, quantity):
    if scatter is None or not len(scatter):
        return "no seed scatter measured (snakemake uncertainty): intervals from the fit residuals only"
    return scatter.text(SCENE, quantity)


def band_verdict(slope, low, high):
    """'Inside [low, high]' (reproduced) against 'outside' (not reproduced); undecided when the interval straddles
    a bound."""
    if not np.isfinite(slope.slope):
        return "not testable here"
    if low <= slope.lo and slope.hi <= high:
        return "reproduced"
    if slope.lo > high or slope.hi < low:
        return "not reproduced"
    return claim_stats.undecided(f"the slope's 95 % interval {slope.lo:.2f} to {slope.hi:.2f} straddles "
                                 f"{low:g} or {high:g}")


def at_least_verdict(slope, bound):
    """'Slope >= bound' (reproduced) against 'slope < bound'; partly when it is provably positive but below."""
    if not np.isfinite(slope.slope):
        return "not testable here"
    if slope.lo >= bound:
        return "reproduced"
    if slope.hi < bound:
        return "partly reproduced" if slope.lo > 0 else "not reproduced"
    return claim_stats.undecided(f"the slope's 95 % interval {slope.lo:.2f} to {slope.hi:.2f} holds {bound:g}")


def combine(verdicts):
    """One verdict over models: reproduced if all are, partly if some are, not reproduced if most are not, else
    undecided."""
    if not verdicts:
        return "not testable here"
    good = sum(v == "reproduced" for v in verdicts)
    bad = sum(v == "not reproduced" for v in verdicts)
    if good == len(verdicts):
        return "reproduced"
    if good:
        return "partly reproduced"
    if bad > len(verdicts) / 2:
        return "not reproduced"
    return claim_stats.undecided(f"{len(verdicts) - bad} of {len(verdicts)} models undecided")


def log_pooled(frame, x, y, group, quantity, scatter):
    """Pooled log-log slope of frame[y] against frame[x] within groups; sigma of log y = the relative seed sd."""
    sel = frame[(frame[x] > 0) & (frame[y] > 0)]
    sigma = rel_sigmas(sel, quantity, scatter)
    return claim_stats.within_group_slope(np.log(sel[x]), np.log(sel[y]), sel[group], sigma), len(sel)


def exponent_of(sel, column, quantity, scatter):
    sel = sel[(sel[column] > 0)].sort_values("velocity_mm_s")
    rel = rel_sigmas(sel, quantity, scatter)
    sigma = None if rel is None else rel * sel[column].to_numpy()
    return claim_stats.power_exponent(sel.velocity_mm_s, sel[column], sigma, offset=False)


def type_i_test(frame, weakest, fastest):
    """Share of type I inside the claimed group (weakest models or the fastest pull) and outside, and the
    one-sided permutation p-value of the difference against shuffled group labels."""
    values = (frame.crack_type == "I").to_numpy(float)
    labels = (frame.model.isin(weakest) | (frame.velocity_mm_s == fastest)).to_numpy()
    inside = values[labels].mean() if labels.any() else np.nan
    outside = values[~labels].mean() if (~labels).any() else np.nan
    if not (labels.any() and (~labels).any()):
        return inside, outside, np.nan

    def statistic(v, lab):
        return v[lab].mean() - v[~lab].mean()
    return inside, outside, claim_stats.permutation_pvalue(statistic, values, labels, n=PERMUTATIONS)


def type_i_verdict(inside, outside, p):
    if not np.isfinite(inside):
        return "not testable here"
    if inside < 0.5 or (np.isfinite(outside) and outside > 0.5):
        return "not reproduced"
    if inside >= TYPE_I_GROUP_SHARE and np.isfinite(p) and p <= TYPE_I_ALPHA:
        return "reproduced"
    return claim_stats.undecided(f"the grouping does not beat shuffled labels (p = {p:.2f})" if np.isfinite(p)
                                 else "no run outside the group")


def cv_verdict(cv, rel_sd):
    """'Independent of velocity and k': the spread over the runs (cv) is not larger than the tolerance plus what the
    seed scatter allows; undecided when the seed scatter alone exceeds the tolerance."""
    if not np.isfinite(cv):
        return "not testable here"
    band = claim_stats.SEED_SD_FACTOR * rel_sd if np.isfinite(rel_sd) else 0.0
    if cv <= CV_TOLERANCE + band:
        if band >= CV_TOLERANCE:
            return claim_stats.undecided(f"the seed scatter alone ({band:.2f}) exceeds the tolerance {CV_TOLERANCE:g}")
        return "reproduced"
    return "partly reproduced" if cv <= CV_PARTLY + band else "not reproduced"


def ranges_text(frame):
    if not len(frame):
        return "no run at the study's velocities"
    models = sorted(set(frame.model), key=lambda m: frame[frame.model == m].normalK.iloc[0])
    speeds = sorted(set(frame.velocity_mm_s))
    return (f"models {', '.join(models)} (normalK {frame.normalK.min():g}-{frame.normalK.max():g}), velocities "
            + ", ".join(f"{v:g}" for v in speeds) + f" mm/s ({len(frame)} runs)")


def study_frame(study_strength, models, speeds):
    """Table 11 as rows (model, velocity_mm_s, strength_MPa, normalK) for the study's own test."""
    rows = [{"model": m, "velocity_mm_s": float(v), "strength_MPa": float(study_strength.loc[int(v), m])}
            for m in models for v in speeds if m in study_strength.columns and int(v) in study_strength.index]
    return pd.DataFrame(rows, columns=["model", "velocity_mm_s", "strength_MPa"])


def claims(strength, cracks, young, study_strength, study_types, scatter=None):
    """The Section 4.4.3 claims. `scatter`: an analysis.uncertainty.SeedScatter (None or empty: no seed scatter)."""
    ok = strength[strength.status == "ok"]
    speeds = sorted(v for v in ok.velocity_mm_s.unique()
                    if abs(v - round(v)) < 1e-9 and int(round(v)) in study_strength.index)
    twins = set(ok.model[ok.study_twin]) if "study_twin" in ok else set(ok.model)
    weak = [m for m in ("A", "B", "C") if m in twins]
    stiff = [m for m in ("E", "F", "G") if m in twins]
    no_speed = None if speeds else "not applicable (no pull at a velocity of the study's Table 11: 5, 10, 50 mm/s)"
    not_applicable = ("not applicable (no model of the study's Table 10 with its normalK)" if not twins else
                      "not applicable (no pull at a velocity of the study's Table 11: 5, 10, 50 mm/s)"
                      if not speeds else None)
    pulls = ok[ok.velocity_mm_s.isin(speeds)]
    study_k = {m: float(ok[ok.model == m].normalK.iloc[0]) for m in twins}
    rows = []

    def row(claim, study, ours, uncertainty, range_ours, verdict_, test, note, range_study=STUDY_RANGE):
        rows.append({"claim": claim, "study": study, "ours": ours, "uncertainty": uncertainty,
                     "range_study": range_study, "range_ours": range_ours, "verdict": verdict_, "test": test,
                     "note": note})

    def with_k(frame):
        return frame.assign(normalK=[study_k.get(m, np.nan) for m in frame.model])

    # 1. strength weakly dependent on k for the weak models; alternative: a strong increase with k
    sel = pulls[pulls.model.isin(weak)]
    slope, n = log_pooled(sel, "normalK", "strength_MPa", "velocity_mm_s", "strength_Pa", scatter)
    st_slope, _ = log_pooled(with_k(study_frame(study_strength, weak, speeds)), "normalK", "strength_MPa",
                             "velocity_mm_s", "strength_Pa", None)
    ratios = {v: sel[sel.velocity_mm_s == v].strength_MPa.max() / sel[sel.velocity_mm_s == v].strength_MPa.min()
              for v in speeds if (sel.velocity_mm_s == v).sum() >= 2}
    row("strength weakly dependent on k for weak models A-C (Table 11, Fig. 32-34)",
        f"Table 11 A-C: pooled log-log slope of strength vs normalK {st_slope.slope:.3f}; max/min "
        + ", ".join(f"{v:g} mm/s {study_strength.loc[int(v), weak].max() / study_strength.loc[int(v), weak].min():.3f}"
                    for v in speeds) if weak and speeds else "max/min strength over A-C about 1.01",
        (f"pooled {slope.text()}; max/min " + ", ".join(f"{v:g} mm/s {r:.3g}" for v, r in ratios.items()))
        if len(weak) >= 2 else "fewer than two weak models",
        f"slope interval from {n} runs; {scatter_text(scatter, 'strength_Pa')}",
        ranges_text(sel),
        not_applicable or (band_verdict(slope, -WEAK_K_SLOPE, WEAK_K_SLOPE) if len(weak) >= 2 else "not testable here"),
        f"weak = the 95 % interval of the log-log slope of strength vs normalK (one intercept per velocity) inside "
        f"+-{WEAK_K_SLOPE:g}; not reproduced if it lies outside; alternative: strong increase (slope >= "
        f"{STRONG_K_SLOPE:g}, the stiff models' claim)",
        "normalK of C is 10 x A's; figure stretching_stress_strain.png")

    # 2. strength almost linear in velocity for the weak models; alternatives: exponents 0.5 and 2
    exps = {m: exponent_of(pulls[pulls.model == m], "strength_MPa", "strength_Pa", scatter) for m in weak}
    st_exps = {m: claim_stats.power_exponent(speeds, [study_strength.loc[int(v), m] for v in speeds], offset=False)
               for m in weak}
    row("strength almost linear in velocity for weak models A-C (dynamic strengthening, Table 11)",
        "Table 11: exponent p of strength = a v^p: " + ", ".join(f"{m} {e.p:.2f}" for m, e in st_exps.items()),
        "; ".join(f"{m} {e.text()}" for m, e in exps.items()) if exps else "no weak model",
        f"profile intervals of p from the velocities per model; {scatter_text(scatter, 'strength_Pa')}",
        ranges_text(pulls[pulls.model.isin(weak)]),
        not_applicable or (combine([claim_stats.linearity_verdict(e) for e in exps.values()])
                           if len(speeds) >= 2 and exps else "not testable here"),
        "per model: reproduced if p = 1 is inside the exponent's 95 % interval and 0.5 and 2 are outside "
        "(claim_stats.linearity_verdict); over A-C: reproduced if every model is, partly if some are",
        "figure stretching_stress_strain.png")

    # 3. strong increase of strength with k for the stiff models; alternative: a weak dependence
    sel = pulls[pulls.model.isin(stiff)]
    slope, n = log_pooled(sel, "normalK", "strength_MPa", "velocity_mm_s", "strength_Pa", scatter)
    st_slope, _ = log_pooled(with_k(study_frame(study_strength, stiff, speeds)), "normalK", "strength_MPa",
                             "velocity_mm_s", "strength_Pa", None)
    label = f"{stiff[0]}-{stiff[-1]}" if stiff else "E-G"
    ratio = {}
    for v in speeds if len(stiff) >= 2 else ():
        at = sel[sel.velocity_mm_s == v].set_index("model").strength_MPa
        ratio[v] = at.get(stiff[-1], np.nan) / at.get(stiff[0], np.nan)
    row(f"strong increase of strength with k for stiff models {label} (Table 11)",
        (f"Table 11 {label}: pooled log-log slope {st_slope.slope:.2f}; {stiff[-1]}/{stiff[0]} "
         + ", ".join(f"{v:g} mm/s {study_strength.loc[int(v), stiff[-1]] / study_strength.loc[int(v), stiff[0]]:.2f}"
                     for v in speeds)) if len(stiff) >= 2 and speeds else "G/E about 9 at 5 and 10 mm/s",
        (f"pooled {slope.text()}; {stiff[-1]}/{stiff[0]} " + ", ".join(f"{v:g} mm/s {r:.2f}" for v, r in ratio.items()))
        if len(stiff) >= 2 else "fewer than two stiff models run",
        f"slope interval from {n} runs; {scatter_text(scatter, 'strength_Pa')}",
        ranges_text(sel),
        not_applicable or (at_least_verdict(slope, STRONG_K_SLOPE) if len(stiff) >= 2 else "not testable here"),
        f"strong = the 95 % interval of the log-log slope of strength vs normalK (one intercept per velocity) above "
        f"{STRONG_K_SLOPE:g}; partly: provably positive but below; not reproduced: not provably positive and below",
        "normalK of G is 10 x E's")

    # 4. type I for the weakest models and for high velocity; alternative: type I regardless of model and velocity
    ct = cracks[(cracks.status == "ok") & cracks.velocity_mm_s.isin(speeds)]
    ct = ct[ct.model.isin(twins)]
    fastest = max(speeds) if speeds else np.nan
    inside, outside, p = type_i_test(ct, ["A", "B"], fastest)
    study_rows = pd.DataFrame([{"model": m, "velocity_mm_s": float(v), "crack_type": study_types.loc[v, m]}
                               for v in study_types.index for m in study_types.columns])
    s_in, s_out, s_p = type_i_test(study_rows, ["A", "B"], float(study_types.index.max()))
    matches = int((ct.match == "yes").sum())
    row("type I cracking for the weakest models and for high velocity (Table 12)",
        f"Table 12: type I in {s_in:.0%} of A, B or {study_types.index.max()} mm/s runs, {s_out:.0%} of the others; "
        f"same test: permutation p = {s_p:.3f}, {study_verdict(type_i_verdict(s_in, s_out, s_p))}",
        (f"type I in {inside:.0%} of A, B or {fastest:g} mm/s runs, {outside:.0%} of the other runs "
         f"({len(ct)} runs, {int((ct.crack_type == 'I').sum())} type I); permutation p = {p:.3f}; type equal to the "
         f"study's in {matches}/{len(ct)} runs") if len(ct) else "",
        f"permutation p from {PERMUTATIONS} shuffles of the group labels over our runs; crack type per seed not "
        "measured (the classifier's verdict on one packing)",
        ranges_text(ct),
        not_applicable or type_i_verdict(inside, outside, p),
        f"reproduced = >= {TYPE_I_GROUP_SHARE:.2g} of the group (A, B or the fastest pull) type I and the grouping "
        f"beats shuffled labels (one-sided p <= {TYPE_I_ALPHA:g}); not reproduced if < half of the group or > half "
        "of the other runs are type I (type I is then no mark of the group); else undecided",
        "classifier analysis/stretching.py (thresholds in config stretching.classifier); figures "
        "stretching_stress_strain.png, stretching_snapshots.png")

    # 5, 8. strain at the energy peaks independent of velocity and k; alternative: a spread the seeds cannot make
    for column, quantity, claim, study, fig in (
            ("strain_at_ek_peak", "strain_at_ek_peak",
             "strain at the kinetic-energy peak independent of velocity and k (Figs. 35-37)",
             "'in real numbers the strain is almost the same for all simulations'", "stretching_kinetic_energy.png"),
            ("strain_at_ep_peak", "strain_at_ep_peak",
             "strain at the potential-energy peak independent of velocity and k (Figs. 38-40)",
             "'the strain for which peak of energy occurs seems not to depend on the stretching velocity and k'",
             "stretching_potential_energy.png")):
        cv = stretching.coefficient_of_variation(pulls[column])
        rel = scatter.rel_sd(SCENE, quantity) if scatter is not None and len(scatter) else np.nan
        row(claim, study,
            (f"strain {pulls[column].min():.3g}-{pulls[column].max():.3g}, coefficient of variation {cv:.2f} over "
             f"{len(pulls)} runs") if len(pulls) else "",
            (f"seed scatter allows a coefficient of variation of {claim_stats.SEED_SD_FACTOR * rel:.3f} "
             f"({scatter_text(scatter, quantity)})" if np.isfinite(rel) else
             scatter_text(scatter, quantity).split(":")[0] + ": the test is cv <= the tolerance alone"),
            ranges_text(pulls),
            cv_verdict(cv, rel) if np.isfinite(cv) else (no_speed or "not testable here"),
            f"independent = coefficient of variation over the runs <= {CV_TOLERANCE:g} + {claim_stats.SEED_SD_FACTOR:g} "
            f"x the seed's relative sd; partly <= {CV_PARTLY:g} + the same; undecided if the seed band alone exceeds "
            f"{CV_TOLERANCE:g}", f"figure {fig}")

    # 6. max kinetic energy about linear in velocity; alternatives: exponents 0.5 and 2
    models = sorted(set(pulls.model), key=lambda m: pulls[pulls.model == m].normalK.iloc[0])
    ek = {m: exponent_of(pulls[pulls.model == m], "max_ek_J", "max_ek_J", scatter) for m in models
          if (pulls.model == m).sum() >= 3}
    ek_verdicts = {m: claim_stats.linearity_verdict(e) for m, e in ek.items()}
    row("max kinetic energy about linear in velocity (Fig. 45)", "'almost linear dependence' for every k",
        "exponent p of max Ek = a v^p: " + "; ".join(f"{m} {e.p:.2f} ({e.lo:.2f} to {e.hi:.2f})" for m, e in ek.items()),
        f"profile intervals of p per model (3 velocities, 1 dof); {scatter_text(scatter, 'max_ek_J')}",
        ranges_text(pulls),
        combine(list(ek_verdicts.values())) if ek else (no_speed or "not testable here"),
        "per model: reproduced if p = 1 is inside the exponent's 95 % interval and 0.5 and 2 outside; over the models: "
        "reproduced if every model is, partly if some are, not reproduced if most are not",
        "per model: " + ", ".join(f"{m} {v}" for m, v in ek_verdicts.items()) + "; figure stretching_max_energies.png")

    # 7. max potential energy about constant in velocity; alternative: it grows with velocity
    ep = {}
    for m in models:
        sel = pulls[(pulls.model == m) & (pulls.max_ep_J > 0)]
        if len(sel) >= 3:
            rel = rel_sigmas(sel, "max_ep_J", scatter)
            ep[m] = claim_stats.linear_fit(np.log(sel.velocity_mm_s), np.log(sel.max_ep_J), rel)
    ep_verdicts = {m: band_verdict(s, -CONSTANT_SLOPE, CONSTANT_SLOPE) for m, s in ep.items()}
    spans = {m: pulls[pulls.model == m].max_ep_J.max() / pulls[pulls.model == m].max_ep_J.min() for m in ep}
    row("max potential energy about constant in velocity (Fig. 46)",
        "'almost constant'; e.g. 200 000 N/mm: about 80 000 (printed as J) at 5-50 mm/s",
        "log-log slope of max Epot vs velocity: " + "; ".join(f"{m} {s.slope:.2f} ({s.lo:.2f} to {s.hi:.2f}), max/min "
                                                             f"{spans[m]:.2f}" for m, s in ep.items()),
        f"slope intervals per model (3 velocities); {scatter_text(scatter, 'max_ep_J')}",
        ranges_text(pulls),
        combine(list(ep_verdicts.values())) if ep else (no_speed or "not testable here"),
        f"per model: constant = the 95 % interval of the log-log slope of max Epot vs velocity inside "
        f"+-{CONSTANT_SLOPE:g} (5-50 mm/s: <= 1.33 x); not reproduced outside; over the models as claim 6",
        "per model: " + ", ".join(f"{m} {v}" for m, v in ep_verdicts.items()) + "; figure stretching_max_energies.png")

    # 9. max potential energy strongly dependent on k; alternative: weakly or not
    slope, n = log_pooled(pulls, "normalK", "max_ep_J", "velocity_mm_s", "max_ep_J", scatter)
    row("max potential energy strongly dependent on k (Figs. 38-40)",
        "'the maximum value of potential energy strongly depends on elastic stiffness'",
        f"pooled log-log {slope.text()} of max Epot vs normalK" if len(pulls) else "",
        f"slope interval from {n} runs; {scatter_text(scatter, 'max_ep_J')}",
        ranges_text(pulls),
        at_least_verdict(slope, STRONG_EP_SLOPE) if len(pulls) else (no_speed or "not testable here"),
        f"strong = the 95 % interval of the log-log slope of max Epot vs normalK (one intercept per velocity) above "
        f"{STRONG_EP_SLOPE:g}; partly: provably positive but below; not reproduced: not provably positive and below",
        "figure stretching_max_energies.png")
    return claims_frame(rows)


def study_verdict(v):
    return {"reproduced": "the test passes on the study's own table"}.get(v, f"on the study's own table: {v}")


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
    scatter = SeedScatter.from_csv(a.scatter)
    write_table(claims(strength, cracks, young, study_strength, study_types, scatter), f"{t}/stretching_claims.csv")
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
