"""Uniaxial compression tables, claims and figures beside the study's Tables 2, 4, 6 and 7.

    python -m analysis.uniaxial_tables --records results/runs/uniaxial_compression/*.h5 \
        --reference reference --tables results/tables --figures results/figures \
        [--scatter results/tables/seed_scatter.csv]

Writes uniaxial_micro_macro.{csv,md}, uniaxial_energy_shares.{csv,md}, uniaxial_claims.csv and the
figures uniaxial_stress_strain_{940,2260}.png, uniaxial_energy_shares.png,
uniaxial_micro_vs_macro_young.png. Unstable runs are listed but never enter a fit or a claim.

Any parameter sets tabulate, not only the study's (README "Your own material"): a set without a study twin
(its set_id is not one of Tables 2 and 4) gets empty study columns and the verdict "no study value"; the
energy shares are written for the sets that broke, with a line "no set broke" when none did; a claim that
needs data the runs do not have says "not applicable (why)".
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis import uniaxial  # noqa: E402
from analysis.claim_stats import (SEED_SD_FACTOR, band_text, bounded_verdict, equivalence_verdict,  # noqa: E402
                                  linear_fit, permutation_pvalue, sign_verdict, undecided, within_group_slope,
                                  within_verdict)
from analysis.records import read_record  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402
from analysis.tables import claims_frame, save_figure, table_parser, write_table  # noqa: E402

MPA, GPA = 1e6, 1e9
NO_STUDY = "no study value"
ENERGY_KINDS = ("bending", "normal", "shear", "twisting", "kinetic_linear", "kinetic_rotational")
ENERGY_COLUMNS = (["set_id", "broke", "study_broke", "cohesion_MPa"]
                  + [f"{p}{k}_pct" for k in ENERGY_KINDS for p in ("", "study_")] + ["verdict", "engine_model"])


def study_tables(reference):
    """The study's Tables 2+4 (micro/macro), 6 (potential shares) and 7 (kinetic shares), keyed by set_id."""
    macro = pd.concat([pd.read_csv(os.path.join(reference, f))
                       for f in ("table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv")])
    key = lambda d: "d" + d.density_kg_m3.astype(int).astype(str) + "_t" + d.test.astype(int).map("{:02d}".format)  # noqa: E731
    macro["set_id"] = key(macro)
    potential = pd.read_csv(os.path.join(reference, "table6_uniaxial_potential_energy_shares.csv"))
    potential["set_id"] = key(potential)
    kinetic = pd.read_csv(os.path.join(reference, "table7_uniaxial_kinetic_energy_shares.csv"))
    kinetic["set_id"] = key(kinetic)
    return macro.set_index("set_id"), potential.set_index("set_id"), kinetic.set_index("set_id")


def outcome_verdict(ours, study):
    """Per-set verdict of micro_macro: did the set break (or not) as in the study?"""
    if study is None:
        return NO_STUDY
    if ours == "unstable":
        return "unstable here"
    return "same outcome as the study" if bool(ours) == bool(study) else "outcome differs from the study"


def study_twin(r, macro_ref):
    """The study's row of Tables 2/4 for a run of the same set_id and the same micro parameters, else None.

    The study's values are read as the project does (micro E and cohesion in MPa, README): a row of one's
    own that reuses a study set_id with other parameters is no twin."""
    if r["set_id"] not in macro_ref.index:
        return None
    ref = macro_ref.loc[r["set_id"]]
    pairs = ((r["density"], ref.density_kg_m3), (r["micro_young_Pa"], ref.micro_young_MPa * MPA),
             (r["micro_poisson"], ref.micro_poisson), (r["cohesion_Pa"], ref.micro_cohesion * MPA),
             (r["tan_angle"], ref.micro_tan_friction))
    return ref if all(abs(a - b) <= 1e-9 * max(abs(b), 1e-300) for a, b in pairs) else None


def micro_macro_table(results, macro_ref, broke_ref):
    """One row per set; the study's columns stay empty for a set that is not one of its Tables 2 and 4."""
    rows = []
    for r in results:
        ref = study_twin(r, macro_ref)
        broke = r["broke"] if r["status"] == "ok" else "unstable"
        study_broke = (r["set_id"] in broke_ref) if ref is not None else None
        stable = r["status"] == "ok"
        ours_e = r.get("macro_young_Pa", np.nan) / GPA if stable else np.nan
        ours_nu = r.get("macro_poisson", np.nan) if stable else np.nan
        micro_e_gpa = r["micro_young_Pa"] / GPA
        rows.append({
            "set_id": r["set_id"],
            "density_kg_m3": r["density"],
            "micro_young_GPa": micro_e_gpa,
            "micro_poisson": r["micro_poisson"],
            "cohesion_MPa": r["cohesion_Pa"] / MPA,
            "tan_angle": r["tan_angle"],
            "macro_young_GPa": ours_e,
            "study_macro_young_GPa": ref.macro_young_GPa if ref is not None else np.nan,
            "macro_over_micro_young": ours_e / micro_e_gpa,
            "study_macro_over_micro_young": (ref.macro_young_GPa / micro_e_gpa) if ref is not None else np.nan,
            "macro_poisson": ours_nu,
            "study_macro_poisson": ref.macro_poisson if ref is not None else np.nan,
            "macro_young_platen_GPa": r.get("macro_young_platen_Pa", np.nan) / GPA if stable else np.nan,
            "fit_r2": r.get("macro_young_fit_r2", np.nan),
            "peak_stress_MPa": r.get("peak_stress_Pa", np.nan) / MPA if stable else np.nan,
            "strain_at_peak": r.get("strain_at_peak", np.nan) if stable else np.nan,
            "broke": broke,
            "study_broke": study_broke,
            "verdict": outcome_verdict(broke, study_broke),
            "status": r["status"],
            "stop_reason": r["stop_reason"],
            "engine_model": r.get("engine_model", "yade"),
            "breaking_rule": r["breaking_rule"],
            "particles": r["particles"],
            "steps": r["steps"],
            "dt_s": r["dt"],
            "dt_limited_by": r["dt_limited_by"],
            "dt_over_eq21": r["dt"] / r["dt_bound_eq21"],
            "velocity_over_c": r["velocity_over_c"],
            "wave_transits_to_peak": r["wave_transits_to_peak"],
            "wall_seconds": r["wall_seconds"],
        })
    return pd.DataFrame(rows)


