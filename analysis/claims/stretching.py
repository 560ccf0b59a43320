"""Uniaxial stretching: the study's claims (Section 4.4.3), one function per claim.

    claims(strength, cracks, young, study_strength, study_types, scatter) -> [Claim]

The inputs are the tables analysis/stretching_tables.py builds (stretching_strength, stretching_crack_types,
stretching_k_to_young) and the study's Tables 11 and 12; this module imports nothing from it (stretching_tables
imports this one). Every claim's test tells the claim from a plausible alternative (analysis/claim_stats.py) and
carries the seed scatter of the numbers it reads (analysis/uncertainty.py, `--scatter`); the thresholds below are
fixed before any comparison. Without a seed-scatter table the intervals come from the fits' own residuals (wide
with three points) and the uncertainty column says so.

The slope and exponent claims are decided on fits over the velocities or over normalK (basis 'points': one value
per model where the verdict combines the models' verdicts); the strain-at-peak claims on a coefficient of variation
against a tolerance plus SEED_SD_FACTOR x the seed's relative sd (basis 'seeds'); the type-I claim on a
permutation test (basis 'none').
"""
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from analysis import claim_stats
from analysis.claims.record import Claim, Decision, verdict_kind
from analysis.stretching import coefficient_of_variation

SCENE = "stretching"
TITLE = "Uniaxial stretching: the study's claims (Section 4.4.3)"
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
UNCERTAINTY_CHARS = 160    # a longer uncertainty text moves to the note's end
LINEAR_MARKS = (1.0,) + tuple(claim_stats.ALTERNATIVE_EXPONENTS)


# ---------------------------------------------------------------------------------------------------
# Shared helpers


def case_id(model, velocity_mm_s):
    """The run id the seed-scatter table names a stretching case by: 'A_v5'."""
    return f"{model}_v{velocity_mm_s:g}"


def run_ids(frame):
    return tuple(case_id(m, v) for m, v in zip(frame.model, frame.velocity_mm_s))


def has_scatter(scatter):
    return scatter is not None and len(scatter) > 0


def rel_sigmas(frame, quantity, scatter):
    """Relative seed sd of `quantity` per row (its own case, else the pooled one); None without any."""
    if not has_scatter(scatter):
        return None
    s = np.array([scatter.rel_sd(SCENE, quantity, case_id(m, v)) for m, v in zip(frame.model, frame.velocity_mm_s)])
    return s if np.all(np.isfinite(s)) and len(s) else None


def scatter_text(scatter, quantity):
    if not has_scatter(scatter):
        return "no seed scatter measured (snakemake uncertainty): intervals from the fit residuals only"
    return scatter.text(SCENE, quantity)


def scatter_cases(scatter, quantity):
    """The seed-scatter cases whose sds the pooled relative sd of `quantity` is taken over."""
    if not has_scatter(scatter):
        return ()
    f = scatter.frame
    return tuple(f[(f.scene == SCENE) & (f.quantity == quantity) & (f.n >= 2)]["case"])


def ranges_text(frame):
    if not len(frame):
        return "no run at the study's velocities"
    models = sorted(set(frame.model), key=lambda m: frame[frame.model == m].normalK.iloc[0])
    speeds = sorted(set(frame.velocity_mm_s))
    return (f"models {', '.join(models)} (normalK {frame.normalK.min():g}-{frame.normalK.max():g}), velocities "
            + ", ".join(f"{v:g}" for v in speeds) + f" mm/s ({len(frame)} runs)")


def study_frame(study_strength, models, speeds):
    """Table 11 as rows (model, velocity_mm_s, strength_MPa) for the study's own test."""
    rows = [{"model": m, "velocity_mm_s": float(v), "strength_MPa": float(study_strength.loc[int(v), m])}
            for m in models for v in speeds if m in study_strength.columns and int(v) in study_strength.index]
    return pd.DataFrame(rows, columns=["model", "velocity_mm_s", "strength_MPa"])


