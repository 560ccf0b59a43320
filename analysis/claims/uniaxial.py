"""Uniaxial compression: the study's claims (Section 4.2.4), one function per claim on the tables of
analysis/uniaxial_tables.py (micro_macro_table, energy_table).

Thresholds are fixed here, before any comparison; every number a verdict reads carries its uncertainty band
(claim_stats.SEED_SD_FACTOR x its seed sd, analysis/uncertainty.py, or a fit's 95 % interval). A claim the runs
have no data for says 'not applicable (why)'. This module imports analysis.uniaxial_tables (its NO_STUDY);
analysis.uniaxial_tables imports this module only inside its main(), so there is no import circle.
"""
from dataclasses import dataclass

import numpy as np
import pandas as pd

from analysis.claim_stats import (SEED_SD_FACTOR, Slope, band_text, bounded_verdict, equivalence_verdict, linear_fit,
                                  permutation_pvalue, sign_verdict, undecided, within_group_slope, within_verdict)
from analysis.claims.record import Claim, Decision
from analysis.uniaxial_tables import NO_STUDY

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
PERMUTATIONS = 4999             # claim_stats.permutation_pvalue's default number of shuffles
POTENTIAL_KINDS = ("normal", "shear", "bending", "twisting")
NU_FIXED = ["density_kg_m3", "micro_young_GPa", "cohesion_MPa", "tan_angle"]
COHESION_FIXED = ["density_kg_m3", "micro_young_GPa", "micro_poisson", "tan_angle"]


def not_applicable(why):
    return f"not applicable ({why})"


# ---------------------------------------------------------------------------------------------
# Parameter sets: identical ones, the study's self-contradictory ones, groups that differ in one parameter.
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


def _loglog_points(frame, x, y):
    data = frame.replace([np.inf, -np.inf], np.nan).dropna(subset=[x, y])
    return data[(data[x] > 0) & (data[y] > 0)]


def _log_sigma(data, rel_sd):
    """Each point's sd in log10 from its relative seed sd (column `rel_sd`), None where any is missing."""
    sigma = None if rel_sd is None else data[rel_sd].to_numpy() / np.log(10)
    return sigma if sigma is not None and np.all(np.isfinite(sigma) & (sigma > 0)) else None


def loglog_slope(frame, x, y, rel_sd=None):
    """Log-log slope of y on x with its 95 % interval (claim_stats.linear_fit; `rel_sd`: each point's relative seed
    sd, a column of `frame`)."""
    data = _loglog_points(frame, x, y)
    if data[x].nunique() < 2:
        return None
    return linear_fit(np.log10(data[x]), np.log10(data[y]), _log_sigma(data, rel_sd))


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


def _spreads(effects):
    """Each group's relative spread (max - min) / mean, with its set_ids."""
    return [(float(np.ptp(v) / np.mean(v)), ids) for ids, _, v in effects]


def _largest_spread(effects):
    spreads = _spreads(effects)
    return max(spreads) if spreads else (np.nan, [])


def _falling_nu(frame, value, scatter_rel=None):
    """Merged groups of fixed (density, micro E, cohesion, tan) with two micro nu or more, and the pooled
    within-group slope of ln(value) on nu."""
    effects = paired_effect(merge_identical(frame, value), "micro_poisson", NU_FIXED, value)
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
    return stat(values, high), permutation_pvalue(stat, values, high, n=PERMUTATIONS, seed=PERMUTATION_SEED)


# ---------------------------------------------------------------------------------------------
# Seed scatter: the short uncertainty text, the per-case detail for the note, the cases a design repeats.
def _scatter(scatter):
    if scatter is None:
        from analysis.uncertainty import SeedScatter

        return SeedScatter()
    return scatter


def _measured(scatter, quantity):
    f = scatter.frame
    return f[(f.scene == SCENE) & (f.quantity == quantity) & (f.n >= 2)]


def _split(set_ids):
    """The runs (seed-scatter case ids) behind set_ids, identical sets merged as 'a=b' split again."""
    return tuple(i for ids in set_ids for i in str(ids).split("="))


def _seed_where(scatter, quantity):
    """'(pooled over d2260_t07, d940_t11; 3 seeds each)' or '(3 seeds, d2260_t07)', None when nothing was measured."""
    f = _measured(scatter, quantity)
    if not len(f):
        return None
    if len(f) == 1:
        return f"({int(f.n.iloc[0])} seeds, {f['case'].iloc[0]})"
    names = ", ".join(f["case"].astype(str))
    return f"(pooled over {names if len(names) <= 40 else f'{len(f)} cases'}; {int(f.n.max())} seeds each)"