def energy_verdict(row, in_study, ours):
    """Per-row verdict: the ranking of the four potential-energy shares, ours against the study's."""
    if not in_study:
        return NO_STUDY if row["study_broke"] is None else f"{NO_STUDY} (the study's set did not break)"
    if not ours:
        return "did not break here"
    kinds = ("normal", "shear", "bending", "twisting")
    if any(not np.isfinite(row[f"study_{k}_pct"]) for k in kinds):
        return NO_STUDY
    rank = lambda prefix: sorted(kinds, key=lambda k: -row[f"{prefix}{k}_pct"])  # noqa: E731
    return "same ranking as the study" if rank("") == rank("study_") else "ranking differs from the study"


# energy share: (the record's energy, its column in the study's Table 6 (potential) or Table 7 (kinetic))
SHARE_COLUMNS = {"bending": ("E_bending", "bending_pct"), "normal": ("E_normal", "normal_pct"),
                 "shear": ("E_shear", "shearing_pct"), "twisting": ("E_twisting", "twisting_pct"),
                 "kinetic_linear": ("Ek_linear", "linear_pct"), "kinetic_rotational": ("Ek_rotational", "rotational_pct")}


def energy_table(results, potential_ref, kinetic_ref, twins=None):
    """Shares for the samples that broke here or in the study, ours beside the study's.

    A set without a study twin appears only if it broke here (empty study columns, verdict 'no study
    value'); when none of the sets broke, a last line says so (set_id 'none', verdict 'no set broke')."""
    twins = set(potential_ref.index) if twins is None else set(twins)
    rows = []
    for r in results:
        in_study = r["set_id"] in potential_ref.index and r["set_id"] in twins
        ours = r["status"] == "ok" and r["broke"]
        if not (ours or in_study):
            continue
        row = {"set_id": r["set_id"], "broke": r["broke"] if r["status"] == "ok" else "unstable",
               "study_broke": in_study if r["set_id"] in twins else None, "cohesion_MPa": r["cohesion_Pa"] / MPA}
        for name, (ours_key, study_key) in SHARE_COLUMNS.items():
            row[f"{name}_pct"] = r.get(f"share_{ours_key}", np.nan) if ours else np.nan
            ref = potential_ref if study_key in potential_ref.columns else kinetic_ref
            row[f"study_{name}_pct"] = ref.loc[r["set_id"], study_key] if r["set_id"] in ref.index else np.nan
        row["verdict"] = energy_verdict(row, in_study, ours)
        row["engine_model"] = r.get("engine_model", "yade")  # the bending share is ESyS's e_pot_bend with esys
        rows.append(row)
    if not any(r["status"] == "ok" and r["broke"] for r in results):
        rows.append({"set_id": "none", "broke": False, "study_broke": None, "cohesion_MPa": np.nan,
                     "verdict": f"no set broke (of {len(results)} runs): no breaking range, no energy shares"})
    return pd.DataFrame(rows, columns=ENERGY_COLUMNS)


# ---------------------------------------------------------------------------------------------
# Claims (Section 4.2.4). Thresholds are fixed here, before any comparison; every number a verdict reads carries
# its uncertainty band (claim_stats.SEED_SD_FACTOR x its seed sd, analysis/uncertainty.py).
SCENE = "uniaxial_compression"  # the scene's name in the seed-scatter table
PARAMETERS = ["density_kg_m3", "micro_young_GPa", "micro_poisson", "cohesion_MPa", "tan_angle"]  # a set's identity
PROPORTIONAL_TOL = 0.05         # 'proportional': the log-log slope's 95 % interval within 1 +- this
RATIO_TOL = 0.2                 # macro E / micro E: ours within this relative tolerance (+ band) of the study's
COHESION_SPREAD = 0.05          # 'unchanged': largest relative spread (max - min) / mean of macro E in a group
SHEAR_OVER_ROTATION = 5.0       # '>>': shear share more than this x max(bending, twisting)
LINEAR_DOMINANCE = 50.0         # 'dominates': every broken sample's linear kinetic share above this (%)
COHESION_GROUP_GAP = 5.0        # the cohesion grouping: high-cohesion linear share this many points lower
COHESION_SPLIT_MPA = 1e4        # the study's two groups: cohesion >= 10^4 MPa vs below
ALPHA = 0.05                    # permutation test of a grouping
PERMUTATION_SEED = 0