def study_verdict(v):
    return {"reproduced": "the test passes on the study's own table"}.get(v, f"on the study's own table: {v}")


def log_pooled(frame, x, y, group, quantity, scatter):
    """Pooled log-log slope of frame[y] against frame[x] within groups; sigma of log y = the relative seed sd.
    Returns the slope and the rows it was fitted to."""
    sel = frame[(frame[x] > 0) & (frame[y] > 0)]
    sigma = rel_sigmas(sel, quantity, scatter)
    return claim_stats.within_group_slope(np.log(sel[x]), np.log(sel[y]), sel[group], sigma), sel


def exponent_of(sel, column, quantity, scatter):
    sel = sel[(sel[column] > 0)].sort_values("velocity_mm_s")
    rel = rel_sigmas(sel, quantity, scatter)
    sigma = None if rel is None else rel * sel[column].to_numpy()
    return claim_stats.power_exponent(sel.velocity_mm_s, sel[column], sigma, offset=False)


# ---------------------------------------------------------------------------------------------------
# The rules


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


def cv_verdict(cv, band):
    """'Independent of velocity and k': the spread over the runs (cv) is not larger than the tolerance plus the seed
    band (SEED_SD_FACTOR x the seed's relative sd); undecided when the seed band alone exceeds the tolerance."""
    if not np.isfinite(cv):
        return "not testable here"
    band = band if np.isfinite(band) else 0.0
    if cv <= CV_TOLERANCE + band:
        if band >= CV_TOLERANCE:
            return claim_stats.undecided(f"the seed scatter alone ({band:.2f}) exceeds the tolerance {CV_TOLERANCE:g}")
        return "reproduced"
    return "partly reproduced" if cv <= CV_PARTLY + band else "not reproduced"


# ---------------------------------------------------------------------------------------------------
# Decisions: the numbers a verdict read, and its rule on them


def estimate(fit):
    return fit.slope if isinstance(fit, claim_stats.Slope) else fit.p


def half_width(fit):
    return (fit.hi - fit.lo) / 2


def moved(fit, value, band):
    """`fit` with its estimate at `value` and its 95 % interval scaled to half-width `band` in proportion (an
    asymmetric interval keeps its shape; today's numbers give today's interval; an unbounded one stays so)."""
    v0, b0 = estimate(fit), half_width(fit)
    if not np.isfinite(b0) or (value == v0 and band == b0):
        lo, hi = fit.lo, fit.hi
    elif b0 == 0:
        lo = hi = float(value)
    else:
        lo, hi = value - band * (v0 - fit.lo) / b0, value + band * (fit.hi - v0) / b0
    return replace(fit, **{"slope" if isinstance(fit, claim_stats.Slope) else "p": float(value), "lo": lo, "hi": hi})


def nearness(fit, marks):
    """Distance of the fit's interval ends to the nearest of its thresholds, in half-widths (inf: no interval)."""
    b = half_width(fit)
    if not (np.isfinite(b) and b > 0):
        return np.inf
    return min(abs(end - t) for end in (fit.lo, fit.hi) for t in marks) / b


def decisive(verdicts, combined, distances):
    """The model that decided the combined verdict: among those whose own verdict made it (all for 'reproduced',
    the not reproduced ones for 'partly'), the one nearest its threshold."""
    kind = verdict_kind(combined)
    pick = [i for i, v in enumerate(verdicts)
            if (v != "reproduced" if kind == "partly reproduced" else verdict_kind(v) == kind)]
    return min(pick or range(len(verdicts)), key=lambda i: distances[i])


