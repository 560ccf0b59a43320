"""The claims of the Brazilian disc test (study Section 4.3.3, Figs. 16, 17, 19-23), one function per claim.

Each function reads the stable discs (`Discs`: the runs of analysis.brazilian.analyse in ascending Rmax/Rmin, the
seed scatter, the figures' names) and returns a `Claim` whose `Decision` holds the numbers its verdict was decided
on and the rule as a function of them. Thresholds are fixed here, before any comparison; every number a verdict
reads carries its uncertainty band (claim_stats.SEED_SD_FACTOR x its seed sd, analysis/uncertainty.py; a fit's 95 %
interval for the curvature claims) and a verdict holds only if it holds over the whole band ('undecided (why)'
otherwise, claim_stats.bounded_verdict).
"""
from dataclasses import dataclass

import numpy as np

from analysis.brazilian import (ELASTIC_CHECK, STUDY_RMAX_OVER_RMIN, band_area_fraction, linear_fit,
                                relative_spread)
from analysis.claim_stats import (SEED_SD_FACTOR, Curvature, band_text, bounded_verdict, curvature,
                                  curvature_verdict, undecided)
from analysis.claims.record import Claim, Decision
from analysis.uncertainty import SeedScatter

STRONG_PMAX = (1.5, 1.1)        # Pmax(largest Rmax/Rmin) / Pmax(smallest): strong / some dependence
WEAK_DC = 0.25                  # relative spread (max-min)/mean of d_c that counts as weak
ELASTIC_GAMMA = (0.02, 0.10)    # |Gamma|/W at 0.25 d_c: near zero / small
MONOTONE = 0.05                 # largest fall of Gamma below its running maximum, / Gamma(d_c)
NONELASTIC = 0.01               # Gamma(d_c)/W(d_c) above which non-elastic transfer is visible
EXPONENT = ((1.8, 2.2), (1.5, 2.5))
BAND_SHARE = 0.5                # share of broken bonds in the loading-plane band for a central crack
STUDY_RANGE = (min(STUDY_RMAX_OVER_RMIN), max(STUDY_RMAX_OVER_RMIN))
SCENE = "brazilian"             # the scene's name in the seed-scatter table
CURVATURE_TEST = ("curvature test (claim_stats.curvature): fit {y} = a + b u + c u^2, u = {x} mapped onto [-1, 1] "
                  "(points weighted by 1/seed sd where measured); not reproduced if c's 95 % interval excludes 0; "
                  "reproduced only if it holds 0 and excludes the c of {y} = a + b ({x})^0.5 and = a + b ({x})^2 "
                  "fitted to the same points; else undecided; fewer than 4 runs: not testable here")
NO_BAND = "no band: decided on the values alone"
PER_RUN = f"band = {SEED_SD_FACTOR:g} sd of each run (its own seeds, else the pooled sd)"


@dataclass
class Discs:
    """What every claim reads: the stable runs (ascending Rmax/Rmin), the seed scatter and the figures' file names."""
    runs: list
    scatter: SeedScatter
    figures: dict

    @property
    def n(self):
        return len(self.runs)

    @property
    def ids(self):
        return tuple(r["run_id"] for r in self.runs)

    def values(self, key):
        return np.array([r[key] for r in self.runs], float)

    def sds(self, quantity):
        """Each run's seed sd of `quantity` (its own seeds, else its value x the pooled relative sd)."""
        return np.array([self.scatter.sd(SCENE, quantity, r["run_id"], r[quantity]) for r in self.runs], float)

    def bands(self, quantity):
        """SEED_SD_FACTOR x each run's seed sd, 0 where none was measured."""
        b = SEED_SD_FACTOR * self.sds(quantity)
        return np.where(np.isfinite(b), b, 0.0)

    def uncertainty(self, quantities, what, without=NO_BAND):
        """(the short uncertainty text, the seed scatter per case for the note) of the quantities a verdict read."""
        measured = [q for q in quantities if not self.scatter.text(SCENE, q).startswith("no seed scatter")]
        missing = [q for q in quantities if q not in measured]
        short = "; ".join([f"{q}: seed sd {100 * self.scatter.rel_sd(SCENE, q):.1f} % pooled" for q in measured]
                          + ([f"{', '.join(missing)}: no seed scatter measured (snakemake uncertainty)"] if missing
                             else []))
        if not measured:
            return f"{short}; {without}", ""
        return f"{short}; {what}", "seed scatter: " + "; ".join(f"{q} {self.scatter.text(SCENE, q)}" for q in measured)

    def claim(self, id, figure, note="", uncertainty=("", ""), decision=None, verdict=None, **fields):
        """A Claim of this scene with the ranges every claim shares; the note names the figure and ends with the
        seed scatter per case. The verdict is the decision's ('not testable here' without one) unless given."""
        if verdict is None:
            verdict = "not testable here" if decision is None else decision.verdict()
        g = self.values("rmax_over_rmin")
        study = (f"Rmax/Rmin {STUDY_RANGE[0]:.3g}-{STUDY_RANGE[1]:.3g} ({len(STUDY_RMAX_OVER_RMIN)} discs, Rmin "
                 "0.1-0.027 mm at Rmax 0.2 mm)")
        if not len(g):
            ours = "no stable run"
        else:
            short = [f"from {g.min():.3g}" if g.min() > STUDY_RANGE[0] * 1.01 else "",
                     f"to {g.max():.3g}" if g.max() < STUDY_RANGE[1] * 0.99 else ""]
            short = " and ".join(s for s in short if s)
            ours = f"Rmax/Rmin {g.min():.3g}-{g.max():.3g} ({len(g)} runs)" + (
                f"; short of the study's range: only {short}" if short else "")
        text, detail = uncertainty
        note = "; ".join(s for s in (f"figure {self.figures[figure]}", note, detail) if s)
        return Claim(scene=SCENE, id=id, range_study=study, range_ours=ours, uncertainty=text, note=note,
                     decision=decision, verdict=verdict, **fields)