def not_applicable(why):
    return f"not applicable ({why})"


def _scatter(scatter):
    if scatter is None:
        from analysis.uncertainty import SeedScatter

        return SeedScatter()
    return scatter


def _uncertainty(scatter, quantity, *args):
    return scatter.band_note(SCENE, quantity, *args)


def _key(row):
    return tuple(float(f"{float(row[c]):.12g}") for c in PARAMETERS)


def identical_sets(frame):
    """Groups (lists of set_ids, in table order) of two or more rows with the same PARAMETERS."""
    groups = {}
    for _, row in frame.iterrows():
        groups.setdefault(_key(row), []).append(row["set_id"])
    return [ids for ids in groups.values() if len(ids) > 1]


def study_contradictions(micro_macro):
    """The study's identical sets with different outcomes (its Tables 3/5): [(set_ids, [study_broke, ...])]."""
    twins = micro_macro[micro_macro.study_broke.notna()]
    broke = dict(zip(twins.set_id, twins.study_broke.astype(bool)))
    out = []
    for ids in identical_sets(twins):
        outcomes = [broke[i] for i in ids]
        if len(set(outcomes)) > 1:
            out.append((ids, outcomes))
    return out


def merge_identical(frame, value):
    """One row per distinct parameter set: set_id joined with '=', `value` the mean over the identical sets (ours
    are deterministic: identical sets give one value; the study's can differ)."""
    rows = []
    data = frame.dropna(subset=[value])
    for _, group in data.groupby(PARAMETERS, sort=False):
        row = group.iloc[0].copy()
        row["set_id"] = "=".join(group.set_id)
        row[value] = group[value].mean()
        rows.append(row)
    return pd.DataFrame(rows, columns=frame.columns)


def loglog_slope(frame, x, y, rel_sd=None):
    """Log-log slope of y on x with its 95 % interval (claim_stats.linear_fit; `rel_sd`: each point's relative seed
    sd, a column of `frame`)."""
    data = frame.replace([np.inf, -np.inf], np.nan).dropna(subset=[x, y])
    data = data[(data[x] > 0) & (data[y] > 0)]
    if data[x].nunique() < 2:
        return None
    sigma = None if rel_sd is None else data[rel_sd].to_numpy() / np.log(10)
    if sigma is not None and not np.all(np.isfinite(sigma) & (sigma > 0)):
        sigma = None
    return linear_fit(np.log10(data[x]), np.log10(data[y]), sigma)


def paired_effect(frame, vary, fixed, value):
    """Groups of sets that differ only in `vary` (equal `fixed`): [(set_ids, vary values, values)], sorted by vary."""
    effects = []
    data = frame.dropna(subset=[value])
    for _, group in data.groupby(fixed):
        if group[vary].nunique() < 2:
            continue
        ordered = group.sort_values(vary)
        effects.append((ordered.set_id.tolist(), ordered[vary].tolist(), ordered[value].to_numpy()))
    return effects


def _largest_spread(effects):
    spreads = [(float(np.ptp(v) / np.mean(v)), ids) for ids, _, v in effects]
    return max(spreads) if spreads else (np.nan, [])


def _falling_nu(frame, value, scatter_rel=None):
    """Merged groups of fixed (density, micro E, cohesion, tan) with two micro nu or more, and the pooled
    within-group slope of ln(value) on nu."""
    merged = merge_identical(frame, value)
    effects = paired_effect(merged, "micro_poisson", ["density_kg_m3", "micro_young_GPa", "cohesion_MPa",
                                                      "tan_angle"], value)
    xs, ys, gs = [], [], []
    for k, (_, nus, v) in enumerate(effects):
        xs += list(nus)
        ys += list(np.log(v))
        gs += [k] * len(v)
    sigma = None if scatter_rel is None or not np.isfinite(scatter_rel) else np.full(len(ys), scatter_rel)
    slope = within_group_slope(xs, ys, gs, sigma) if effects else None
    return effects, slope


def _groups_text(effects, fmt="{:.3g}"):
    return "; ".join(f"{'/'.join(ids)}: " + "/".join(fmt.format(x) for x in v) for ids, _, v in effects)


def _kinetic_grouping(values, cohesion):
    """Mean linear share below the split minus above it, and its permutation p-value (shuffled cohesion labels)."""
    values, high = np.asarray(values, float), np.asarray(cohesion, float) >= COHESION_SPLIT_MPA
    if high.all() or not high.any():
        return np.nan, np.nan
    stat = lambda v, lab: float(v[~lab].mean() - v[lab].mean())  # noqa: E731
    return stat(values, high), permutation_pvalue(stat, values, high, seed=PERMUTATION_SEED)


