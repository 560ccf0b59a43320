"""The sample-size study without YADE or ESyS: the extrapolation of macro E / micro E in
1/(radius / Rmax) and its verdict (analysis/sample_size.py), and the plan of runs and packings (plan/sample_size.py).
"""
import copy

import numpy as np
import pytest

from analysis.sample_size import extrapolate, verdict
from plan import packings, sample_size, uniaxial_compression
from plan.checks import ConfigError, require
from plan.config import load

pytestmark = []  # needs neither an engine nor Snakemake

SIZES = np.array([3.3333333, 5.0, 6.6666667, 8.0])
X0 = 16.6666667


@pytest.fixture(scope="module")
def default():
    return load()


# --- the extrapolation -------------------------------------------------------------------------------------------

def test_exact_line_in_one_over_x_is_extrapolated_exactly():
    a, b = 5.0, -9.0
    value, half, fa, fb, dof = extrapolate(SIZES, a + b / SIZES, X0)
    assert value == pytest.approx(a + b / X0) and fa == pytest.approx(a) and fb == pytest.approx(b)
    assert dof == 2 and half == pytest.approx(0.0, abs=1e-9)


def test_positive_control_noisy_synthetic_ratio_extrapolates_to_its_limit_within_the_interval():
    """a + b/x with noise: the 95 % interval of the limit (x = inf) holds a in about 95 % of the realizations, and
    that of the value at 16.7 holds a + b/16.7 as often."""
    rng = np.random.default_rng(3)
    a, b, sd = 4.8, -8.0, 0.05
    hits_limit = hits_x0 = 0
    trials = 2000
    for _ in range(trials):
        y = a + b / SIZES + rng.normal(0, sd, len(SIZES))
        limit, half_limit, *_ = extrapolate(SIZES, y, np.inf)
        value, half, *_ = extrapolate(SIZES, y, X0)
        hits_limit += abs(limit - a) <= half_limit
        hits_x0 += abs(value - (a + b / X0)) <= half
    assert 0.93 <= hits_limit / trials <= 0.97
    assert 0.93 <= hits_x0 / trials <= 0.97
    # one realization: the verdict says 'reproduced' for the synthetic truth
    y = a + b / SIZES + rng.normal(0, sd, len(SIZES))
    value, half, *_ = extrapolate(SIZES, y, X0)
    assert verdict(value, half, a + b / X0, 0.0) == "reproduced"


def test_negative_control_a_study_value_outside_the_band_is_not_reproduced():
    y = 2.0 - 1.0 / SIZES + np.array([0.01, -0.01, 0.005, -0.005])
    value, half, *_ = extrapolate(SIZES, y, X0)
    assert half < 0.2
    assert verdict(value, half, 4.85, 0.15) == "not reproduced"      # 4.85 against ~1.94
    # just outside value +- (15 % + half) is refused, just inside accepted
    edge = value + 0.15 * value + half
    assert verdict(value, half, edge + 1e-6, 0.15) == "not reproduced"
    assert verdict(value, half, edge - 1e-6, 0.15) == "reproduced"


def test_two_sizes_give_no_interval_and_no_verdict():
    value, half, *_ = extrapolate(SIZES[:2], [2.0, 2.1], X0)
    assert np.isfinite(value) and np.isinf(half)
    assert verdict(value, half, value, 0.15).startswith("undecided")
    assert verdict(np.nan, np.inf, 4.85, 0.15) == "not testable here"


# --- the plan --------------------------------------------------------------------------------------------------

def test_plan_sizes_packings_and_runs(default):
    s = default["sample_size"]
    specs = sample_size.packing_specs(default)
    rmin, rmax = s["radius_range"]
    assert rmax / rmin == pytest.approx(10.0)
    dims = sorted({tuple(spec["dims"]) for spec in specs if spec["gengeo"]["insert_fails"] == 1000})
    assert dims == sorted((round(x * rmax, 6), round(4 * x * rmax, 6)) for x in s["sizes"])
    # the smallest is uniaxial_ratio10's own packing (reused, not packed again)
    assert sample_size.packing_file(default, packings.packing_id(default, specs[0])) == \
        packings.packing_file(default, "uniaxial_ratio10")
    # every packing is one the packing rule can make
    assert set(sample_size.specs_by_id(default)) <= set(packings.specs(default))
    runs = sample_size.runs(default)
    per_engine = {e: [pid for en, pid in runs if en == e] for e in ("yade", "esys")}
    n_count = len((s.get("count_test") or {}).get("insert_fails", []))
    assert len(per_engine["yade"]) == len(s["sizes"]) + n_count
    assert len(per_engine["esys"]) == len(s["sizes"])
    assert len(sample_size.records(default)) == len(runs) == len(sample_size.benchmarks(default))
    for engine in ("yade", "esys"):  # a record and its benchmark name the same run
        for rec, bench in zip(sample_size.records(default, engine), sample_size.benchmarks(default, engine)):
            assert rec.replace("/runs/", "/benchmarks/")[:-3] == bench[:-4]


def test_run_params_are_the_compression_sets_with_the_overrides(default):
    s = default["sample_size"]
    pid = sample_size.runs(default)[0][1]
    base = uniaxial_compression.run_params(default, s["set_id"])
    yade = sample_size.run_params(default, "yade", pid, s["set_id"])
    esys = sample_size.run_params(default, "esys", pid, s["set_id"])
    for key, value in base.items():
        assert yade[key] == s.get("overrides", {}).get(key, value), key
    assert yade["strain_cap"] <= 2e-3  # elastic only
    assert yade["radius_over_rmax"] == pytest.approx(min(s["sizes"]), rel=1e-6)
    assert {"esys_workers", "esys_viscosity", "esys_static_mu"} <= set(esys) - set(yade)


def test_outputs_and_default_target_untouched(default):
    outs = sample_size.outputs(default)
    assert "results/tables/uniaxial_sample_size.csv" in outs and "results/figures/uniaxial_sample_size.png" in outs
    assert "results/tables/gengeo_count_density.csv" in outs
    empty = copy.deepcopy(default)
    empty.pop("sample_size")
    assert sample_size.outputs(empty) == [] and sample_size.packing_specs(empty) == []


def test_bad_set_and_overrides_refused(default):
    config = copy.deepcopy(default)
    config["sample_size"]["set_id"] = "no_such_set"
    config["sample_size"]["overrides"] = {"strain_kap": 1e-3}
    with pytest.raises(ConfigError) as e:
        require("sample_size", config)
    assert "sample_size.set_id" in str(e.value) and "sample_size.overrides" in str(e.value)
    require("sample_size", default)