def _seed_text(scatter, quantity):
    """'seed sd 2.5 % (pooled over d2260_t07, d940_t11; 3 seeds each)', None when nothing was measured."""
    where = _seed_where(scatter, quantity)
    return None if where is None else f"seed sd {100 * scatter.rel_sd(SCENE, quantity):.1f} % {where}"


def _uncertainty(scatter, quantity, how, without="no band: decided on the values alone"):
    """A claim's short `uncertainty`: where the band comes from (`how`), or `without` when nothing was measured."""
    text = _seed_text(scatter, quantity)
    if text is None:
        return f"{quantity}: no seed scatter measured (snakemake uncertainty); {without}"
    return f"{quantity}: {text}; {how}"


def _per_case(scatter, quantity):
    """The per-case seed sds behind a pooled one (for the note; '' when nothing was measured)."""
    f = _measured(scatter, quantity)
    if len(f) < 2:
        return ""
    return f"{quantity} seed sd per case: " + ", ".join(f"{c} {100 * v:.1f} %" for c, v in zip(f["case"], f.rel_sd))


def _note(*parts):
    return "; ".join(p for p in parts if p)


def _finite(band):
    return band if np.isfinite(band) else 0.0


def _interval(value, band, fit):
    """The interval a judge reads at `value` with half-width `band`, in proportion to the fit's own (lo, hi) about
    its estimate; a fit without an interval (too few points) keeps none while the band is 0."""
    band0 = (fit.hi - fit.lo) / 2
    if not np.isfinite(band0):
        return (value - band, value + band) if band > 0 else (-np.inf, np.inf)
    if band0 == 0:
        return value - band, value + band
    return value - (fit.slope - fit.lo) * (band / band0), value + (fit.hi - fit.slope) * (band / band0)


def _nearest(values, bands, thresholds):
    """Index of the value nearest its threshold in band units (a 0 band: in units of 1e-300, i.e. last)."""
    dist = [abs(v - t) / max(b, 1e-300) if np.isfinite(v) else np.inf for v, b, t in zip(values, bands, thresholds)]
    return int(np.argmin(dist))


# ---------------------------------------------------------------------------------------------
@dataclass
class Context:
    """What every claim reads: the stable sets, the study's twins (and its consistent ones), the ranges."""
    micro_macro: pd.DataFrame
    energy: pd.DataFrame
    scatter: object
    ok: pd.DataFrame
    twins: pd.DataFrame
    contradictions: list
    contradictory: set
    consistent_twins: pd.DataFrame
    ranges: dict
    rel_e: float

    def claim(self, **fields):
        return Claim(scene=SCENE, **self.ranges, **fields)


def context(micro_macro, energy, scatter=None):
    """The Context of the scene's tables (`scatter`: SeedScatter, None: nothing measured)."""
    scatter = _scatter(scatter)
    ok = micro_macro[micro_macro.status == "ok"].copy()
    twins = micro_macro[micro_macro.study_macro_young_GPa.notna()]
    contradictions = study_contradictions(micro_macro)
    contradictory = {i for ids, _ in contradictions for i in ids}
    densities = ", ".join(f"{d:g}" for d in sorted(twins.density_kg_m3.unique()))
    range_study = (f"{len(twins)} sets of Tables 2/4 (densities {densities}"
                   f" kg/m3; micro E {twins.micro_young_GPa.min():g}-{twins.micro_young_GPa.max():g} GPa)"
                   if len(twins) else NO_STUDY)
    range_ours = (f"{len(ok)} stable sets of {len(micro_macro)} (micro E {ok.micro_young_GPa.min():g}-"
                  f"{ok.micro_young_GPa.max():g} GPa, micro nu {ok.micro_poisson.min():g}-{ok.micro_poisson.max():g})"
                  if len(ok) else f"no stable set of {len(micro_macro)}")
    ok["rel_sd_E"] = [scatter.rel_sd(SCENE, "macro_young_Pa", s) for s in ok.set_id]
    return Context(micro_macro, energy, scatter, ok, twins, contradictions, contradictory,
                   twins[~twins.set_id.isin(contradictory)], {"range_study": range_study, "range_ours": range_ours},
                   scatter.rel_sd(SCENE, "macro_young_Pa"))