def claims(micro_macro, energy, scatter=None):
    """Section 4.2.4 claims; a claim the runs have no data for says 'not applicable (why)'. `scatter` is the seed
    scatter (analysis.uncertainty.SeedScatter; None: nothing measured)."""
    scatter = _scatter(scatter)
    ok = micro_macro[micro_macro.status == "ok"].copy()
    twins = micro_macro[micro_macro.study_macro_young_GPa.notna()]
    contradictions = study_contradictions(micro_macro)
    contradictory = {i for ids, _ in contradictions for i in ids}
    consistent_twins = twins[~twins.set_id.isin(contradictory)]
    contradiction_text = "; ".join(
        " = ".join(f"{i} ({'broke' if b else 'intact'})" for i, b in zip(ids, outcomes))
        for ids, outcomes in contradictions)
    densities = ", ".join(f"{d:g}" for d in sorted(twins.density_kg_m3.unique()))
    range_study = (f"{len(twins)} sets of Tables 2/4 (densities {densities}"
                   f" kg/m3; micro E {twins.micro_young_GPa.min():g}-{twins.micro_young_GPa.max():g} GPa)"
                   if len(twins) else NO_STUDY)
    range_ours = (f"{len(ok)} stable sets of {len(micro_macro)} (micro E {ok.micro_young_GPa.min():g}-"
                  f"{ok.micro_young_GPa.max():g} GPa, micro nu {ok.micro_poisson.min():g}-{ok.micro_poisson.max():g})"
                  if len(ok) else f"no stable set of {len(micro_macro)}")
    ranges = {"range_study": range_study, "range_ours": range_ours}
    rel_e = scatter.rel_sd(SCENE, "macro_young_Pa")
    ok["rel_sd_E"] = [scatter.rel_sd(SCENE, "macro_young_Pa", s) for s in ok.set_id]
    rows = []

    merged = merge_identical(ok, "macro_young_GPa")
    fit = loglog_slope(merged, "micro_young_GPa", "macro_young_GPa", "rel_sd_E")
    s_fit = loglog_slope(twins, "micro_young_GPa", "study_macro_young_GPa")
    s_fit_c = loglog_slope(consistent_twins, "micro_young_GPa", "study_macro_young_GPa")
    rule = lambda f: equivalence_verdict(f.slope, f.lo, f.hi, 1.0, PROPORTIONAL_TOL)  # noqa: E731
    fit_text = lambda f: f"log-log {f.text()}, R^2 {f.r2:.3f}"  # noqa: E731
    rows.append({
        "claim": "macro Young's modulus is proportional to micro Young's modulus",
        "study": (f"{fit_text(s_fit)} over its {len(twins)} sets; the same test on the study's data: {rule(s_fit)}"
                  + (f" (without its self-contradictory sets: {fit_text(s_fit_c)}: {rule(s_fit_c)})"
                     if contradictory and s_fit_c is not None else "")
                  if s_fit is not None else f"{NO_STUDY} (fewer than two of these sets are the study's)"),
        "ours": (f"{fit_text(fit)} over {len(merged)} distinct stable sets ({len(ok)} runs)" if fit is not None
                 else f"{len(ok)} stable sets, {ok.micro_young_GPa.nunique()} micro E value(s)"),
        "uncertainty": _uncertainty(scatter, "macro_young_Pa", "each point weighted by 1/its seed sd in log10, the "
                                    "interval widened by the misfit",
                                    "the slope's interval from the residuals alone (t, n - 2 dof)"),
        **ranges,
        "verdict": rule(fit) if fit is not None else not_applicable("fewer than two stable sets of different micro E"),
        "test": f"equivalence: reproduced if the log-log slope's 95 % interval lies within 1 +- {PROPORTIONAL_TOL}, "
                "not reproduced if wholly outside, else undecided; identical sets merged; the study's data judged "
                "by the same rule",
        "note": "holds by construction here, not a test of the model: every stiffness (bonds, particle contacts, "
                "walls) scales with micro E on one packing, so macro E / micro E depends on micro nu, tan and "
                "cohesion only (the sets' E differ by whole decades, 1-1000 GPa, so the slope is fixed by them)",
    })

    ratio = ok.macro_over_micro_young.median()
    study_ratio = twins.study_macro_over_micro_young.median()
    band = SEED_SD_FACTOR * abs(ratio) * scatter.rel_sd(SCENE, "macro_over_micro_young")
    rows.append({
        "claim": "(constant of that proportionality) macro E / micro E",
        "study": f"median {study_ratio:.2f}" if np.isfinite(study_ratio) else f"{NO_STUDY} (no set is the study's)",
        "ours": f"median {band_text(ratio, band, '{:.2f}')}" if np.isfinite(ratio) else "no stable set",
        "uncertainty": _uncertainty(scatter, "macro_over_micro_young", "the scene's pooled relative sd"),
        **ranges,
        "verdict": within_verdict(ratio, study_ratio, RATIO_TOL, band)
        if np.isfinite(ratio) and np.isfinite(study_ratio)
        else not_applicable("no set with a study value" if np.isfinite(ratio) else "no stable set"),
        "test": f"reproduced if |ours - study| <= {RATIO_TOL} x study + band (medians over the sets)",
        "note": "on the default cylinder (Rmax/Rmin 3); the ratio grows with Rmax/Rmin: at the study's 10 it is "
                "2.5 in YADE and in ESyS-Particle on the same packing, and 5.0-5.1, the study's, with the stress read "
                "as the ESyS tutorial's sum of both platens' forces over one area (tables uniaxial_radius_ratio, "
                "engine_comparison; README)",
    })

    others = ["density_kg_m3", "micro_young_GPa", "micro_poisson", "tan_angle"]
    effects = paired_effect(merge_identical(ok, "macro_young_GPa"), "cohesion_MPa", others, "macro_young_GPa")
    worst, worst_ids = _largest_spread(effects)
    band = SEED_SD_FACTOR * np.sqrt(2.0) * rel_e if np.isfinite(rel_e) else np.nan
    s_worst, s_ids = _largest_spread(paired_effect(twins, "cohesion_MPa", others, "study_macro_young_GPa"))
    c_worst, c_ids = _largest_spread(paired_effect(consistent_twins, "cohesion_MPa", others, "study_macro_young_GPa"))
    study_rule = lambda w: bounded_verdict(w, 0.0, COHESION_SPREAD, above=False)  # noqa: E731
    rows.append({
        "claim": "cohesion leaves macro Young's modulus unchanged (other micro parameters fixed)",
        "study": "equal E for Tests 1/2 and 3/4 (940); at most 2 % apart in the other pairs"
                 + (f"; the same test on the study's data: largest spread {100 * s_worst:.1f} % ({'/'.join(s_ids)}): "
                    f"{study_rule(s_worst)}" if np.isfinite(s_worst) else "")
                 + (f"; without its self-contradictory sets {100 * c_worst:.1f} % ({'/'.join(c_ids)}): "
                    f"{study_rule(c_worst)}" if contradictory and np.isfinite(c_worst) else ""),
        "ours": f"{len(effects)} groups (identical sets merged); largest relative spread of macro E "
                f"{100 * worst:.1f} %" + (f" +- {100 * band:.1f} %" if np.isfinite(band) else "")
                + f" ({'/'.join(worst_ids)})" if effects else "no two stable sets differ only in cohesion",
        "uncertainty": _uncertainty(scatter, "macro_young_Pa", f"band of a difference of two sets = {SEED_SD_FACTOR:g}"
                                    " x sqrt(2) x the pooled relative sd (an upper bound: the sets of a group share one "
                                    "packing)"),
        **ranges,
        "verdict": bounded_verdict(worst, band, COHESION_SPREAD, above=False) if effects
        else not_applicable("no two stable sets that differ only in cohesion"),
        "test": f"identical sets merged; reproduced if the largest spread + band <= {COHESION_SPREAD}, not reproduced "
                f"if spread - band > {COHESION_SPREAD}, else undecided",
        "note": "macro E is fitted at 10-50 % of the peak stress, before significant breakage",
    })

    effects, pooled = _falling_nu(ok, "macro_young_GPa", rel_e)
    falling = [bool(np.all(np.diff(v) < 0)) for _, _, v in effects]
    consistent_e = consistent_twins.copy()
    s_effects, s_pooled = _falling_nu(consistent_e, "study_macro_young_GPa")
    s_falling = [bool(np.all(np.diff(v) < 0)) for _, _, v in s_effects]

    def nu_verdict(slope, falls):
        sign = sign_verdict(slope, want=-1)
        return "partly reproduced" if sign == "reproduced" and not all(falls) else sign
    def slope_text(s):
        return f"pooled within-group d ln E / d nu {s.slope:.3g} (95 % interval {s.lo:.3g} to {s.hi:.3g}, {s.dof} dof)"
    dup_text = ("; ".join("=".join(ids) for ids in identical_sets(ok)))
    rows.append({
        "claim": "lower micro Poisson's ratio gives higher macro Young's modulus",
        "study": "e.g. 940 Tests 13 (nu 0.25) 492 GPa vs 15 (nu 0.34) 480 GPa; Tests 17/16/14"
                 + (f"; the same test on the study's data (its consistent sets, identical ones merged by their mean): "
                    f"{sum(s_falling)} of {len(s_falling)} groups falling, {slope_text(s_pooled)}: "
                    f"{nu_verdict(s_pooled, s_falling)}" if s_effects else ""),
        "ours": "no two stable sets differ only in micro Poisson's ratio" if not effects else
        f"{sum(falling)} of {len(falling)} groups (identical sets merged) with macro E falling as micro nu rises: "
        + _groups_text(effects) + f"; {slope_text(pooled)}",
        "uncertainty": _uncertainty(scatter, "macro_young_Pa", "each ln E given the pooled relative sd, the pooled "
                                    "slope's interval widened by the misfit",
                                    "the pooled slope's interval from the residuals alone (t, n - groups - 1 dof)"),
        **ranges,
        "verdict": nu_verdict(pooled, falling) if effects
        else not_applicable("no two stable sets that differ only in micro Poisson's ratio"),
        "test": "identical parameter sets merged first (so that duplicates cannot tie); groups of fixed density, "
                "micro E, cohesion and tan; reproduced if the pooled within-group slope of ln(macro E) on micro nu has "
                "a 95 % interval below 0 and every group falls, partly if the slope is below 0 but a group does not "
                "fall, not reproduced if the interval is above 0, else undecided",
        "note": f"identical sets merged: {dup_text}" if dup_text else "",
    })

    broken = energy[energy.broke.astype(str) == "True"]
    kinds = ("normal", "shear", "bending", "twisting")
    quantity = {"normal": "share_E_normal", "shear": "share_E_shear", "bending": "share_E_bending",
                "twisting": "share_E_twisting"}
    study = {k: energy[f"study_{k}_pct"].mean() for k in kinds}

    def shares_verdict(mean, bands):
        lo = {k: mean[k] - bands[k] for k in kinds}
        hi = {k: mean[k] + bands[k] for k in kinds}
        rot_lo, rot_hi = max(lo["bending"], lo["twisting"]), max(hi["bending"], hi["twisting"])
        order_sure = lo["normal"] > hi["shear"] and lo["shear"] > rot_hi
        order_maybe = hi["normal"] > lo["shear"] and hi["shear"] > rot_lo
        gap_sure = lo["shear"] > SHEAR_OVER_ROTATION * rot_hi
        gap_maybe = hi["shear"] > SHEAR_OVER_ROTATION * max(rot_lo, 1e-300)
        word = lambda order, gap: ("reproduced" if order and gap else "partly reproduced" if order  # noqa: E731
                                   else "not reproduced")
        worst, best = word(order_sure, gap_sure), word(order_maybe, gap_maybe)
        return worst if worst == best else undecided(f"the shares' bands reach from '{worst}' to '{best}'")
    study_ok = all(np.isfinite(v) for v in study.values())
    study_text = ("normal {normal:.1f} %, shear {shear:.1f} %, bending {bending:.1f} %, twisting {twisting:.1f} % "
                  "(mean over its broken samples)".format(**study) + "; the same test on the study's data: "
                  + shares_verdict(study, {k: 0.0 for k in kinds}) if study_ok
                  else f"{NO_STUDY} (no set is one of the study's broken samples)")
    study_linear = energy["study_kinetic_linear_pct"].dropna()
    word_k = lambda d, g: ("reproduced" if d and g else "partly reproduced" if d else "not reproduced")  # noqa: E731
    s_rows = energy.dropna(subset=["study_kinetic_linear_pct"])
    s_gap, s_p = _kinetic_grouping(s_rows.study_kinetic_linear_pct, s_rows.cohesion_MPa)
    study_kinetic = (f"linear share {study_linear.min():.0f}-{study_linear.max():.0f} % (Test 1 at 940: 3.8 %); "
                     "cohesion 10^4 sets mostly near 80 %, cohesion <= 10^3 near 94 %"
                     + (f"; the same test on the study's data: dominance "
                        f"{'holds' if study_linear.min() > LINEAR_DOMINANCE else 'fails'}"
                        f" (min {study_linear.min():.1f} %), cohesion gap {s_gap:.1f} points, permutation p {s_p:.3g}: "
                        + word_k(study_linear.min() > LINEAR_DOMINANCE, s_gap > COHESION_GROUP_GAP and s_p < ALPHA)
                        if np.isfinite(s_gap) else "")
                     if len(study_linear) else f"{NO_STUDY} (no set is one of the study's broken samples)")
    if len(broken):
        mean = {k: broken[f"{k}_pct"].mean() for k in kinds}
        bands = {k: SEED_SD_FACTOR * abs(mean[k]) * scatter.rel_sd(SCENE, quantity[k]) for k in kinds}
        bands = {k: b if np.isfinite(b) else 0.0 for k, b in bands.items()}
        gap = mean["shear"] / max(mean["bending"], mean["twisting"])
        rows.append({
            "claim": "potential energy in the breaking range: normal > shear >> bending, twisting",
            "study": study_text,
            "ours": ", ".join(f"{k} {band_text(mean[k], bands[k], '{:.1f}') if bands[k] else f'{mean[k]:.1f}'} %"
                              for k in kinds) + f" (mean over {len(broken)} broken samples); shear / max(bending, "
                                                f"twisting) = {gap:.1f}",
            "uncertainty": "; ".join(_uncertainty(scatter, quantity[k], "the scene's pooled relative sd") for k in
                                     ("normal", "shear")) + "; bending and twisting likewise",
            **ranges,
            "verdict": shares_verdict(mean, bands),
            "test": f"means over the broken samples; reproduced if normal > shear > max(bending, twisting) and shear > "
                    f"{SHEAR_OVER_ROTATION:g} x max(bending, twisting) over the whole bands ('>>'), partly if only the "
                    "order holds, not reproduced if the order fails; undecided if the bands change the verdict",
            "note": "",
        })
        linear = broken["kinetic_linear_pct"]
        band_lin = SEED_SD_FACTOR * abs(linear.min()) * scatter.rel_sd(SCENE, "share_Ek_linear")
        band_lin = band_lin if np.isfinite(band_lin) else 0.0
        diff, p = _kinetic_grouping(linear, broken.cohesion_MPa)
        band_diff = np.sqrt(2.0) * band_lin
        dom = (linear.min() - band_lin > LINEAR_DOMINANCE, linear.min() + band_lin > LINEAR_DOMINANCE)
        grp = (np.isfinite(diff) and diff - band_diff > COHESION_GROUP_GAP and p < ALPHA,
               np.isfinite(diff) and diff + band_diff > COHESION_GROUP_GAP and p < ALPHA)
        worst_w, best_w = word_k(dom[0], grp[0]), word_k(dom[1], grp[1])
        high_c = broken[broken.cohesion_MPa >= COHESION_SPLIT_MPA].kinetic_linear_pct.mean()
        low_c = broken[broken.cohesion_MPa < COHESION_SPLIT_MPA].kinetic_linear_pct.mean()
        rows.append({
            "claim": "linear kinetic energy dominates; two groups near 80/20 and 94/6 set by cohesion",
            "study": study_kinetic,
            "ours": f"linear share {linear.min():.1f}-{linear.max():.1f} % (mean {linear.mean():.1f} %); "
                    f"cohesion >= 10^4 MPa: {high_c:.1f} %, < 10^4 MPa: {low_c:.1f} %"
                    + (f"; gap {diff:.1f}" + (f" +- {band_diff:.1f}" if band_diff else "")
                       + f" points, permutation p {p:.3g}"
                       if np.isfinite(diff) else "; the broken sets are all on one side of 10^4 MPa"),
            "uncertainty": _uncertainty(scatter, "share_Ek_linear", "the scene's pooled relative sd")
                           + f"; permutation test {4999} shuffles of the cohesion labels, seed {PERMUTATION_SEED}",
            **ranges,
            "verdict": worst_w if worst_w == best_w else undecided(f"the bands reach from '{worst_w}' to '{best_w}'"),
            "test": f"dominance: every broken sample's linear share - band > {LINEAR_DOMINANCE:g} %; grouping: the "
                    "mean "
                    f"linear share below cohesion {COHESION_SPLIT_MPA:g} MPa minus the mean above > "
                    f"{COHESION_GROUP_GAP:g} points over the band and permutation p < {ALPHA}; reproduced if both, "
                    "partly if only the dominance, not reproduced if not the dominance",
            "note": "" if np.isfinite(diff) else "the cohesion grouping is not testable here",
        })
    else:
        for claim, text in (("potential energy in the breaking range: normal > shear >> bending, twisting", study_text),
                            ("linear kinetic energy dominates; two groups near 80/20 and 94/6 set by cohesion",
                             study_kinetic)):
            rows.append({"claim": claim, "study": text, "ours": f"no set broke (of {len(micro_macro)} sets)",
                         "uncertainty": "", **ranges,
                         "verdict": not_applicable("no set broke: no breaking range"), "test": "",
                         "note": "energy shares are time averages over the breaking range, which needs a failure"})

    compared = micro_macro[micro_macro.study_broke.notna()]
    same = compared.broke.astype(str) == compared.study_broke.astype(str)
    agree_all = int(same.sum())
    consistent = compared[~compared.set_id.isin(contradictory)]
    agree = int(same[consistent.index].sum()) if len(consistent) else 0
    ceiling = len(consistent) + sum(max(sum(o), len(o) - sum(o)) for _, o in contradictions)
    n_broke = int((micro_macro.broke.astype(str) == "True").sum())
    flips = set()
    if len(scatter):
        f = scatter.frame
        f = f[(f.scene == SCENE) & (f.quantity == "broke") & (f.n >= 2)]
        flips = set(f[f.sd > 0]["case"].astype(str))
    agreeing = set(consistent.set_id[same[consistent.index]])
    lo = agree - len(flips & agreeing)
    hi = agree + len(flips & (set(consistent.set_id) - agreeing))
    def word(k):
        return "reproduced" if k == len(consistent) else "partly reproduced" if k else "not reproduced"
    if not len(compared):
        verdict = not_applicable("no set with a study value")
    elif not len(consistent):
        verdict = not_applicable("every set with a study value is one of its self-contradictory sets")
    else:
        verdict = word(lo) if word(lo) == word(hi) else undecided(f"{len(flips)} set(s) change outcome with the seed")
    measured = f"outcome scatter: {scatter.text(SCENE, 'broke')}" if len(scatter) else \
        "broke: no seed scatter measured (snakemake uncertainty); scored on the outcomes alone"
    rows.append({
        "claim": "which samples break within the study's loading (its Tables 3 and 5)",
        "study": (f"{int(compared.study_broke.astype(bool).sum())} of {len(compared)} sets broke"
                  + (f"; identical sets with different outcomes (self-contradictory): {contradiction_text}; a "
                     f"deterministic model can match at most {ceiling} of {len(compared)}" if contradictions else "")
                  if len(compared) else f"{NO_STUDY} (no set is the study's)"),
        "ours": (f"{n_broke} broke; same outcome as the study for {agree} of the {len(consistent)} consistent sets "
                 f"({agree_all} of {len(compared)} in all)" if contradictions else
                 f"{n_broke} broke; same outcome as the study for {agree} of {len(compared)} sets" if len(compared)
                 else f"{n_broke} of {len(micro_macro)} sets broke"),
        "uncertainty": measured + (f"; outcome changes with the seed for {', '.join(sorted(flips))}" if flips else ""),
        **ranges,
        "verdict": verdict,
        "test": "scored on the study's consistent sets (its identical sets with different outcomes left out, found "
                "by equal density, micro E, nu, cohesion and tan): reproduced if every one has the study's outcome, "
                "partly if some, not reproduced if none; undecided if sets whose outcome changes with the seed "
                "change the verdict",
        "note": "the strain cap (5 %) is the study's total platen travel; a set that has not failed by then "
                "counts as not broken, as in the study's limited simulation time"
                + (f"; differing consistent sets: {', '.join(sorted(set(consistent.set_id) - agreeing))}"
                   if len(consistent) and agree < len(consistent) else ""),
    })
    return claims_frame(rows)