def _few(n):
    """Verdict of a claim across discs when there are too few stable runs (one disc: a material of one's own)."""
    return "not applicable (one disc)" if n == 1 else "not testable here"


def _nearest(values, bands, thresholds):
    """Index of the entry nearest its threshold in band units: the one that decides a per-run rule."""
    v, b, t = (np.asarray(a, float) for a in (values, bands, thresholds))
    distance = np.abs(v - t) / np.maximum(b, 1e-300)
    return int(np.nanargmin(distance)) if np.isfinite(distance).any() else 0


def _curvature_decision(curv, quantity, x, cases, t_based):
    """The curvature claims' Decision: c/|b| and its (symmetric) 95 % half-width over the fit's points (abscissae
    `x`, runs `cases`), judged by claim_stats.curvature_verdict against the alternatives' curvatures fitted to
    today's points."""
    alternatives = dict(curv.alternatives)

    def judge(values, bands):
        c, half = float(values[0]), float(bands[0])
        return curvature_verdict(Curvature(c, c - half, c + half, alternatives, curv.dof, curv.n))
    alt = ", ".join(f"x^{p:g} ({v:+.3f})" for p, v in alternatives.items())
    return Decision(quantity=quantity, values=(curv.c,), bands=((curv.hi - curv.lo) / 2,), judge=judge,
                    threshold=f"0 inside the interval and {alt} outside (0 outside: not reproduced)", basis="points",
                    cases=cases, points=curv.n, dof=curv.dof, t_based=t_based, x=x, degree=2)


def _linear(d, id, y_key, x, x_name, y_name, line, claim, study, summary, note):
    """'y is linear in x' (Fig. 23): the curvature test on the stable discs' y against x (Pmax on 1/Rmin, Epot(d_c)
    on Rmax/Rmin); `line` formats the straight line's slope and intercept, `note` its R^2."""
    y = d.values(y_key)
    slope, intercept, r2 = linear_fit(x, y)
    sd = d.sds(y_key)
    sigma = sd if np.all(np.isfinite(sd)) else None
    curv = curvature(x, y, sigma)
    used = np.isfinite(x) & np.isfinite(y) & (np.ones(d.n, bool) if sigma is None else sigma > 0)
    decision = (_curvature_decision(curv, f"relative curvature c/|b| of {y_name} on {x_name}", x[used],
                                    np.array(d.ids)[used], sigma is None) if np.isfinite(curv.c) else None)
    return d.claim(
        id, "scaling", note=note.format(r2=r2),
        uncertainty=d.uncertainty([y_key], "band: the curvature's 95 % interval from each point's seed sd, widened "
                                  "by the misfit", "band: the curvature's 95 % interval from the residuals alone "
                                  "(t, n - 3 dof)"),
        claim=claim, study=study, verdict=_few(d.n) if d.n < 2 else None, decision=decision,
        summary_study=summary,
        ours=(line.format(slope=slope, intercept=intercept) + f" ({d.n} runs); " + curv.text()) if d.n >= 2
        else "no stable run" if d.n == 0 else "one run",
        test=CURVATURE_TEST.format(y=y_name, x=x_name))