def fit_decision(quantity, fits, rule, threshold, frames, x, t_based, marks=(), combined=False):
    """Decision on slopes or exponents (basis 'points'): one value and half-width per fit; the rule judges each fit
    moved to the given numbers (`combined`: and combines the models' verdicts; the quantity names the model shown).
    `frames`: the rows each fit read; `x`: the name of their abscissa (fitted as its log)."""
    fits, frames = list(fits), list(frames)

    def judge(values, bands):
        verdicts = [rule(moved(f, v, b)) for f, v, b in zip(fits, values, bands)]
        return combine(verdicts) if combined else verdicts[0]
    verdicts = [rule(f) for f in fits]
    shown = decisive(verdicts, combine(verdicts), [nearness(f, marks) for f in fits]) if combined else 0
    if combined:
        quantity = f"{quantity} (shown: {frames[shown].model.iloc[0] if len(frames[shown]) else '-'})"
    return Decision(quantity, [estimate(f) for f in fits], [half_width(f) for f in fits], threshold, judge,
                    basis="points", cases=run_ids(pd.concat(frames)), points=len(frames[shown]), dof=fits[shown].dof,
                    t_based=t_based, shown=shown, x=np.log(frames[shown][x].to_numpy(float)))


def make_claim(id_, claim, study, ours, uncertainty, range_ours, decision, verdict, test, note, summary_study):
    """A stretching Claim; an uncertainty text beyond UNCERTAINTY_CHARS keeps its first clause, the rest ends the
    note."""
    if len(uncertainty) > UNCERTAINTY_CHARS:
        head, _, rest = uncertainty.partition("; ")
        uncertainty, note = head[:UNCERTAINTY_CHARS], f"{note}; uncertainty: {rest or uncertainty}"
    return Claim(scene=SCENE, id=id_, claim=claim, study=study, ours=ours, verdict=verdict, test=test,
                 uncertainty=uncertainty, range_study=STUDY_RANGE, range_ours=range_ours, note=note,
                 decision=decision, summary_study=summary_study)


@dataclass
class Pulls:
    """What every claim reads: the stable pulls at the study's velocities and the study's models among them."""
    ok: pd.DataFrame
    pulls: pd.DataFrame
    speeds: list
    twins: set
    weak: list
    stiff: list
    study_k: dict
    no_speed: object
    not_applicable: object
    scatter: object

    @classmethod
    def of(cls, strength, study_strength, scatter):
        ok = strength[strength.status == "ok"]
        speeds = sorted(v for v in ok.velocity_mm_s.unique()
                        if abs(v - round(v)) < 1e-9 and int(round(v)) in study_strength.index)
        twins = set(ok.model[ok.study_twin]) if "study_twin" in ok else set(ok.model)
        no_speed = None if speeds else "not applicable (no pull at a velocity of the study's Table 11: 5, 10, 50 mm/s)"
        not_applicable = ("not applicable (no model of the study's Table 10 with its normalK)" if not twins else
                          no_speed)
        weak, stiff = ([m for m in group if m in twins] for group in (("A", "B", "C"), ("E", "F", "G")))
        study_k = {m: float(ok[ok.model == m].normalK.iloc[0]) for m in twins}
        return cls(ok, ok[ok.velocity_mm_s.isin(speeds)], speeds, twins, weak, stiff, study_k, no_speed,
                   not_applicable, scatter)

    def verdict(self, decision, about_models=False):
        """A claim's verdict: 'not applicable' without a pull at the study's velocities (or, for a claim `about_models`
        A-C or E-G, without the study's models), else its decision's, else 'not testable here'."""
        if about_models and self.not_applicable:
            return self.not_applicable
        if decision is not None:
            return decision.verdict()
        return (None if about_models else self.no_speed) or "not testable here"

    def with_k(self, frame):
        return frame.assign(normalK=[self.study_k.get(m, np.nan) for m in frame.model])

    def models(self):
        return sorted(set(self.pulls.model), key=lambda m: self.pulls[self.pulls.model == m].normalK.iloc[0])

    def of_models(self, models):
        return self.pulls[self.pulls.model.isin(models)]

    def slope_over_k(self, models, study_strength):
        """Pooled log-log slope of strength vs normalK over `models` (ours, its rows; the study's Table 11)."""
        slope, sel = log_pooled(self.of_models(models), "normalK", "strength_MPa", "velocity_mm_s", "strength_Pa",
                                self.scatter)
        st_slope, _ = log_pooled(self.with_k(study_frame(study_strength, models, self.speeds)), "normalK",
                                 "strength_MPa", "velocity_mm_s", "strength_Pa", None)
        return slope, sel, st_slope

    def pooled_decision(self, quantity, slope, sel, rule, threshold, scatter_quantity):
        return fit_decision(quantity, [slope], rule, threshold, [sel], "normalK",
                            rel_sigmas(sel, scatter_quantity, self.scatter) is None)