# ---------------------------------------------------------------------------------------------
# The claims, in the table's order.
def proportional(r):
    merged = merge_identical(r.ok, "macro_young_GPa")
    fit = loglog_slope(merged, "micro_young_GPa", "macro_young_GPa", "rel_sd_E")
    s_fit = loglog_slope(r.twins, "micro_young_GPa", "study_macro_young_GPa")
    s_fit_c = loglog_slope(r.consistent_twins, "micro_young_GPa", "study_macro_young_GPa")
    rule = lambda f: equivalence_verdict(f.slope, f.lo, f.hi, 1.0, PROPORTIONAL_TOL)  # noqa: E731
    fit_text = lambda f: f"log-log {f.text()}, R^2 {f.r2:.3f}"  # noqa: E731
    decision = None
    if fit is not None:
        points = _loglog_points(merged, "micro_young_GPa", "macro_young_GPa")
        decision = Decision(
            quantity="log-log slope of macro E on micro E", values=(fit.slope,), bands=((fit.hi - fit.lo) / 2,),
            threshold=f"interval inside 1 +- {PROPORTIONAL_TOL:g}", basis="points",
            judge=lambda v, b: equivalence_verdict(v[0], *_interval(v[0], b[0], fit), 1.0, PROPORTIONAL_TOL),
            cases=_split(points.set_id), points=len(points), dof=fit.dof,
            t_based=_log_sigma(points, "rel_sd_E") is None, x=np.log10(points.micro_young_GPa.to_numpy(float)))
    return r.claim(
        id="macro_e_proportional_to_micro_e",
        claim="macro Young's modulus is proportional to micro Young's modulus",
        study=(f"{fit_text(s_fit)} over its {len(r.twins)} sets; the same test on the study's data: {rule(s_fit)}"
               + (f" (without its self-contradictory sets: {fit_text(s_fit_c)}: {rule(s_fit_c)})"
                  if r.contradictory and s_fit_c is not None else "")
               if s_fit is not None else f"{NO_STUDY} (fewer than two of these sets are the study's)"),
        summary_study=f"log-log slope {s_fit.slope:.3f} ({s_fit.lo:.3f} to {s_fit.hi:.3f})" if s_fit is not None
        else NO_STUDY,
        ours=(f"{fit_text(fit)} over {len(merged)} distinct stable sets ({len(r.ok)} runs)" if fit is not None
              else f"{len(r.ok)} stable sets, {r.ok.micro_young_GPa.nunique()} micro E value(s)"),
        uncertainty=_uncertainty(r.scatter, "macro_young_Pa", "band = the slope's 95 % half-interval, points "
                                 "weighted by 1/seed sd (log10)",
                                 "band = the slope's 95 % half-interval from the residuals (t, n - 2 dof)"),
        verdict=decision.verdict() if decision else not_applicable("fewer than two stable sets of different micro E"),
        test=f"equivalence: reproduced if the log-log slope's 95 % interval lies within 1 +- {PROPORTIONAL_TOL}, "
             "not reproduced if wholly outside, else undecided; identical sets merged; the study's data judged "
             "by the same rule",
        note=_note("holds by construction here, not a test of the model: every stiffness (bonds, particle contacts, "
                   "walls) scales with micro E on one packing, so macro E / micro E depends on micro nu, tan and "
                   "cohesion only (the sets' E differ by whole decades, 1-1000 GPa, so the slope is fixed by them)",
                   _per_case(r.scatter, "macro_young_Pa"),
                   "the interval widened by the misfit" if decision and not decision.t_based else ""),
        decision=decision)


def ratio(r):
    ratio_ = r.ok.macro_over_micro_young.median()
    study_ratio = r.twins.study_macro_over_micro_young.median()
    band = SEED_SD_FACTOR * abs(ratio_) * r.scatter.rel_sd(SCENE, "macro_over_micro_young")
    decision = None
    if np.isfinite(ratio_) and np.isfinite(study_ratio):
        decision = Decision(
            quantity="median macro E / micro E", values=(ratio_,), bands=(band,),
            threshold=f"within {RATIO_TOL:g} x study ({study_ratio:.2f}) + band",
            judge=lambda v, b: within_verdict(v[0], study_ratio, RATIO_TOL, b[0]),
            cases=r.ok.set_id[r.ok.macro_over_micro_young.notna()])   # the sets of the median
    return r.claim(
        id="macro_over_micro_e_ratio",
        claim="(constant of that proportionality) macro E / micro E",
        study=f"median {study_ratio:.2f}" if np.isfinite(study_ratio) else f"{NO_STUDY} (no set is the study's)",
        summary_study=f"median {study_ratio:.2f}" if np.isfinite(study_ratio) else NO_STUDY,
        ours=f"median {band_text(ratio_, band, '{:.2f}')}" if np.isfinite(ratio_) else "no stable set",
        uncertainty=_uncertainty(r.scatter, "macro_over_micro_young",
                                 f"band = {SEED_SD_FACTOR:g} sd of the median (the scene's pooled relative sd)"),
        verdict=decision.verdict() if decision
        else not_applicable("no set with a study value" if np.isfinite(ratio_) else "no stable set"),
        test=f"reproduced if |ours - study| <= {RATIO_TOL} x study + band (medians over the sets)",
        note=_note("on the default cylinder (Rmax/Rmin 3); the ratio grows with Rmax/Rmin: at the study's 10 it is "
                   "2.5 in YADE and in ESyS-Particle on the same packing, and 5.0-5.1, the study's, with the stress "
                   "read as the ESyS tutorial's sum of both platens' forces over one area (tables "
                   "yade_model/uniaxial_radius_ratio, engine_comparison; docs/uniaxial_compression.md)", _per_case(r.scatter, "macro_over_micro_young")),
        decision=decision)