def pmax_linear_in_inv_rmin(d):
    return _linear(d, "pmax_linear_in_inv_rmin", "Pmax_N", np.array([1.0 / r["rmin_m"] for r in d.runs]), "1/Rmin",
                   "Pmax", "Pmax = {slope:.4g} N m x (1/Rmin) + {intercept:.4g} N",
                   "Pmax is linear in 1/Rmin at fixed Rmax (Fig. 23)",
                   "'almost perfectly linear' (Fig. 23; no numbers printed)", "'almost perfectly linear' (no numbers)",
                   "R^2 of the line {r2:.4f} (the former test, R^2 >= 0.95, also passes Pmax ~ Rmin^-0.5 and "
                   "Rmin^-2 on these abscissae)")


def epot_dc_linear_in_rmax_over_rmin(d):
    return _linear(d, "epot_dc_linear_in_rmax_over_rmin", "Epot_dc_J", d.values("rmax_over_rmin"), "Rmax/Rmin",
                   "Epot(d_c)", "Epot(d_c) = {slope:.4g} J x Rmax/Rmin + {intercept:.4g} J",
                   "The potential energy at d_c is linear in Rmax/Rmin (Fig. 23)",
                   "'a quite similar behaviour' to Pmax's almost perfect linearity (no numbers printed)",
                   "'quite similar' to Pmax's linearity (no numbers)",
                   "Epot = bonds + particle contacts + plate contacts; R^2 of the line {r2:.4f} (the former R^2 test "
                   "could not tell a line from x^0.5 or x^2)")


def pmax_depends_strongly_on_rmin(d):
    pmax, sd, g = d.values("Pmax_N"), d.sds("Pmax_N"), d.values("rmax_over_rmin")
    fields = dict(claim="Pmax depends strongly on Rmin: discs of smaller particles are stronger (Figs. 19, 23)",
                  study="'strongly depend', 'significant mechanical strengthening' (no numbers printed)",
                  summary_study="'strongly depend' (no numbers)",
                  uncertainty=d.uncertainty(["Pmax_N"], f"band = {SEED_SD_FACTOR:g} sd of the ratio from both ends' "
                                            "sd (independent seeds)"),
                  test=f"ratio of the largest to the smallest Rmax/Rmin's Pmax: reproduced if ratio - band >= "
                       f"{STRONG_PMAX[0]}, partly if the band lies in [{STRONG_PMAX[1]}, {STRONG_PMAX[0]}), not "
                       f"reproduced if ratio + band < {STRONG_PMAX[1]}, else undecided")
    if d.n < 2:
        return d.claim("pmax_depends_strongly_on_rmin", "load", ours="fewer than 2 stable runs", verdict=_few(d.n),
                       **fields)
    ratio = pmax[-1] / pmax[0]
    rel = np.hypot(sd[-1] / pmax[-1], sd[0] / pmax[0])
    band = SEED_SD_FACTOR * ratio * rel if np.isfinite(rel) else np.nan
    decision = Decision(quantity="Pmax(largest Rmax/Rmin) / Pmax(smallest)", values=(ratio,), bands=(band,),
                        threshold=f">= {STRONG_PMAX[0]} (partly >= {STRONG_PMAX[1]})",
                        judge=lambda v, b: bounded_verdict(v[0], b[0], *STRONG_PMAX), cases=(d.ids[-1], d.ids[0]))
    return d.claim("pmax_depends_strongly_on_rmin", "load", decision=decision,
                   ours=f"Pmax(Rmax/Rmin={g[-1]:.3g}) / Pmax(Rmax/Rmin={g[0]:.3g}) = {band_text(ratio, band)}; "
                        f"relative spread {relative_spread(pmax):.3f}", **fields)