# ---------------------------------------------------------------------------------------------------
# The claims, in the study's order


def strength_weak_in_k(p, study_strength):
    """1. Strength weakly dependent on k for the weak models A-C; alternative: a strong increase with k."""
    weak, speeds = p.weak, p.speeds
    slope, fitted, st_slope = p.slope_over_k(weak, study_strength)
    sel = p.of_models(weak)
    ratios = {v: sel[sel.velocity_mm_s == v].strength_MPa.max() / sel[sel.velocity_mm_s == v].strength_MPa.min()
              for v in speeds if (sel.velocity_mm_s == v).sum() >= 2}
    decision = None if p.not_applicable or len(weak) < 2 else p.pooled_decision(
        "log-log slope of strength on normalK, A-C", slope, fitted,
        lambda s: band_verdict(s, -WEAK_K_SLOPE, WEAK_K_SLOPE), f"inside +-{WEAK_K_SLOPE:g}", "strength_Pa")
    return make_claim(
        "strength_weak_in_k_models_a_c", "strength weakly dependent on k for weak models A-C (Table 11, Fig. 32-34)",
        f"Table 11 A-C: pooled log-log slope of strength vs normalK {st_slope.slope:.3f}; max/min "
        + ", ".join(f"{v:g} mm/s {study_strength.loc[int(v), weak].max() / study_strength.loc[int(v), weak].min():.3f}"
                    for v in speeds) if weak and speeds else "max/min strength over A-C about 1.01",
        (f"pooled {slope.text()}; max/min " + ", ".join(f"{v:g} mm/s {r:.3g}" for v, r in ratios.items()))
        if len(weak) >= 2 else "fewer than two weak models",
        f"slope interval from {len(fitted)} runs; {scatter_text(p.scatter, 'strength_Pa')}",
        ranges_text(sel), decision,
        p.verdict(decision, about_models=True),
        f"weak = the 95 % interval of the log-log slope of strength vs normalK (one intercept per velocity) inside "
        f"+-{WEAK_K_SLOPE:g}; not reproduced if it lies outside; alternative: strong increase (slope >= "
        f"{STRONG_K_SLOPE:g}, the stiff models' claim)",
        "normalK of C is 10 x A's; figure stretching_stress_strain.png",
        f"log-log slope {st_slope.slope:.3f}; max/min about 1.01" if weak and speeds else "max/min about 1.01")


def exponent_decision(p, quantity, fits, frames, column, scatter_quantity):
    """Per model: 'p = 1 inside the exponent's interval, 0.5 and 2 outside'; over the models: combine."""
    frames = [f[f[column] > 0] for f in frames]
    return fit_decision(quantity, fits, claim_stats.linearity_verdict,
                        "1 inside the 95 % interval, 0.5 and 2 outside; every model", frames, "velocity_mm_s",
                        rel_sigmas(pd.concat(frames), scatter_quantity, p.scatter) is None, marks=LINEAR_MARKS,
                        combined=True)