def cohesion(r):
    effects = paired_effect(merge_identical(r.ok, "macro_young_GPa"), "cohesion_MPa", COHESION_FIXED,
                            "macro_young_GPa")
    worst, worst_ids = _largest_spread(effects)
    band = SEED_SD_FACTOR * np.sqrt(2.0) * r.rel_e if np.isfinite(r.rel_e) else np.nan
    s_worst, s_ids = _largest_spread(paired_effect(r.twins, "cohesion_MPa", COHESION_FIXED, "study_macro_young_GPa"))
    c_worst, c_ids = _largest_spread(paired_effect(r.consistent_twins, "cohesion_MPa", COHESION_FIXED,
                                                   "study_macro_young_GPa"))
    study_rule = lambda w: bounded_verdict(w, 0.0, COHESION_SPREAD, above=False)  # noqa: E731
    decision = None
    if effects:
        pairs = _spreads(effects)
        spreads = [s for s, _ in pairs]

        def judge(v, b):
            i = int(np.argmax(v))   # the largest spread decides, with its band (equal for all groups)
            return bounded_verdict(v[i], b[i], COHESION_SPREAD, above=False)

        decision = Decision(
            quantity="largest relative spread of macro E over cohesion (one per group)", values=spreads,
            bands=[_finite(band)] * len(spreads),
            threshold=f"<= {COHESION_SPREAD:g} over the band", judge=judge, shown=pairs.index(max(pairs)),
            cases=_split(worst_ids))   # the sets of the group with the largest spread
    return r.claim(
        id="cohesion_leaves_macro_e",
        claim="cohesion leaves macro Young's modulus unchanged (other micro parameters fixed)",
        study="equal E for Tests 1/2 and 3/4 (940); at most 2 % apart in the other pairs"
              + (f"; the same test on the study's data: largest spread {100 * s_worst:.1f} % ({'/'.join(s_ids)}): "
                 f"{study_rule(s_worst)}" if np.isfinite(s_worst) else "")
              + (f"; without its self-contradictory sets {100 * c_worst:.1f} % ({'/'.join(c_ids)}): "
                 f"{study_rule(c_worst)}" if r.contradictory and np.isfinite(c_worst) else ""),
        summary_study="equal E (940 Tests 1/2, 3/4); other pairs <= 2 % apart",
        ours=f"{len(effects)} groups (identical sets merged); largest relative spread of macro E "
             f"{100 * worst:.1f} %" + (f" +- {100 * band:.1f} %" if np.isfinite(band) else "")
             + f" ({'/'.join(worst_ids)})" if effects else "no two stable sets differ only in cohesion",
        uncertainty=_uncertainty(r.scatter, "macro_young_Pa",
                                 f"band of a spread = {SEED_SD_FACTOR:g} x sqrt(2) x the pooled relative sd"),
        verdict=decision.verdict() if decision else not_applicable("no two stable sets that differ only in cohesion"),
        test=f"identical sets merged; reproduced if the largest spread + band <= {COHESION_SPREAD}, not reproduced "
             f"if spread - band > {COHESION_SPREAD}, else undecided",
        note=_note("macro E is fitted at 10-50 % of the peak stress, before significant breakage",
                   _per_case(r.scatter, "macro_young_Pa"),
                   "the band of a difference of two sets is an upper bound: the sets of a group share one packing"
                   if np.isfinite(band) else ""),
        decision=decision)


def _nu_verdict(slope, falls):
    sign = sign_verdict(slope, want=-1)
    return "partly reproduced" if sign == "reproduced" and not all(falls) else sign


def _nu_slope_text(s):
    return f"pooled within-group d ln E / d nu {s.slope:.3g} (95 % interval {s.lo:.3g} to {s.hi:.3g}, {s.dof} dof)"


def _falls(effects):
    return [bool(np.all(np.diff(v) < 0)) for _, _, v in effects]