def dc_weak_in_rmax_over_rmin(d):
    d_c, pmax, sd = d.values("d_c_m"), d.values("Pmax_N"), d.sds("d_c_m")
    fields = dict(claim="The critical displacement d_c depends only weakly on Rmax/Rmin (Figs. 19, 23)",
                  study="d_c from about 0.10 to 0.12 mm (relative spread 0.18) on D = 10 mm (d_c/D 0.010-0.012)",
                  summary_study="d_c 0.10-0.12 mm (relative spread 0.18)",
                  uncertainty=d.uncertainty(["d_c_m"], f"band = {SEED_SD_FACTOR:g} sd of the spread from its largest "
                                            "and smallest d_c (independent seeds)"),
                  test=f"relative spread (max - min) / mean of d_c: reproduced if spread + band <= {WEAK_DC} and the "
                       "spread is below Pmax's, partly if only the first, not reproduced if spread - band > "
                       f"{WEAK_DC}, else undecided")
    if d.n < 2:
        return d.claim("dc_weak_in_rmax_over_rmin", "scaling", ours="fewer than 2 stable runs", verdict=_few(d.n),
                       **fields)
    spread_dc, spread_p = relative_spread(d_c), relative_spread(pmax)
    hi, lo = int(np.argmax(d_c)), int(np.argmin(d_c))
    band = SEED_SD_FACTOR * np.hypot(sd[hi], sd[lo]) / np.mean(d_c)

    def judge(v, b):
        verdict = bounded_verdict(v[0], b[0], WEAK_DC, above=False)
        return "partly reproduced" if verdict == "reproduced" and not v[0] < spread_p else verdict
    decision = Decision(quantity="relative spread (max - min) / mean of d_c", values=(spread_dc,), bands=(band,),
                        threshold=f"<= {WEAK_DC} (and below Pmax's {spread_p:.3f})", judge=judge,
                        cases=(d.ids[hi], d.ids[lo]))
    dc_over_d = d.values("d_c_over_D")
    return d.claim("dc_weak_in_rmax_over_rmin", "scaling", decision=decision,
                   ours=f"d_c/D {min(dc_over_d):.4f}-{max(dc_over_d):.4f}; relative spread "
                        f"{band_text(spread_dc, band)} (Pmax: {spread_p:.3f})", **fields)


def elastic_regime_first(d):
    elastic, bands = d.values("elastic_gamma_over_W"), d.bands("elastic_gamma_over_W")
    broken = max((r["elastic_bonds_broken"] for r in d.runs), default=0)

    def judge(v, b):
        """The worst run (the largest |Gamma|/W) against the thresholds over its band."""
        i = int(np.nanargmax(v))
        verdict = bounded_verdict(v[i], b[i], *ELASTIC_GAMMA, above=False)
        return "partly reproduced" if verdict == "reproduced" and broken > 0 else verdict
    i = int(np.nanargmax(elastic)) if np.isfinite(elastic).any() else None
    decision = None if i is None else Decision(
        quantity="largest |Gamma|/W at 0.25 d_c over the runs", values=elastic, bands=bands, judge=judge,
        threshold=f"<= {ELASTIC_GAMMA[0]} and no bond broken (partly <= {ELASTIC_GAMMA[1]})", cases=d.ids, shown=i)
    # the worst run's band, NaN (shown as 'no seed scatter') where none was measured
    worst_value, worst_band = ((elastic[i], SEED_SD_FACTOR * d.sds("elastic_gamma_over_W")[i]) if i is not None
                               else (np.nan, np.nan))
    return d.claim(
        "elastic_regime_first", "gamma", decision=decision,
        claim="Elastic regime first: at small displacement the load's work is all stored, Gamma ~ 0, no bond breaks "
              "(Figs. 20, 22)",
        study="'for small, elastic deformations ... Gamma vanishes'; 'no particle bond breaking'",
        summary_study="Gamma vanishes, no bond breaks (no numbers)",
        ours=f"largest |Gamma|/W at d = {ELASTIC_CHECK} d_c over the runs: "
             f"{band_text(worst_value, worst_band, '{:.2e}')}; bonds broken there: at most {broken}",
        uncertainty=d.uncertainty(["elastic_gamma_over_W"], f"band = {SEED_SD_FACTOR:g} sd of the worst run"),
        test=f"reproduced if |Gamma|/W + band <= {ELASTIC_GAMMA[0]} and no bond broke, partly if it is "
             f"<= {ELASTIC_GAMMA[1]} over the whole band (or bonds broke), not reproduced if |Gamma|/W - band > "
             f"{ELASTIC_GAMMA[1]}, else undecided")