def strength_linear_in_v(p, study_strength):
    """2. Strength almost linear in velocity for the weak models; alternatives: exponents 0.5 and 2."""
    weak, speeds = p.weak, p.speeds
    frames = {m: p.pulls[p.pulls.model == m] for m in weak}
    exps = {m: exponent_of(f, "strength_MPa", "strength_Pa", p.scatter) for m, f in frames.items()}
    st_exps = {m: claim_stats.power_exponent(speeds, [study_strength.loc[int(v), m] for v in speeds], offset=False)
               for m in weak}
    decision = None if p.not_applicable or len(speeds) < 2 or not exps else exponent_decision(
        p, "exponent p of strength = a v^p per model", list(exps.values()), list(frames.values()), "strength_MPa",
        "strength_Pa")
    return make_claim(
        "strength_linear_in_v_models_a_c",
        "strength almost linear in velocity for weak models A-C (dynamic strengthening, Table 11)",
        "Table 11: exponent p of strength = a v^p: " + ", ".join(f"{m} {e.p:.2f}" for m, e in st_exps.items()),
        "; ".join(f"{m} {e.text()}" for m, e in exps.items()) if exps else "no weak model",
        f"profile intervals of p from the velocities per model; {scatter_text(p.scatter, 'strength_Pa')}",
        ranges_text(p.of_models(weak)), decision,
        p.verdict(decision, about_models=True),
        "per model: reproduced if p = 1 is inside the exponent's 95 % interval and 0.5 and 2 are outside "
        "(claim_stats.linearity_verdict); over A-C: reproduced if every model is, partly if some are",
        "figure stretching_stress_strain.png",
        "exponent " + ", ".join(f"{m} {e.p:.2f}" for m, e in st_exps.items()) if st_exps else "almost linear")


def strength_strong_in_k(p, study_strength):
    """3. Strong increase of strength with k for the stiff models; alternative: a weak dependence."""
    stiff, speeds = p.stiff, p.speeds
    slope, fitted, st_slope = p.slope_over_k(stiff, study_strength)
    sel = p.of_models(stiff)
    label = f"{stiff[0]}-{stiff[-1]}" if stiff else "E-G"
    ratio = {}
    for v in speeds if len(stiff) >= 2 else ():
        at = sel[sel.velocity_mm_s == v].set_index("model").strength_MPa
        ratio[v] = at.get(stiff[-1], np.nan) / at.get(stiff[0], np.nan)
    decision = None if p.not_applicable or len(stiff) < 2 else p.pooled_decision(
        f"log-log slope of strength on normalK, {label}", slope, fitted, lambda s: at_least_verdict(s, STRONG_K_SLOPE),
        f">= {STRONG_K_SLOPE:g} (partly: > 0, below)", "strength_Pa")
    return make_claim(
        "strength_strong_in_k_models_e_g", f"strong increase of strength with k for stiff models {label} (Table 11)",
        (f"Table 11 {label}: pooled log-log slope {st_slope.slope:.2f}; {stiff[-1]}/{stiff[0]} "
         + ", ".join(f"{v:g} mm/s {study_strength.loc[int(v), stiff[-1]] / study_strength.loc[int(v), stiff[0]]:.2f}"
                     for v in speeds)) if len(stiff) >= 2 and speeds else "G/E about 9 at 5 and 10 mm/s",
        (f"pooled {slope.text()}; {stiff[-1]}/{stiff[0]} " + ", ".join(f"{v:g} mm/s {r:.2f}" for v, r in ratio.items()))
        if len(stiff) >= 2 else "fewer than two stiff models run",
        f"slope interval from {len(fitted)} runs; {scatter_text(p.scatter, 'strength_Pa')}",
        ranges_text(sel), decision,
        p.verdict(decision, about_models=True),
        f"strong = the 95 % interval of the log-log slope of strength vs normalK (one intercept per velocity) above "
        f"{STRONG_K_SLOPE:g}; partly: provably positive but below; not reproduced: not provably positive and below",
        "normalK of G is 10 x E's",
        f"log-log slope {st_slope.slope:.2f}; G/E about 9" if len(stiff) >= 2 and speeds else "G/E about 9")


