"""Tests behind the claims' verdicts: each one can tell the claim from a plausible alternative, and each carries
the uncertainty of the numbers it reads (the seed scatter of analysis/uncertainty.py).

Verdict words (analysis/tables.py): 'reproduced', 'partly reproduced', 'not reproduced', 'not testable here',
'not applicable (why)', and 'undecided (why)' when the data cannot tell the claim from its alternative (too few
points, too much scatter, the study's range not covered). Every test here is shown to reject data where the claim
is false by the negative controls of tests/test_claim_stats.py and tests/test_claims_*.py.
"""
from dataclasses import dataclass

import numpy as np
from scipy import stats

LEVEL = 0.95                    # every interval here is a 95 % one
SEED_SD_FACTOR = 2.0            # a number's uncertainty: this x its seed standard deviation (about 95 %)
ALTERNATIVE_EXPONENTS = (0.5, 2.0)   # 'linear' must be told from these power laws


def undecided(why):
    return f"undecided ({why})"


@dataclass
class Exponent:
    """Exponent p of y = c + a x^p (or y = a x^p) with its 95 % interval [lo, hi] from the profile of the misfit."""
    p: float
    lo: float
    hi: float
    dof: int
    chi2_reduced: float         # misfit per degree of freedom at the best p (with sigma: 1 is a fit within the scatter)

    def contains(self, value):
        return bool(self.lo <= value <= self.hi)

    def text(self):
        return f"exponent {self.p:.2f} (95 % interval {self.lo:.2f} to {self.hi:.2f}, {self.dof} dof)"


def _linear_lstsq(design, y, w):
    coef, *_ = np.linalg.lstsq(design * w[:, None], y * w, rcond=None)
    r = (design @ coef - y) * w
    return coef, float(r @ r)


def power_exponent(x, y, sigma=None, offset=True, grid=(-1.0, 4.0, 2001)):
    """Best exponent p of y = c + a x^p (offset) or y = a x^p, and its 95 % profile interval.

    Without `sigma` the misfit's scale is estimated from the residuals (F test on one parameter); with `sigma` (the
    seed scatter of each point) the interval is chi^2-based, widened by the reduced misfit when the points scatter
    more than sigma says. p = 1 is a linear law. The grid bounds the interval: an end at a grid bound means the data
    do not bound p there.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0)
    x, y = x[keep], y[keep]
    w = np.ones_like(y) if sigma is None else 1.0 / np.maximum(np.asarray(sigma, float)[keep], 1e-300)
    n_par = 3 if offset else 2
    dof = len(y) - n_par
    if dof < 1:
        return Exponent(np.nan, -np.inf, np.inf, max(dof, 0), np.nan)
    ps = np.linspace(*grid)
    misfit = np.array([_linear_lstsq(np.column_stack(([np.ones_like(x)] if offset else []) + [x ** p]), y, w)[1]
                       for p in ps])
    best = int(np.argmin(misfit))
    m0 = misfit[best]
    if sigma is None:
        limit = m0 * (1.0 + stats.f.ppf(LEVEL, 1, dof) / dof)
    else:
        scale = max(1.0, m0 / dof)
        limit = m0 + scale * stats.chi2.ppf(LEVEL, 1)
    inside = np.nonzero(misfit <= limit)[0]
    return Exponent(float(ps[best]), float(ps[inside.min()]), float(ps[inside.max()]), dof, m0 / dof)


def linearity_verdict(exponent, alternatives=ALTERNATIVE_EXPONENTS):
    """'linear' (p = 1) against the power laws `alternatives`: reproduced only if 1 is inside the interval and every
    alternative outside; not reproduced if 1 is outside; undecided if the interval holds 1 and an alternative."""
    if not np.isfinite(exponent.p):
        return undecided(f"{exponent.dof + 3} points cannot fix an exponent with an offset")
    if not exponent.contains(1.0):
        return "not reproduced"
    inside = [a for a in alternatives if exponent.contains(a)]
    if inside:
        return undecided("the interval also holds exponent " + " and ".join(f"{a:g}" for a in inside))
    return "reproduced"


@dataclass
class Slope:
    slope: float
    lo: float
    hi: float
    intercept: float
    r2: float
    dof: int

    def text(self, unit=""):
        return f"slope {self.slope:.4g}{unit} (95 % interval {self.lo:.4g} to {self.hi:.4g})"


def linear_fit(x, y, sigma=None):
    """Straight line y = intercept + slope x, the slope's 95 % interval (t with n - 2 dof, or sigma-based, widened by
    the reduced misfit when the points scatter more than sigma), and R^2."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    n = len(y)
    if n < 2 or np.ptp(x) == 0:
        return Slope(np.nan, -np.inf, np.inf, np.nan, np.nan, max(n - 2, 0))
    w = np.ones(n) if sigma is None else 1.0 / np.maximum(np.asarray(sigma, float)[keep], 1e-300)
    design = np.column_stack([np.ones(n), x])
    coef, misfit = _linear_lstsq(design, y, w)
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((design @ coef - y) ** 2)) / ss if ss > 0 else np.nan
    dof = n - 2
    cov = np.linalg.inv((design * w[:, None] ** 2).T @ design)
    if sigma is None:
        if dof < 1:
            return Slope(coef[1], -np.inf, np.inf, coef[0], r2, dof)
        half = stats.t.ppf(0.5 + LEVEL / 2, dof) * np.sqrt(cov[1, 1] * misfit / dof)
    else:
        scale = max(1.0, misfit / dof) if dof >= 1 else 1.0
        half = stats.norm.ppf(0.5 + LEVEL / 2) * np.sqrt(cov[1, 1] * scale)
    return Slope(float(coef[1]), float(coef[1] - half), float(coef[1] + half), float(coef[0]), r2, dof)