def _count_verdict(lo_passes, hi_passes, n, partly_if):
    """Verdict of 'every run passes' from the runs that pass over their whole band (lo_passes) and those that pass
    somewhere in it (hi_passes): the verdict must be the same at both ends, else undecided."""
    def rule(k):
        return "reproduced" if k == n else "partly reproduced" if partly_if(k) else "not reproduced"
    lo, hi = rule(lo_passes), rule(hi_passes)
    if lo == hi:
        return lo
    return undecided(f"{hi_passes - lo_passes} of {n} runs within their seed band of the threshold")


def _monotone_passes(values, bands):
    """Per run (values: Gamma(d_c)/W(d_c) of each run, then Gamma's fall / Gamma(d_c) of each run): whether it passes
    over its whole band, whether it passes somewhere in it."""
    n = len(values) // 2
    out = []
    for k in range(n):
        a = bounded_verdict(values[k], bands[k], NONELASTIC)
        b = bounded_verdict(values[n + k], bands[n + k], MONOTONE, above=False)
        out.append((a == b == "reproduced", all(v == "reproduced" or v.startswith("undecided") for v in (a, b))))
    return out


def gamma_grows_monotonically(d):
    values = np.concatenate([d.values("gamma_dc_over_W"), d.values("gamma_drawdown_over_gamma_dc")])
    bands = np.concatenate([d.bands("gamma_dc_over_W"), d.bands("gamma_drawdown_over_gamma_dc")])

    def judge(v, b):
        passes = _monotone_passes(v, b)
        return _count_verdict(sum(p for p, _ in passes), sum(q for _, q in passes), len(passes),
                              lambda k: 2 * k >= len(passes))
    passes = _monotone_passes(values, bands)
    lo, hi = sum(p for p, _ in passes), sum(q for _, q in passes)
    decision = None if d.n == 0 else Decision(
        quantity="Gamma(d_c)/W(d_c), then Gamma's fall / Gamma(d_c), per run", values=values, bands=bands,
        judge=judge, threshold=f">= {NONELASTIC}, then <= {MONOTONE}: every run (partly half)", cases=d.ids,
        shown=_nearest(values, bands, [NONELASTIC] * d.n + [MONOTONE] * d.n))
    return d.claim(
        "gamma_grows_monotonically", "gamma", decision=decision,
        claim="Gamma grows monotonically with displacement before failure (non-elastic transfer, Fig. 22)",
        study="'At the intermediate loading stage a monotonic increase of Gamma'",
        summary_study="'a monotonic increase of Gamma' (no numbers)",
        ours="Gamma(d_c)/W(d_c) " + ", ".join(f"{r['gamma_dc_over_W']:.3f}" for r in d.runs)
             + "; largest fall below its running maximum / Gamma(d_c) "
             + ", ".join(f"{r['gamma_drawdown_over_gamma_dc']:.3f}" for r in d.runs)
             + f" (Rmax/Rmin ascending); {lo} of {d.n} runs pass over their whole band"
             + (f", {hi - lo} within their band" if hi > lo else ""),
        uncertainty=d.uncertainty(["gamma_dc_over_W", "gamma_drawdown_over_gamma_dc"], PER_RUN),
        test=f"a run passes if Gamma(d_c)/W(d_c) - band >= {NONELASTIC} and the fall on [{ELASTIC_CHECK} d_c, "
             f"d_c] + band <= {MONOTONE} Gamma(d_c); reproduced if every run passes, partly if half do; "
             "undecided if runs within their band change the verdict")


def _exponent_level(lo, hi, whole):
    """2: in EXPONENT's first range, 1: in its second, 0: outside; whole: the whole band [lo, hi], else any of it."""
    for k, (a, b) in enumerate(EXPONENT):
        if (a <= lo and hi <= b) if whole else (lo <= b and hi >= a):
            return 2 - k
    return 0


def _exponent_verdict(values, bands):
    finite = np.isfinite(values)
    if not finite.any():
        return "not testable here"
    words = {2: "reproduced", 1: "partly reproduced", 0: "not reproduced"}
    worst = min(_exponent_level(e - s, e + s, True) for e, s in zip(values[finite], bands[finite]))
    best = min(_exponent_level(e - s, e + s, False) for e, s in zip(values[finite], bands[finite]))
    return (words[worst] if worst == best else
            undecided(f"the exponents' bands reach from '{words[worst]}' to '{words[best]}'"))