def type_i_for_weak_or_fast(p, cracks, study_types):
    """4. Type I for the weakest models and for high velocity; alternative: type I regardless of model and velocity."""
    speeds = p.speeds
    ct = cracks[(cracks.status == "ok") & cracks.velocity_mm_s.isin(speeds)]
    ct = ct[ct.model.isin(p.twins)]
    fastest = max(speeds) if speeds else np.nan
    inside, outside, pv = type_i_test(ct, ["A", "B"], fastest)
    study_rows = pd.DataFrame([{"model": m, "velocity_mm_s": float(v), "crack_type": study_types.loc[v, m]}
                               for v in study_types.index for m in study_types.columns])
    s_in, s_out, s_p = type_i_test(study_rows, ["A", "B"], float(study_types.index.max()))
    matches = int((ct.match == "yes").sum())
    # the number that decided: the group's share (< 1/2), the others' share (> 1/2), else the permutation p
    shown = 0 if inside < 0.5 else 1 if (np.isfinite(outside) and outside > 0.5) else 2
    decision = None if p.not_applicable else Decision(
        "type-I share in group, outside it; permutation p", (inside, outside, pv), (0.0, 0.0, 0.0),
        f">= {TYPE_I_GROUP_SHARE:.2g} in group and p <= {TYPE_I_ALPHA:g}; not: < 0.5 in group or > 0.5 outside",
        lambda values, bands: type_i_verdict(*values), basis="none", shown=shown)
    return make_claim(
        "type_i_marks_weak_or_fast", "type I cracking for the weakest models and for high velocity (Table 12)",
        f"Table 12: type I in {s_in:.0%} of A, B or {study_types.index.max()} mm/s runs, {s_out:.0%} of the others; "
        f"same test: permutation p = {s_p:.3f}, {study_verdict(type_i_verdict(s_in, s_out, s_p))}",
        (f"type I in {inside:.0%} of A, B or {fastest:g} mm/s runs, {outside:.0%} of the other runs "
         f"({len(ct)} runs, {int((ct.crack_type == 'I').sum())} type I); permutation p = {pv:.3f}; type equal to the "
         f"study's in {matches}/{len(ct)} runs") if len(ct) else "",
        f"permutation p from {PERMUTATIONS} shuffles of the group labels over our runs; crack type per seed not "
        "measured (the classifier's verdict on one packing)",
        ranges_text(ct), decision, p.verdict(decision, about_models=True),
        f"reproduced = >= {TYPE_I_GROUP_SHARE:.2g} of the group (A, B or the fastest pull) type I and the grouping "
        f"beats shuffled labels (one-sided p <= {TYPE_I_ALPHA:g}); not reproduced if < half of the group or > half "
        "of the other runs are type I (type I is then no mark of the group); else undecided",
        "classifier analysis/stretching.py (thresholds in config stretching.classifier); figures "
        "stretching_stress_strain.png, stretching_snapshots.png",
        f"type I in {s_in:.0%} of A, B, fastest; {s_out:.0%} of others")


