"""What would decide an undecided claim (analysis/claims/power.py): a claim whose value sits on its threshold is
reported not decidable, whatever the design; one with a clear effect gets a design that, drawn many times from its
scatter by a simulation of its own (real seeds averaged, real fits of evenly spread points), decides it in at least
90 % of draws. Pure Python; every random draw seeded."""
import math

import numpy as np
import pytest
from scipy import stats

from analysis.claim_stats import SEED_SD_FACTOR, Slope, bounded_verdict, linear_fit, sign_verdict
from analysis.claims import power
from analysis.claims.record import Claim, Decision, is_undecided

pytestmark = []  # needs neither an engine nor Snakemake


def bounded(value, sd, threshold=0.25):
    """A claim 'value >= threshold' judged on one run with the band SEED_SD_FACTOR x its seed sd."""
    return Decision("a share", [value], [SEED_SD_FACTOR * sd], f">= {threshold}",
                    lambda v, b: bounded_verdict(v[0], b[0], threshold), basis="seeds", cases=["case_a"])


def slope_decision(x, y):
    fit = linear_fit(x, y)
    half = (fit.hi - fit.lo) / 2
    judge = lambda v, b: sign_verdict(Slope(v[0], v[0] - b[0], v[0] + b[0], fit.intercept, fit.r2, fit.dof))  # noqa: E731
    return fit, Decision("slope", [fit.slope], [half], "0 outside the interval", judge, basis="points",
                         points=len(x), dof=fit.dof, x=x, degree=1, cases=[f"p{i}" for i in range(len(x))])


def test_a_value_on_its_threshold_is_not_decidable():
    d = bounded(0.25, 0.04)
    assert is_undecided(d.verdict())
    out = power.design(d)
    assert not out["decidable"] and out["power"] < 0.2 and "sits on its threshold" in out["why"]
    assert out["design"] is None


def test_a_clear_effect_gets_a_design_its_own_simulation_confirms():
    value, sd = 0.30, 0.04                      # 1.25 sd above the threshold: undecided on one run (band 2 sd)
    d = bounded(value, sd)
    assert is_undecided(d.verdict())
    out = power.design(d)
    assert out["decidable"] and out["design"] > 2
    m = out["design"]
    rng = np.random.default_rng(7)
    seeds = rng.normal(value, sd, (4000, m))
    mean, s = seeds.mean(axis=1), seeds.std(axis=1, ddof=1)
    band = stats.t.ppf(0.975, m - 1) * s / math.sqrt(m)
    decided = np.mean([not is_undecided(bounded_verdict(a, b, 0.25)) for a, b in zip(mean, band)])
    assert decided >= 0.9, (m, decided)
    smaller = [n for n in power.DESIGN_GRID if n < m]
    if smaller:  # and the design is no larger than it needs to be: the grid's next smaller one falls short
        assert power.power(d, smaller[-1]) < 0.95


def test_a_trend_gets_a_number_of_points_that_real_fits_confirm():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    rng = np.random.default_rng(3)
    y = 0.1 * x + 0.04 * rng.standard_normal(4)
    fit, d = slope_decision(x, y)
    assert is_undecided(d.verdict()), fit
    out = power.design(d)
    assert out["decidable"], out
    n = out["design"]
    residual_sd = (fit.hi - fit.lo) / 2 / stats.t.ppf(0.975, fit.dof) * math.sqrt(np.sum((x - x.mean()) ** 2))
    xs = np.linspace(x.min(), x.max(), n)
    sim = np.random.default_rng(11)
    decided = np.mean([not is_undecided(sign_verdict(linear_fit(xs, fit.intercept + fit.slope * xs
                                                                + residual_sd * sim.standard_normal(n))))
                       for _ in range(3000)])
    assert decided >= 0.9, (n, decided)


def test_a_trend_of_zero_slope_is_not_decidable_by_points():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    _, d = slope_decision(x, 0.1 * x + 0.04 * np.random.default_rng(3).standard_normal(4))
    flat = Decision(d.quantity, [0.0], d.bands, d.threshold, d.judge, basis="points", points=4, dof=2, x=x)
    assert is_undecided(flat.verdict())
    out = power.design(flat)
    assert not out["decidable"] and out["power"] < 0.2


def test_a_verdict_that_reads_no_band_is_not_decidable_by_samples():
    d = Decision("outcomes", [3.0], [0.0], "all", lambda v, b: "undecided (a tie)", basis="none")
    out = power.design(d)
    assert not out["decidable"] and "reads no band" in out["why"]


def test_the_resolution_floor_is_not_averaged_away():
    d = Decision("a share", [0.30], [0.12], ">= 0.25", lambda v, b: bounded_verdict(v[0], b[0], 0.25),
                 basis="seeds", floors=[0.06])
    out = power.design(d)
    assert not out["decidable"] and "resolution error" in out["why"]


def test_design_rows_are_reproducible_and_list_only_undecided_claims():
    claims = [Claim("s", "clear", "c", "st", "o", bounded(0.30, 0.04).verdict(), "t", decision=bounded(0.30, 0.04)),
              Claim("s", "held", "c", "st", "o", "reproduced", "t", decision=bounded(0.50, 0.04))]
    a, b = power.design_rows(claims), power.design_rows(claims)
    assert list(a.id) == ["clear"] and a.equals(b)


def test_price_counts_the_seeds_already_measured():
    import pandas as pd

    designs = pd.DataFrame([{"scene": "s", "id": "x", "claim": "c", "decided_by": "q", "threshold": ">= 1",
                             "value": 1.1, "band": 0.2, "basis": "seeds", "today": 1, "design": 8, "power": 0.93,
                             "expected_verdict": "reproduced", "decidable": True, "cases": "a b", "note": "8 seeds"}])
    scatter = pd.DataFrame({"case": ["a", "a"], "n": [3, 3]})
    table = power.price(designs, scatter, {"a": 0.5, "b": 1.0}, {"a": 5.0})
    row = table.iloc[0]
    assert row.extra_runs == 5 + 7
    assert row.core_h_default == pytest.approx(5 * 0.5 + 7 * 1.0)
    assert math.isnan(row.core_h_study) and "no cost model" not in row.note


def test_draws_of_a_seed_weighted_fit_have_one_band_per_value():
    d = Decision("slopes", [0.1, 0.2], [0.15, 0.1], "0 outside", lambda v, b: "undecided (x)", basis="points",
                 points=4, dof=2, t_based=False)
    values, bands = power.draw(d, 8, 5, np.random.default_rng(0))
    assert values.shape == bands.shape == (5, 2)
    np.testing.assert_allclose(bands[0], power.expected_bands(d, 8))