def epot_grows_as_square_of_d(d):
    expo, bands = d.values("epot_exponent"), d.bands("epot_exponent")
    bounds = np.array(sorted(b for r in EXPONENT for b in r))
    finite = [i for i in range(d.n) if np.isfinite(expo[i])]
    # the decisive run: the lowest level over its whole band, then the nearest a bound in band units
    shown = min(finite, key=lambda i: (_exponent_level(expo[i] - bands[i], expo[i] + bands[i], True),
                                       np.min(np.abs(expo[i] - bounds)) / max(bands[i], 1e-300))) if finite else None
    decision = None if shown is None else Decision(
        quantity="log-log slope of Epot on d over [0.2, 0.8] d_c, per run", values=expo, bands=bands,
        judge=_exponent_verdict, threshold=f"every run inside {list(EXPONENT[0])} (partly {list(EXPONENT[1])})",
        cases=d.ids, shown=shown)
    return d.claim(
        "epot_grows_as_square_of_d", "energies", decision=decision,
        claim="The potential energy grows as the square of the displacement at small and intermediate loads (Fig. 21)",
        study="'a change in the total potential energy should be proportional to the squared sample deformation. "
              "Such a behavior is indeed visible'",
        summary_study="Epot ~ d^2 'indeed visible' (no numbers)",
        ours="log-log slope of Epot vs d on [0.2, 0.8] d_c: "
             + ", ".join(band_text(e, s, "{:.2f}") if s > 0 else f"{e:.2f}" for e, s in zip(expo, bands))
             + " (Rmax/Rmin ascending)",
        uncertainty=d.uncertainty(["epot_exponent"], PER_RUN),
        test=f"reproduced if every slope's band lies in {list(EXPONENT[0])}, partly if in {list(EXPONENT[1])}, "
             "not reproduced if one lies outside it; undecided if the bands reach across a bound")


def _crack_verdict(values, bands):
    def words(passes):
        return "reproduced" if np.all(passes) else "partly reproduced" if np.any(passes) else "not reproduced"
    lo, hi = words(values - bands >= BAND_SHARE), words(values + bands >= BAND_SHARE)
    return lo if lo == hi else undecided("runs within their seed band of the threshold")


def main_crack_on_loading_diameter(d):
    shares, bands = d.values("breaks_in_band"), d.bands("breaks_in_band")
    decision = None if d.n == 0 else Decision(
        quantity="share of broken bonds within |x| < R/4, per run", values=shares, bands=bands, judge=_crack_verdict,
        threshold=f">= {BAND_SHARE} in every run (partly in some)", cases=d.ids,
        shown=_nearest(shares, bands, [BAND_SHARE] * d.n))
    sites = "; ".join(f"{r['run_id']}: {r['nucleation_site']} (r/R {r['nucleation_r_over_R']:.2f}, "
                      f"|y|/R {r['nucleation_absy_over_R']:.2f})" for r in d.runs)
    return d.claim(
        "main_crack_on_loading_diameter", "disc", decision=decision,
        claim="A main tensile crack splits the disc along the loading diameter (Figs. 16, 17)",
        study="Fig. 17: 'the creation of a tensile crack ... in the middle of the sample'; the study discusses centre "
              "vs near-surface nucleation (Hudson et al. 1972) without a number",
        summary_study="a tensile crack in the middle (no number)",
        ours="share of broken bonds within |x| < R/4 of the loading diameter: "
             + ", ".join(band_text(b, s, "{:.2f}") if s > 0 else f"{b:.2f}" for b, s in zip(shares, bands))
             + f" (uniform scatter: {band_area_fraction():.2f}); first 1 % of breaks: " + sites,
        uncertainty=d.uncertainty(["breaks_in_band"], PER_RUN),
        test=f"reproduced if every run has share - band >= {BAND_SHARE} of its breaks in the band, partly if some "
             "run has, not reproduced if none reaches it; undecided if the bands change the verdict")


def claims(rows, figures, scatter=None):
    """The scene's Claims from analyse()'s rows (only the stable runs count), `figures` {key: file name} and the
    seed scatter (analysis.uncertainty.SeedScatter; None: nothing measured)."""
    ok = sorted([r for r in rows if r["status"] == "ok"], key=lambda r: r["rmax_over_rmin"])
    d = Discs(ok, SeedScatter() if scatter is None else scatter, figures)
    return [pmax_linear_in_inv_rmin(d), pmax_depends_strongly_on_rmin(d), dc_weak_in_rmax_over_rmin(d),
            epot_dc_linear_in_rmax_over_rmin(d), elastic_regime_first(d), gamma_grows_monotonically(d),
            epot_grows_as_square_of_d(d), main_crack_on_loading_diameter(d)]