def peak_strain_independent(p, id_, column, claim, study, fig, summary):
    """5, 8. Strain at an energy peak independent of velocity and k; alternative: a spread the seeds cannot make."""
    pulls, scatter = p.pulls, p.scatter
    cv = coefficient_of_variation(pulls[column])
    rel = scatter.rel_sd(SCENE, column) if has_scatter(scatter) else np.nan
    band = claim_stats.SEED_SD_FACTOR * rel if np.isfinite(rel) else 0.0
    decision = Decision(f"coefficient of variation of {column} over the runs", cv, band,
                        f"<= {CV_TOLERANCE:g} + band (partly <= {CV_PARTLY:g} + band); band >= {CV_TOLERANCE:g}: "
                        "undecided", lambda values, bands: cv_verdict(values[0], bands[0]), basis="seeds",
                        cases=scatter_cases(scatter, column)) if np.isfinite(cv) else None
    return make_claim(
        id_, claim, study,
        (f"strain {pulls[column].min():.3g}-{pulls[column].max():.3g}, coefficient of variation {cv:.2f} over "
         f"{len(pulls)} runs") if len(pulls) else "",
        (f"seed scatter allows a coefficient of variation of {band:.3f} ({scatter_text(scatter, column)})"
         if np.isfinite(rel) else
         scatter_text(scatter, column).split(":")[0] + ": the test is cv <= the tolerance alone"),
        ranges_text(pulls), decision, p.verdict(decision),
        f"independent = coefficient of variation over the runs <= {CV_TOLERANCE:g} + {claim_stats.SEED_SD_FACTOR:g} "
        f"x the seed's relative sd; partly <= {CV_PARTLY:g} + the same; undecided if the seed band alone exceeds "
        f"{CV_TOLERANCE:g}", f"figure {fig}", summary)


def ek_peak_strain_independent(p):
    return peak_strain_independent(
        p, "ek_peak_strain_independent", "strain_at_ek_peak",
        "strain at the kinetic-energy peak independent of velocity and k (Figs. 35-37)",
        "'in real numbers the strain is almost the same for all simulations'", "stretching_kinetic_energy.png",
        "strain almost the same in all runs")


def ep_peak_strain_independent(p):
    return peak_strain_independent(
        p, "ep_peak_strain_independent", "strain_at_ep_peak",
        "strain at the potential-energy peak independent of velocity and k (Figs. 38-40)",
        "'the strain for which peak of energy occurs seems not to depend on the stretching velocity and k'",
        "stretching_potential_energy.png", "peak strain not dependent on velocity and k")


def per_model_note(verdicts):
    return "per model: " + ", ".join(f"{m} {v}" for m, v in verdicts.items()) + "; figure stretching_max_energies.png"


def max_ek_linear_in_v(p):
    """6. Max kinetic energy about linear in velocity; alternatives: exponents 0.5 and 2."""
    pulls = p.pulls
    frames = {m: pulls[pulls.model == m] for m in p.models() if (pulls.model == m).sum() >= 3}
    ek = {m: exponent_of(f, "max_ek_J", "max_ek_J", p.scatter) for m, f in frames.items()}
    decision = exponent_decision(p, "exponent p of max Ek = a v^p per model", list(ek.values()),
                                 list(frames.values()), "max_ek_J", "max_ek_J") if ek else None
    return make_claim(
        "max_ek_linear_in_v", "max kinetic energy about linear in velocity (Fig. 45)",
        "'almost linear dependence' for every k",
        "exponent p of max Ek = a v^p: "
        + "; ".join(f"{m} {e.p:.2f} ({e.lo:.2f} to {e.hi:.2f})" for m, e in ek.items()),
        f"profile intervals of p per model (3 velocities, 1 dof); {scatter_text(p.scatter, 'max_ek_J')}",
        ranges_text(pulls), decision, p.verdict(decision),
        "per model: reproduced if p = 1 is inside the exponent's 95 % interval and 0.5 and 2 outside; over the models: "
        "reproduced if every model is, partly if some are, not reproduced if most are not",
        per_model_note({m: claim_stats.linearity_verdict(e) for m, e in ek.items()}), "almost linear for every k")