def plot_stress_strain(records, density, path):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for rec in records:
        if rec.params.get("density") == density and rec.stable and rec.attrs["stop_reason"].startswith("failure"):
            ax.plot(100 * rec.series.strain_axial, rec.series.stress_axial / MPA, label=rec.params["set_id"])
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel("axial stress [MPa]")
    ax.set_title(f"Broken samples, density {density:g} kg/m3 (study Table {3 if density == 940 else 5})")
    if ax.lines:
        ax.legend(fontsize=7, ncol=2)
    else:
        ax.text(0.5, 0.5, f"no sample of density {density:g} kg/m3 broke", transform=ax.transAxes, ha="center")
    save_figure(fig, path)


def plot_energy(energy, path):
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    data = energy.reset_index(drop=True)
    x = np.arange(len(data))
    for ax, kinds, title in ((axes[0], ("normal", "shear", "bending", "twisting"), "potential (study Fig. 13)"),
                             (axes[1], ("kinetic_linear", "kinetic_rotational"), "kinetic (study Fig. 14)")):
        width = 0.8 / (2 * len(kinds))
        for k, kind in enumerate(kinds):
            ax.bar(x + (2 * k) * width, data[f"{kind}_pct"], width, label=f"{kind} (YADE)")
            ax.bar(x + (2 * k + 1) * width, data[f"study_{kind}_pct"], width, label=f"{kind} (study)", alpha=0.5)
        ax.set_ylabel("share [%]")
        ax.set_title(f"Energy shares in the breaking range: {title}")
        ax.legend(fontsize=7, ncol=4)
    axes[1].set_xticks(x + 0.4)
    axes[1].set_xticklabels(data.set_id, rotation=90, fontsize=7)
    save_figure(fig, path)


