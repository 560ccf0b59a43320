"""Error against run time: the ladder's bookkeeping (synthetic rows) and a real tiny compression ladder."""
import numpy as np
import pandas as pd
import pytest

from plan.checks import ConfigError, validate_config
from analysis.error_vs_runtime import add_errors
from analysis.records import read_record
from conftest import ROOT, default_config, snakemake

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

LADDER = {"s": {"reference": "r0.5_dt0.25_v0.5", "base": "r1_dt0.5_v1", "tolerance": 0.05}}


def synthetic(rows):
    frame = pd.DataFrame(rows, columns=["rung", "value", "wall_s", "status"])
    frame["scene"], frame["output"], frame["analytic"] = "s", "x", np.nan
    frame["particles"], frame["dt_fraction"], frame["rate_factor"] = 100, 0.5, 1.0
    return frame


def test_errors_are_relative_to_the_finest_rung_and_the_cheapest_rung_is_within_tolerance():
    frame, cheapest = add_errors(synthetic([
        ("r0.5_dt0.25_v0.5", 100.0, 400.0, "ok"),   # reference
        ("r1_dt0.5_v1", 104.0, 20.0, "ok"),          # default: 4 % off
        ("r2_dt0.5_v1", 120.0, 5.0, "ok"),           # cheap but 20 % off
        ("r1_dt0.9_v1", 97.0, 12.0, "ok"),           # 3 % off and cheaper than the default
        ("r1_dt0.5_v2", 100.0, 1.0, "unstable"),     # never a data point, however cheap
        ("r1_dt0.5_v1_s2", 101.0, 3.0, "ok"),        # another packing: scatter, not a resolution choice
    ]), LADDER)
    errors = dict(zip(frame.rung, frame.relative_error))
    assert errors["r0.5_dt0.25_v0.5"] == 0.0
    assert errors["r1_dt0.5_v1"] == pytest.approx(0.04)
    assert errors["r2_dt0.5_v1"] == pytest.approx(0.20)
    assert np.isnan(errors["r1_dt0.5_v2"])
    row = cheapest.iloc[0]
    assert row.cheapest_rung == "r1_dt0.9_v1"
    assert row.default_within_tolerance and row.default_relative_error == pytest.approx(0.04)
    assert row.seed_scatter == pytest.approx(3.0 / 104.0)
    assert row.reading == "default within tolerance"
    assert frame.loc[frame.cheapest_within_tolerance, "rung"].tolist() == ["r1_dt0.9_v1"]


def test_no_rung_within_tolerance_is_said_so():
    rows = [("r0.5_dt0.25_v0.5", 100.0, 400.0, "ok"), ("r1_dt0.5_v1", 150.0, 20.0, "ok")]
    _, cheapest = add_errors(synthetic(rows + [("r1_dt0.5_v1_s2", 100.0, 20.0, "ok")]), LADDER)
    assert cheapest.iloc[0].cheapest_rung == "none within tolerance"
    assert not cheapest.iloc[0].default_within_tolerance
    assert cheapest.iloc[0].reading.startswith("default outside tolerance and outside the scatter")
    _, cheapest = add_errors(synthetic(rows + [("r1_dt0.5_v1_s2", 60.0, 20.0, "ok")]), LADDER)
    assert cheapest.iloc[0].seed_scatter == pytest.approx(0.6)
    assert cheapest.iloc[0].reading.startswith("default outside tolerance but within the scatter")


def test_ladder_axis_without_the_default_value_is_refused():
    config = default_config()
    config["ladder"]["uniaxial_compression"]["dt_fractions"] = [0.25, 0.9]
    with pytest.raises(ConfigError, match=r"ladder.uniaxial_compression.dt_fractions.*must contain .* 0.5"):
        validate_config(config)
    config["ladder"]["uniaxial_compression"]["dt_fractions"] = [0.5, 1.5]
    with pytest.raises(ConfigError, match=r"ladder.uniaxial_compression.dt_fractions.1'.*1.5.*\(0, 1\]"):
        validate_config(config)


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_ladder_runs_every_rung_and_tabulates_error_and_cost(tmp_path):
    """The smoke config's compression ladder (5 rungs of a ~200-particle cylinder), run by Snakemake.

    In a results dir of its own: the smoke study's dir must keep only what `snakemake tables` rebuilds.
    """
    smoke_results = tmp_path / "results"
    snakemake("ladder", "--profile", "profiles/default", "--cores", "2", "--configfile", "config/smoke.yaml",
              "--config", f"results_dir={smoke_results}")
    table = pd.read_csv(smoke_results / "tables" / "error_vs_runtime.csv")
    cheapest = pd.read_csv(smoke_results / "tables" / "error_vs_runtime_cheapest.csv")
    assert (smoke_results / "figures" / "error_vs_runtime_uniaxial_compression.png").stat().st_size > 0
    young = table[table.output == "macro_young_Pa"].set_index("rung")
    assert set(young.index) == {"r1.25_dt0.5_v1", "r1_dt0.5_v1", "r0.9_dt0.5_v1", "r1_dt0.9_v1", "r1_dt0.5_v2"}
    assert (young.status == "ok").all()
    assert young.loc["r0.9_dt0.5_v1", "role"] == "reference (finest)"
    assert young.loc["r0.9_dt0.5_v1", "relative_error"] == 0.0
    # finer radii give more particles; the dt fraction scales the time step of the same packing exactly
    assert young.loc["r1.25_dt0.5_v1", "particles"] < young.loc["r1_dt0.5_v1", "particles"] < \
        young.loc["r0.9_dt0.5_v1", "particles"]
    # (from the records: the table prints dt to 4 significant digits)
    dt = {rung: read_record(str(smoke_results / "runs" / "ladder" / "uniaxial_compression" / f"{rung}.h5")).attrs["dt"]
          for rung in ("r1_dt0.9_v1", "r1_dt0.5_v1")}
    assert dt["r1_dt0.9_v1"] / dt["r1_dt0.5_v1"] == pytest.approx(0.9 / 0.5, rel=1e-6)
    assert young.loc["r1_dt0.9_v1", "dt_s"] == pytest.approx(dt["r1_dt0.9_v1"], rel=1e-3)
    assert young.loc["r1_dt0.5_v2", "loading_rate"] / young.loc["r1_dt0.5_v1", "loading_rate"] == pytest.approx(2.0)
    # cost comes from Snakemake's benchmark files; the error of every rung is a number
    assert (young.wall_s > 0).all() and (young.max_rss_mb > 0).all()
    assert young.relative_error.notna().all() and np.isfinite(young.value).all()
    assert set(cheapest.output) == {"macro_young_Pa", "macro_poisson", "peak_stress_Pa"}