def sign_verdict(slope, want=+1):
    """A trend claim ('grows', 'falls'): reproduced if the slope's interval excludes 0 on the claimed side, not
    reproduced if it excludes 0 on the other, undecided if it holds 0."""
    if not np.isfinite(slope.slope):
        return "not testable here"
    near, far = sorted((want * slope.lo, want * slope.hi))
    if near > 0:
        return "reproduced"
    if far < 0:
        return "not reproduced"
    return undecided("the slope's 95 % interval holds 0")


def within_verdict(ours, study, tolerance, uncertainty=0.0, partly=None):
    """'Our value is the study's': reproduced if |ours - study| <= tolerance |study| + uncertainty, partly (if given
    a wider relative tolerance) within partly |study| + uncertainty, else not reproduced. `uncertainty` is absolute,
    in the value's unit (SEED_SD_FACTOR x the seed sd, plus a resolution error where one exists)."""
    if not (np.isfinite(ours) and np.isfinite(study)):
        return "not testable here"
    uncertainty = uncertainty if np.isfinite(uncertainty) else 0.0
    gap = abs(ours - study)
    if gap <= tolerance * abs(study) + uncertainty:
        return "reproduced"
    if partly is not None and gap <= partly * abs(study) + uncertainty:
        return "partly reproduced"
    return "not reproduced"


def band_text(value, uncertainty, fmt="{:.3g}"):
    if not np.isfinite(uncertainty):
        return fmt.format(value) + " (no seed scatter)"
    return (fmt + " +- " + fmt).format(value, uncertainty)


def permutation_pvalue(statistic, values, labels, n=4999, seed=0):
    """One-sided p-value of statistic(values, labels) against the same statistic on shuffled labels (a grouping
    claim: the grouping must explain more than a random one does)."""
    rng = np.random.default_rng(seed)
    values, labels = np.asarray(values), np.asarray(labels)
    observed = statistic(values, labels)
    hits = sum(statistic(values, rng.permutation(labels)) >= observed for _ in range(n))
    return (hits + 1) / (n + 1)