def plot_young(micro_macro, path):
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    markers = dict(zip(sorted(micro_macro.density_kg_m3.unique()), "os^vD<>p*h"))
    for density, marker in markers.items():
        d = micro_macro[micro_macro.density_kg_m3 == density]
        ax.loglog(d.micro_young_GPa, d.macro_young_GPa, marker, label=f"YADE, {density} kg/m3")
        ax.loglog(d.micro_young_GPa, d.study_macro_young_GPa, marker, mfc="none", label=f"study, {density} kg/m3")
    e = np.array([micro_macro.micro_young_GPa.min(), micro_macro.micro_young_GPa.max()])
    ax.loglog(e, e, "k:", label="macro = micro")
    ax.set_xlabel("micro (bond) Young's modulus [GPa]")
    ax.set_ylabel("macro Young's modulus [GPa]")
    ax.legend(fontsize=7)
    save_figure(fig, path)


def main():
    parser = table_parser(__doc__)
    parser.add_argument("--scatter", default=None,
                        help="seed-scatter table (analysis/uncertainty.py); absent or missing: none measured")
    args = parser.parse_args()
    scatter = SeedScatter.from_csv(args.scatter)

    macro_ref, potential_ref, kinetic_ref = study_tables(args.reference)
    results = [uniaxial.analyse(p) for p in args.records]
    micro_macro = micro_macro_table(results, macro_ref, set(potential_ref.index))
    energy = energy_table(results, potential_ref, kinetic_ref,
                          [r["set_id"] for r in results if study_twin(r, macro_ref) is not None])
    write_table(micro_macro, f"{args.tables}/uniaxial_micro_macro.csv", f"{args.tables}/uniaxial_micro_macro.md")
    write_table(energy, f"{args.tables}/uniaxial_energy_shares.csv", f"{args.tables}/uniaxial_energy_shares.md")
    write_table(claims(micro_macro, energy, scatter=scatter), f"{args.tables}/uniaxial_claims.csv")

    records = [read_record(p) for p in args.records]
    for density in (940, 2260):
        plot_stress_strain(records, density, f"{args.figures}/uniaxial_stress_strain_{density}.png")
    plot_energy(energy, f"{args.figures}/uniaxial_energy_shares.png")
    plot_young(micro_macro, f"{args.figures}/uniaxial_micro_vs_macro_young.png")
    print(micro_macro[["set_id", "macro_young_GPa", "study_macro_young_GPa", "macro_poisson", "broke",
                       "study_broke", "status"]].to_string())


if __name__ == "__main__":
    main()
