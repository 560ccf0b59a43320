"""The shared tests behind the claims' verdicts (analysis/claim_stats.py): each tells its claim from the
plausible alternative (negative controls) and passes data where the claim holds (positive controls). Pure
Python, no YADE. Every random control states its seed."""
import numpy as np
import pytest

from analysis import claim_stats as cs

pytestmark = []  # needs neither an engine nor Snakemake

# The Brazilian abscissae: 1/Rmin for the study's Rmax/Rmin 2-7.41 at Rmax 0.5 mm (the default discs).
G = np.array([2.0, 2.5, 10 / 3, 5.0, 7.41])
X = G / 5e-4
SEEDS = range(200)


def _law(p, rel, seed):
    y = 1000.0 * (X / X[0]) ** p
    rng = np.random.default_rng(seed)
    return y * (1 + rel * rng.standard_normal(len(y))), rel * y


def _rate(p, rel, word, sigma=True):
    hits = 0
    for seed in SEEDS:
        y, sd = _law(p, rel, seed)
        hits += cs.curvature_verdict(cs.curvature(X, y, sd if sigma else None)).startswith(word)
    return hits / len(SEEDS)


def test_r2_alone_cannot_tell_linear_from_the_power_laws():
    """Why the curvature test: on these abscissae R^2 > 0.95 for y = x^0.5 and y = x^2 as for a line."""
    for p in (0.5, 2.0):
        y, _ = _law(p, 0.0, 0)
        assert cs.linear_fit(X, y).r2 > 0.95


def test_curvature_passes_a_line_with_small_scatter():
    y, sd = _law(1.0, 0.01, 1)   # seed 1, 1 % scatter
    assert cs.curvature_verdict(cs.curvature(X, y, sd)) == "reproduced"
    assert _rate(1.0, 0.01, "reproduced") >= 0.9           # seeds 0-199
    assert _rate(1.0, 0.01, "reproduced", sigma=False) >= 0.5   # residual-based: 2 dof, wide t


@pytest.mark.parametrize("p", [0.5, 2.0])
@pytest.mark.parametrize("rel", [0.01, 0.03, 0.10, 0.20])
def test_curvature_rejects_the_power_laws(p, rel):
    """Negative controls: y ~ x^0.5 and x^2 with 1-20 % scatter are (almost) never called linear."""
    assert _rate(p, rel, "reproduced") <= 0.03


@pytest.mark.parametrize("p", [0.5, 2.0])
def test_curvature_detects_the_power_laws_with_small_scatter(p):
    assert _rate(p, 0.01, "not reproduced") >= 0.9


def test_curvature_cannot_decide_with_large_scatter_or_a_constant():
    y, sd = _law(1.0, 0.2, 3)    # seed 3: the seed scatter ESyS shows at g200 (about 20 %)
    assert cs.curvature_verdict(cs.curvature(X, y, sd)).startswith("undecided")
    flat = np.full(5, 1000.0) * (1 + 0.01 * np.random.default_rng(4).standard_normal(5))   # seed 4
    assert cs.curvature_verdict(cs.curvature(X, flat)) != "reproduced"


def test_curvature_needs_four_points():
    c = cs.curvature(X[:3], X[:3])
    assert not np.isfinite(c.c) and cs.curvature_verdict(c) == "not testable here"


def test_curvature_alternatives_have_the_expected_sign():
    y, _ = _law(1.0, 0.0, 0)
    c = cs.curvature(X, y)
    assert c.contains(0.0) and c.alternatives[0.5] < 0 < c.alternatives[2.0]


@pytest.mark.parametrize("value, band, kw, word", [
    (2.0, 0.1, dict(good=1.5, partly=1.1), "reproduced"),
    (1.3, 0.1, dict(good=1.5, partly=1.1), "partly reproduced"),
    (1.0, 0.05, dict(good=1.5, partly=1.1), "not reproduced"),
    (1.6, 0.2, dict(good=1.5, partly=1.1), "undecided"),
    (0.10, 0.0, dict(good=0.25, above=False), "reproduced"),
    (0.38, 0.0, dict(good=0.25, above=False), "not reproduced"),
    (0.38, 0.3, dict(good=0.25, above=False), "undecided"),
    (0.38, float("nan"), dict(good=0.25, above=False), "not reproduced"),   # no scatter: the value decides
])
def test_bounded_verdict(value, band, kw, word):
    assert cs.bounded_verdict(value, band, **kw).startswith(word)


def test_within_group_slope_recovers_a_pooled_trend():
    rng = np.random.default_rng(5)  # seed 5
    groups = np.repeat(np.arange(6), 3)
    x = np.tile([0.2, 0.3, 0.4], 6)
    y = 10.0 * groups - 0.3 * x + 0.005 * rng.standard_normal(len(x))
    s = cs.within_group_slope(x, y, groups)
    assert s.lo < -0.3 < s.hi and cs.sign_verdict(s, want=-1) == "reproduced"
    assert s.dof == len(x) - 6 - 1


def test_within_group_slope_shuffled_labels_rarely_show_a_trend():
    """Negative controls (seeds 0-199): x shuffled within the groups (2.5 % of the shuffles are called
    'reproduced' when written) and y without any trend."""
    groups = np.repeat(np.arange(6), 3)
    x0 = np.tile([0.2, 0.3, 0.4], 6)
    hits = 0
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        y = 10.0 * groups - 0.3 * x0 + 0.01 * rng.standard_normal(len(x0))
        x = np.concatenate([rng.permutation(x0[groups == g]) for g in range(6)])
        hits += cs.sign_verdict(cs.within_group_slope(x, y, groups), want=-1) == "reproduced"
    assert hits / len(SEEDS) <= 0.06
    hits_null = 0
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        y = 10.0 * groups + 0.01 * rng.standard_normal(len(x0))   # no trend at all
        hits_null += cs.sign_verdict(cs.within_group_slope(x0, y, groups), want=-1) == "reproduced"
    assert hits_null / len(SEEDS) <= 0.06


def test_within_group_slope_drops_single_point_groups():
    s = cs.within_group_slope([0.1, 0.2, 0.3], [1.0, 0.9, 5.0], [0, 0, 1])
    assert s.dof == 0 and not np.isfinite(s.hi)


@pytest.mark.parametrize("estimate, lo, hi, word", [
    (0.998, 0.994, 1.002, "reproduced"),
    (0.935, 0.852, 1.018, "undecided"),      # the study's own Tables 2/4
    (0.80, 0.78, 0.82, "not reproduced"),
    (1.0, -np.inf, np.inf, "undecided"),
])
def test_equivalence_verdict(estimate, lo, hi, word):
    assert cs.equivalence_verdict(estimate, lo, hi, 1.0, 0.05).startswith(word)