def max_ep_constant_in_v(p):
    """7. Max potential energy about constant in velocity; alternative: it grows with velocity."""
    pulls = p.pulls
    frames = {m: pulls[(pulls.model == m) & (pulls.max_ep_J > 0)] for m in p.models()}
    frames = {m: f for m, f in frames.items() if len(f) >= 3}
    ep = {m: claim_stats.linear_fit(np.log(f.velocity_mm_s), np.log(f.max_ep_J), rel_sigmas(f, "max_ep_J", p.scatter))
          for m, f in frames.items()}

    def rule(s):
        return band_verdict(s, -CONSTANT_SLOPE, CONSTANT_SLOPE)
    spans = {m: pulls[pulls.model == m].max_ep_J.max() / pulls[pulls.model == m].max_ep_J.min() for m in ep}
    decision = fit_decision("log-log slope of max Epot on velocity per model", ep.values(), rule,
                            f"inside +-{CONSTANT_SLOPE:g}; every model", frames.values(), "velocity_mm_s",
                            rel_sigmas(pd.concat(frames.values()), "max_ep_J", p.scatter) is None,
                            marks=(-CONSTANT_SLOPE, CONSTANT_SLOPE), combined=True) if ep else None
    return make_claim(
        "max_ep_constant_in_v", "max potential energy about constant in velocity (Fig. 46)",
        "'almost constant'; e.g. 200 000 N/mm: about 80 000 (printed as J) at 5-50 mm/s",
        "log-log slope of max Epot vs velocity: " + "; ".join(f"{m} {s.slope:.2f} ({s.lo:.2f} to {s.hi:.2f}), max/min "
                                                             f"{spans[m]:.2f}" for m, s in ep.items()),
        f"slope intervals per model (3 velocities); {scatter_text(p.scatter, 'max_ep_J')}",
        ranges_text(pulls), decision, p.verdict(decision),
        f"per model: constant = the 95 % interval of the log-log slope of max Epot vs velocity inside "
        f"+-{CONSTANT_SLOPE:g} (5-50 mm/s: <= 1.33 x); not reproduced outside; over the models as claim 6",
        per_model_note({m: rule(s) for m, s in ep.items()}), "almost constant, e.g. about 80 000 at 5-50 mm/s")


def max_ep_strong_in_k(p):
    """9. Max potential energy strongly dependent on k; alternative: weakly or not."""
    pulls = p.pulls
    slope, sel = log_pooled(pulls, "normalK", "max_ep_J", "velocity_mm_s", "max_ep_J", p.scatter)
    decision = p.pooled_decision("log-log slope of max Epot on normalK", slope, sel,
                                 lambda s: at_least_verdict(s, STRONG_EP_SLOPE),
                                 f">= {STRONG_EP_SLOPE:g} (partly: > 0, below)", "max_ep_J") if len(pulls) else None
    return make_claim(
        "max_ep_strong_in_k", "max potential energy strongly dependent on k (Figs. 38-40)",
        "'the maximum value of potential energy strongly depends on elastic stiffness'",
        f"pooled log-log {slope.text()} of max Epot vs normalK" if len(pulls) else "",
        f"slope interval from {len(sel)} runs; {scatter_text(p.scatter, 'max_ep_J')}",
        ranges_text(pulls), decision, p.verdict(decision),
        f"strong = the 95 % interval of the log-log slope of max Epot vs normalK (one intercept per velocity) above "
        f"{STRONG_EP_SLOPE:g}; partly: provably positive but below; not reproduced: not provably positive and below",
        "figure stretching_max_energies.png", "strongly depends on elastic stiffness")


def claims(strength, cracks, young, study_strength, study_types, scatter=None):
    """The Section 4.4.3 claims as Claims. `scatter`: an analysis.uncertainty.SeedScatter (None or empty: no seed
    scatter). `young` (Table 10 analog) is not read by any claim."""
    p = Pulls.of(strength, study_strength, scatter)
    return [strength_weak_in_k(p, study_strength), strength_linear_in_v(p, study_strength),
            strength_strong_in_k(p, study_strength), type_i_for_weak_or_fast(p, cracks, study_types),
            ek_peak_strain_independent(p), ep_peak_strain_independent(p), max_ek_linear_in_v(p),
            max_ep_constant_in_v(p), max_ep_strong_in_k(p)]