def poisson(r):
    effects, pooled = _falling_nu(r.ok, "macro_young_GPa", r.rel_e)
    falling = _falls(effects)
    s_effects, s_pooled = _falling_nu(r.consistent_twins.copy(), "study_macro_young_GPa")
    s_falling = _falls(s_effects)
    dup_text = "; ".join("=".join(ids) for ids in identical_sets(r.ok))
    decision = None
    if effects:
        ids = [i for group, _, _ in effects for i in group]

        def judge(v, b):
            lo, hi = _interval(v[0], b[0], pooled)
            return _nu_verdict(Slope(v[0], lo, hi, 0.0, np.nan, pooled.dof), falling)

        decision = Decision(
            quantity="pooled within-group d ln E / d nu", values=(pooled.slope,), bands=((pooled.hi - pooled.lo) / 2,),
            threshold="interval below 0 (and every group falling)", judge=judge, basis="points", cases=_split(ids),
            points=len(ids), dof=pooled.dof, t_based=not np.isfinite(r.rel_e))   # no x: a within-group slope
    return r.claim(
        id="lower_nu_raises_macro_e",
        claim="lower micro Poisson's ratio gives higher macro Young's modulus",
        study="e.g. 940 Tests 13 (nu 0.25) 492 GPa vs 15 (nu 0.34) 480 GPa; Tests 17/16/14"
              + (f"; the same test on the study's data (its consistent sets, identical ones merged by their mean): "
                 f"{sum(s_falling)} of {len(s_falling)} groups falling, {_nu_slope_text(s_pooled)}: "
                 f"{_nu_verdict(s_pooled, s_falling)}" if s_effects else ""),
        summary_study="E falls as nu rises (940 Tests 13/15: 492 vs 480 GPa)",
        ours="no two stable sets differ only in micro Poisson's ratio" if not effects else
        f"{sum(falling)} of {len(falling)} groups (identical sets merged) with macro E falling as micro nu rises: "
        + _groups_text(effects) + f"; {_nu_slope_text(pooled)}",
        uncertainty=_uncertainty(r.scatter, "macro_young_Pa", "band = the pooled slope's 95 % half-interval, "
                                 "ln E weighted by the pooled sd",
                                 "band = the pooled slope's 95 % half-interval from the residuals (t, n - groups - 1 "
                                 "dof)"),
        verdict=decision.verdict() if decision
        else not_applicable("no two stable sets that differ only in micro Poisson's ratio"),
        test="identical parameter sets merged first (so that duplicates cannot tie); groups of fixed density, "
             "micro E, cohesion and tan; reproduced if the pooled within-group slope of ln(macro E) on micro nu has "
             "a 95 % interval below 0 and every group falls, partly if the slope is below 0 but a group does not "
             "fall, not reproduced if the interval is above 0, else undecided",
        note=_note(f"identical sets merged: {dup_text}" if dup_text else "", _per_case(r.scatter, "macro_young_Pa"),
                   "the pooled slope's interval widened by the misfit" if decision and not decision.t_based else ""),
        decision=decision)


def _broken(energy):
    return energy[energy.broke.astype(str) == "True"]


def _shares_verdict(mean, bands):
    """normal > shear >> max(bending, twisting) on the shares' means, over their whole bands."""
    lo = {k: mean[k] - bands[k] for k in POTENTIAL_KINDS}
    hi = {k: mean[k] + bands[k] for k in POTENTIAL_KINDS}
    rot_lo, rot_hi = max(lo["bending"], lo["twisting"]), max(hi["bending"], hi["twisting"])
    order_sure = lo["normal"] > hi["shear"] and lo["shear"] > rot_hi
    order_maybe = hi["normal"] > lo["shear"] and hi["shear"] > rot_lo
    gap_sure = lo["shear"] > SHEAR_OVER_ROTATION * rot_hi
    gap_maybe = hi["shear"] > SHEAR_OVER_ROTATION * max(rot_lo, 1e-300)
    word = lambda order, gap: ("reproduced" if order and gap else "partly reproduced" if order  # noqa: E731
                               else "not reproduced")
    worst, best = word(order_sure, gap_sure), word(order_maybe, gap_maybe)
    return worst if worst == best else undecided(f"the shares' bands reach from '{worst}' to '{best}'")


def _share_quantity(kind):
    return f"share_E_{kind}"


def _shares_uncertainty(scatter):
    """'share_E_*: seed sd normal 0.5, shear 0.9, bending 8.3, twisting 5.2 % (pooled over ...); band = 2 sd'."""
    where = _seed_where(scatter, _share_quantity("normal"))
    if where is None:
        return "share_E_*: no seed scatter measured (snakemake uncertainty); no band: decided on the values alone"
    sds = ", ".join(f"{k} {100 * scatter.rel_sd(SCENE, _share_quantity(k)):.1f}" for k in POTENTIAL_KINDS)
    return f"share_E_*: seed sd {sds} % {where}; band = {SEED_SD_FACTOR:g} sd of each mean"