@dataclass
class Curvature:
    """Quadratic term of y = a + b u + c u^2 on u = x mapped onto [-1, 1], with its 95 % interval, all divided by
    the straight line's |b| (a relative curvature: 0 for a line), beside the c / |b| that each power law
    y = a + b x^p of `alternatives` fitted to the same points has."""
    c: float
    lo: float
    hi: float
    alternatives: dict
    dof: int
    n: int

    def contains(self, value):
        return bool(self.lo <= value <= self.hi)

    def text(self):
        alt = ", ".join(f"x^{p:g}: {v:+.3f}" for p, v in self.alternatives.items())
        return (f"curvature c/|b| {self.c:+.3f} (95 % interval {self.lo:+.3f} to {self.hi:+.3f}, {self.n} points, "
                f"{self.dof} dof); the alternatives fitted to the same points: {alt}")


def curvature(x, y, sigma=None, alternatives=ALTERNATIVE_EXPONENTS):
    """Curvature test of 'y is linear in x': fit y = a + b u + c u^2 (u = x normalized onto [-1, 1]).

    The interval of c is t-based (n - 3 dof) without `sigma`; with `sigma` (each point's seed sd) it is
    normal-based, widened by the reduced misfit when the points scatter more than sigma says. The power laws
    y = a + b x^p (p in `alternatives`, x > 0) are fitted to the same points (same weights) and their own c is
    computed from their fitted values: the curvature the test must be able to tell from 0. All c are returned
    divided by |b| of the straight line fitted to the points. Fewer than 4 points: c is NaN."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = np.isfinite(x) & np.isfinite(y)
    if sigma is not None:
        sigma = np.asarray(sigma, float)
        keep &= np.isfinite(sigma) & (sigma > 0)
    x, y = x[keep], y[keep]
    n = len(y)
    dof = n - 3
    nan = Curvature(np.nan, -np.inf, np.inf, {p: np.nan for p in alternatives}, max(dof, 0), n)
    if dof < 1 or np.ptp(x) == 0:
        return nan
    w = np.ones(n) if sigma is None else 1.0 / sigma[keep]
    u = 2.0 * (x - x.min()) / np.ptp(x) - 1.0
    quad = np.column_stack([np.ones(n), u, u * u])
    coef, misfit = _linear_lstsq(quad, y, w)
    (_, b_line), _ = _linear_lstsq(quad[:, :2], y, w)
    scale = abs(b_line) if b_line != 0 else 1.0
    cov = np.linalg.inv((quad * w[:, None] ** 2).T @ quad)
    if sigma is None:
        half = stats.t.ppf(0.5 + LEVEL / 2, dof) * np.sqrt(cov[2, 2] * misfit / dof)
    else:
        half = stats.norm.ppf(0.5 + LEVEL / 2) * np.sqrt(cov[2, 2] * max(1.0, misfit / dof))
    alt = {}
    for p in alternatives:
        if np.any(x <= 0):
            alt[p] = np.nan
            continue
        design = np.column_stack([np.ones(n), x ** p])
        beta, _ = _linear_lstsq(design, y, w)
        fitted, _ = _linear_lstsq(quad, design @ beta, w)
        alt[p] = float(fitted[2] / scale)
    c = coef[2]
    return Curvature(float(c / scale), float((c - half) / scale), float((c + half) / scale), alt, dof, n)


def curvature_verdict(curv):
    """'linear': not reproduced if the curvature's interval excludes 0; reproduced only if it holds 0 and excludes
    the curvature of every alternative power law fitted to the same points (the test has the power to tell them
    apart); else undecided. Fewer than 4 points: not testable here."""
    if not np.isfinite(curv.c):
        return "not testable here"
    if not curv.contains(0.0):
        return "not reproduced"
    inside = [p for p, v in curv.alternatives.items() if np.isfinite(v) and curv.contains(v)]
    if inside:
        return undecided("the curvature's 95 % interval also holds that of y = a + b x^"
                         + " and of x^".join(f"{p:g}" for p in inside))
    return "reproduced"


def bounded_verdict(value, band, good, partly=None, above=True):
    """A claim read as a threshold on one number with an uncertainty band (SEED_SD_FACTOR x its sd; NaN or 0:
    decided on the value alone). With `above`, the claim holds for value >= good: 'reproduced' if value - band
    >= good; 'partly reproduced' if the band lies in [partly, good); 'not reproduced' if value + band < partly
    (or < good without `partly`); 'undecided' when the band straddles a threshold. `above=False` mirrors it
    (value <= good)."""
    if not np.isfinite(value):
        return "not testable here"
    band = abs(band) if np.isfinite(band) else 0.0
    s = 1.0 if above else -1.0
    lo, hi = s * value - band, s * value + band
    g = s * good
    p = None if partly is None else s * partly
    if lo >= g:
        return "reproduced"
    floor = g if p is None else p
    if hi < floor:
        return "not reproduced"
    if p is not None and lo >= p and hi < g:
        return "partly reproduced"
    straddled = good if (lo < g <= hi) else partly
    return undecided(f"{value:.3g} +- {band:.2g} straddles the threshold {straddled:g}")


def within_group_slope(x, y, groups, sigma=None):
    """Slope of y on x within groups (each group's own mean removed: a trend 'other parameters fixed' pooled over
    the groups) with its 95 % interval: t with n - groups - 1 dof from the residuals, or with `sigma` normal-based,
    widened by the reduced misfit. Groups of one point carry no information and are dropped. R^2 is that of the
    demeaned values."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    groups = np.asarray(groups)
    sig = np.ones_like(y) if sigma is None else np.asarray(sigma, float)
    keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(sig)
    x, y, groups, sig = x[keep], y[keep], groups[keep], sig[keep]
    labels, inverse, counts = np.unique(groups, return_inverse=True, return_counts=True)
    use = counts[inverse] >= 2
    x, y, inverse, sig = x[use], y[use], inverse[use], sig[use]
    k = len(np.unique(inverse))
    n = len(y)
    dof = n - k - 1
    if n < 2 or k == 0:
        return Slope(np.nan, -np.inf, np.inf, np.nan, np.nan, max(dof, 0))
    w = 1.0 / sig ** 2
    dx, dy = x.copy(), y.copy()
    for g in np.unique(inverse):
        m = inverse == g
        dx[m] -= np.average(x[m], weights=w[m])
        dy[m] -= np.average(y[m], weights=w[m])
    sxx = float(np.sum(w * dx * dx))
    if sxx == 0:
        return Slope(np.nan, -np.inf, np.inf, np.nan, np.nan, max(dof, 0))
    slope = float(np.sum(w * dx * dy) / sxx)
    resid = dy - slope * dx
    misfit = float(np.sum(w * resid * resid))
    ss = float(np.sum(dy * dy))
    r2 = 1.0 - float(np.sum(resid * resid)) / ss if ss > 0 else np.nan
    if sigma is None:
        if dof < 1:
            return Slope(slope, -np.inf, np.inf, 0.0, r2, max(dof, 0))
        half = stats.t.ppf(0.5 + LEVEL / 2, dof) * np.sqrt(misfit / dof / sxx)
    else:
        scale = max(1.0, misfit / dof) if dof >= 1 else 1.0
        half = stats.norm.ppf(0.5 + LEVEL / 2) * np.sqrt(scale / sxx)
    return Slope(slope, slope - half, slope + half, 0.0, r2, dof)


def equivalence_verdict(estimate, lo, hi, target, tolerance):
    """'The value is `target`' read as an equivalence test: reproduced if the whole 95 % interval [lo, hi] lies
    within target +- tolerance, not reproduced if it lies wholly outside, undecided if it reaches across a bound
    (the data cannot tell)."""
    if not np.isfinite(estimate):
        return "not testable here"
    a, b = target - tolerance, target + tolerance
    if a <= lo and hi <= b:
        return "reproduced"
    if hi < a or lo > b:
        return "not reproduced"
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return undecided("too few points for an interval")
    return undecided(f"the 95 % interval {lo:.3g} to {hi:.3g} reaches beyond {target:g} +- {tolerance:g}")