def _no_break(r, claim_id, claim, study, summary):
    return r.claim(id=claim_id, claim=claim, study=study, summary_study=summary,
                   ours=f"no set broke (of {len(r.micro_macro)} sets)", uncertainty="",
                   verdict=not_applicable("no set broke: no breaking range"), test="",
                   note="energy shares are time averages over the breaking range, which needs a failure")


POTENTIAL_CLAIM = "potential energy in the breaking range: normal > shear >> bending, twisting"
KINETIC_CLAIM = "linear kinetic energy dominates; two groups near 80/20 and 94/6 set by cohesion"


def potential(r):
    energy = r.energy
    broken = _broken(energy)
    study = {k: energy[f"study_{k}_pct"].mean() for k in POTENTIAL_KINDS}
    study_ok = all(np.isfinite(v) for v in study.values())
    study_text = ("normal {normal:.1f} %, shear {shear:.1f} %, bending {bending:.1f} %, twisting {twisting:.1f} % "
                  "(mean over its broken samples)".format(**study) + "; the same test on the study's data: "
                  + _shares_verdict(study, {k: 0.0 for k in POTENTIAL_KINDS}) if study_ok
                  else f"{NO_STUDY} (no set is one of the study's broken samples)")
    summary = ("normal {normal:.1f}, shear {shear:.1f}, bending {bending:.1f}, twisting {twisting:.1f} %"
               .format(**study) if study_ok else NO_STUDY)
    if not len(broken):
        return _no_break(r, "potential_normal_gt_shear", POTENTIAL_CLAIM, study_text, summary)
    mean = {k: broken[f"{k}_pct"].mean() for k in POTENTIAL_KINDS}
    bands = {k: _finite(SEED_SD_FACTOR * abs(mean[k]) * r.scatter.rel_sd(SCENE, _share_quantity(k)))
             for k in POTENTIAL_KINDS}
    gap = mean["shear"] / max(mean["bending"], mean["twisting"])
    decision = Decision(
        quantity="mean shear share % (beside normal, bending, twisting)", values=[mean[k] for k in POTENTIAL_KINDS],
        bands=[bands[k] for k in POTENTIAL_KINDS],
        threshold=f"normal > shear > {SHEAR_OVER_ROTATION:g} x max(bending, twisting) over the bands",
        judge=lambda v, b: _shares_verdict(dict(zip(POTENTIAL_KINDS, v)), dict(zip(POTENTIAL_KINDS, b))),
        cases=_split(broken.set_id),
        shown=POTENTIAL_KINDS.index("shear"))   # the share in every comparison of the rule
    return r.claim(
        id="potential_normal_gt_shear",
        claim=POTENTIAL_CLAIM,
        study=study_text,
        summary_study=summary,
        ours=", ".join(f"{k} {band_text(mean[k], bands[k], '{:.1f}') if bands[k] else f'{mean[k]:.1f}'} %"
                       for k in POTENTIAL_KINDS) + f" (mean over {len(broken)} broken samples); shear / max(bending, "
                                                   f"twisting) = {gap:.1f}",
        uncertainty=_shares_uncertainty(r.scatter),
        verdict=decision.verdict(),
        test=f"means over the broken samples; reproduced if normal > shear > max(bending, twisting) and shear > "
             f"{SHEAR_OVER_ROTATION:g} x max(bending, twisting) over the whole bands ('>>'), partly if only the "
             "order holds, not reproduced if the order fails; undecided if the bands change the verdict",
        note=_note(*(_per_case(r.scatter, _share_quantity(k)) for k in POTENTIAL_KINDS)),
        decision=decision)


def _kinetic_word(dominates, grouped):
    return "reproduced" if dominates and grouped else "partly reproduced" if dominates else "not reproduced"


def _kinetic_verdict(minimum, band_min, gap, band_gap, p):
    dom = (minimum - band_min > LINEAR_DOMINANCE, minimum + band_min > LINEAR_DOMINANCE)
    grp = (np.isfinite(gap) and gap - band_gap > COHESION_GROUP_GAP and p < ALPHA,
           np.isfinite(gap) and gap + band_gap > COHESION_GROUP_GAP and p < ALPHA)
    worst, best = _kinetic_word(dom[0], grp[0]), _kinetic_word(dom[1], grp[1])
    return worst if worst == best else undecided(f"the bands reach from '{worst}' to '{best}'")


def kinetic(r):
    energy = r.energy
    broken = _broken(energy)
    study_linear = energy["study_kinetic_linear_pct"].dropna()
    s_rows = energy.dropna(subset=["study_kinetic_linear_pct"])
    s_gap, s_p = _kinetic_grouping(s_rows.study_kinetic_linear_pct, s_rows.cohesion_MPa)
    study_text = (f"linear share {study_linear.min():.0f}-{study_linear.max():.0f} % (Test 1 at 940: 3.8 %); "
                  "cohesion 10^4 sets mostly near 80 %, cohesion <= 10^3 near 94 %"
                  + (f"; the same test on the study's data: dominance "
                     f"{'holds' if study_linear.min() > LINEAR_DOMINANCE else 'fails'}"
                     f" (min {study_linear.min():.1f} %), cohesion gap {s_gap:.1f} points, permutation p {s_p:.3g}: "
                     + _kinetic_word(study_linear.min() > LINEAR_DOMINANCE, s_gap > COHESION_GROUP_GAP and s_p < ALPHA)
                     if np.isfinite(s_gap) else "")
                  if len(study_linear) else f"{NO_STUDY} (no set is one of the study's broken samples)")
    summary = (f"linear {study_linear.min():.0f}-{study_linear.max():.0f} %; groups near 80 % and 94 %"
               if len(study_linear) else NO_STUDY)
    if not len(broken):
        return _no_break(r, "linear_kinetic_dominates", KINETIC_CLAIM, study_text, summary)
    linear = broken["kinetic_linear_pct"]
    band_lin = _finite(SEED_SD_FACTOR * abs(linear.min()) * r.scatter.rel_sd(SCENE, "share_Ek_linear"))
    diff, p = _kinetic_grouping(linear, broken.cohesion_MPa)
    band_diff = np.sqrt(2.0) * band_lin
    high_c = broken[broken.cohesion_MPa >= COHESION_SPLIT_MPA].kinetic_linear_pct.mean()
    low_c = broken[broken.cohesion_MPa < COHESION_SPLIT_MPA].kinetic_linear_pct.mean()
    values, bands = (linear.min(), diff), (band_lin, band_diff)
    shown = _nearest(values, bands, (LINEAR_DOMINANCE, COHESION_GROUP_GAP))
    decision = Decision(
        quantity=("least linear kinetic share % (beside the cohesion gap)", "cohesion gap of the linear kinetic share, "
                  "points (beside the least share)")[shown], values=values, bands=bands,
        threshold=f"least share > {LINEAR_DOMINANCE:g} %; gap > {COHESION_GROUP_GAP:g} points and p < {ALPHA} "
                  f"(p = {p:.3g})",
        judge=lambda v, b: _kinetic_verdict(v[0], b[0], v[1], b[1], p), cases=_split(broken.set_id),
        shown=shown)
    return r.claim(
        id="linear_kinetic_dominates",
        claim=KINETIC_CLAIM,
        study=study_text,
        summary_study=summary,
        ours=f"linear share {linear.min():.1f}-{linear.max():.1f} % (mean {linear.mean():.1f} %); "
             f"cohesion >= 10^4 MPa: {high_c:.1f} %, < 10^4 MPa: {low_c:.1f} %"
             + (f"; gap {diff:.1f}" + (f" +- {band_diff:.1f}" if band_diff else "")
                + f" points, permutation p {p:.3g}"
                if np.isfinite(diff) else "; the broken sets are all on one side of 10^4 MPa"),
        uncertainty=_uncertainty(r.scatter, "share_Ek_linear", f"band = {SEED_SD_FACTOR:g} sd, of the gap sqrt(2) x "
                                 "that"),
        verdict=decision.verdict(),
        test=f"dominance: every broken sample's linear share - band > {LINEAR_DOMINANCE:g} %; grouping: the "
             "mean "
             f"linear share below cohesion {COHESION_SPLIT_MPA:g} MPa minus the mean above > "
             f"{COHESION_GROUP_GAP:g} points over the band and permutation p < {ALPHA}; reproduced if both, "
             "partly if only the dominance, not reproduced if not the dominance",
        note=_note("" if np.isfinite(diff) else "the cohesion grouping is not testable here",
                   _per_case(r.scatter, "share_Ek_linear"),
                   f"permutation test {PERMUTATIONS} shuffles of the cohesion labels, seed {PERMUTATION_SEED}"),
        decision=decision)


def _outcome_flips(scatter):
    """The sets whose outcome (broke) changes with the seed."""
    f = _measured(scatter, "broke")
    return set(f[f.sd > 0]["case"].astype(str))


def _break_word(k, n):
    return "reproduced" if k == n else "partly reproduced" if k else "not reproduced"


def breaking(r):
    mm = r.micro_macro
    compared = mm[mm.study_broke.notna()]
    same = compared.broke.astype(str) == compared.study_broke.astype(str)
    agree_all = int(same.sum())
    consistent = compared[~compared.set_id.isin(r.contradictory)]
    agree = int(same[consistent.index].sum()) if len(consistent) else 0
    ceiling = len(consistent) + sum(max(sum(o), len(o) - sum(o)) for _, o in r.contradictions)
    n_broke = int((mm.broke.astype(str) == "True").sum())
    flips = _outcome_flips(r.scatter) if len(r.scatter) else set()
    agreeing = set(consistent.set_id[same[consistent.index]])
    decision = None
    if len(consistent):
        hits = same[consistent.index].to_numpy(float)
        changes = np.array([float(i in flips) for i in consistent.set_id])
        elsewhere = len(flips - set(consistent.set_id))   # flipping sets outside the consistent ones

        def judge(v, b):
            v, b = np.asarray(v, float), np.asarray(b, float)
            lo, hi = np.clip(v - b, 0, 1).sum(), np.clip(v + b, 0, 1).sum()
            worst, best = _break_word(lo, len(v)), _break_word(hi, len(v))
            return worst if worst == best else undecided(
                f"{elsewhere + int((b > 0).sum())} set(s) change outcome with the seed")

        decisive = np.nonzero(hits == 0)[0] if (hits == 0).any() else np.nonzero(changes > 0)[0]
        decision = Decision(
            quantity="same outcome as the study (1/0), one per consistent set", values=hits, bands=changes,
            threshold=f"all {len(consistent)} consistent sets (partly: some)", judge=judge, basis="none",
            cases=sorted(flips & set(consistent.set_id)), shown=int(decisive[0]) if len(decisive) else 0)
    if not len(compared):
        verdict = not_applicable("no set with a study value")
    elif decision is None:
        verdict = not_applicable("every set with a study value is one of its self-contradictory sets")
    else:
        verdict = decision.verdict()
    flip_text = ", ".join(sorted(flips))
    contradiction_text = "; ".join(" = ".join(f"{i} ({'broke' if b else 'intact'})" for i, b in zip(ids, outcomes))
                                   for ids, outcomes in r.contradictions)
    seed = _seed_text(r.scatter, "broke")
    study_count = f"{int(compared.study_broke.astype(bool).sum())} of {len(compared)} sets broke"
    return r.claim(
        id="which_samples_break",
        claim="which samples break within the study's loading (its Tables 3 and 5)",
        study=(study_count
               + (f"; identical sets with different outcomes (self-contradictory): {contradiction_text}; a "
                  f"deterministic model can match at most {ceiling} of {len(compared)}" if r.contradictions else "")
               if len(compared) else f"{NO_STUDY} (no set is the study's)"),
        summary_study=study_count if len(compared) else NO_STUDY,
        ours=(f"{n_broke} broke; same outcome as the study for {agree} of the {len(consistent)} consistent sets "
              f"({agree_all} of {len(compared)} in all)" if r.contradictions else
              f"{n_broke} broke; same outcome as the study for {agree} of {len(compared)} sets" if len(compared)
              else f"{n_broke} of {len(mm)} sets broke"),
        uncertainty=(f"broke: {seed}" if seed else
                     "broke: no seed scatter measured (snakemake uncertainty); scored on the outcomes alone")
        + (f"; outcome changes with the seed for {flip_text if len(flip_text) <= 40 else f'{len(flips)} sets'}"
           if flips else ""),
        verdict=verdict,
        test="scored on the study's consistent sets (its identical sets with different outcomes left out, found "
             "by equal density, micro E, nu, cohesion and tan): reproduced if every one has the study's outcome, "
             "partly if some, not reproduced if none; undecided if sets whose outcome changes with the seed "
             "change the verdict",
        note=_note("the strain cap (5 %) is the study's total platen travel; a set that has not failed by then "
                   "counts as not broken, as in the study's limited simulation time"
                   + (f"; differing consistent sets: {', '.join(sorted(set(consistent.set_id) - agreeing))}"
                      if len(consistent) and agree < len(consistent) else ""),
                   f"outcome changes with the seed for {flip_text}" if len(flip_text) > 40 else "",
                   _per_case(r.scatter, "broke")),
        decision=decision)


CLAIMS = (proportional, ratio, cohesion, poisson, potential, kinetic, breaking)


def claims(micro_macro, energy, scatter=None):
    """Section 4.2.4 claims, in the table's order; `scatter` is the seed scatter (analysis.uncertainty.SeedScatter;
    None: nothing measured)."""
    r = context(micro_macro, energy, scatter)
    return [claim(r) for claim in CLAIMS]
