"""Brazilian disc test (study Section 4.3): Eq. 26, the config checks and the smoke discs run by Snakemake.

The smoke test runs the real YADE through the workflow on the two tiny discs of config/smoke.yaml
(120 and 159 particles, a few CPU seconds each) into a temporary results directory.
"""
import math
import os
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, default_config

sys.path.insert(0, ROOT)
from analysis import brazilian  # noqa: E402
from plan.checks import ConfigError, validate_config  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.claims.record import is_verdict  # noqa: E402

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

TARGETS = ["tables/brazilian_scaling.csv", "tables/brazilian_scaling.md", "tables/brazilian_claims.csv"]
FIGURES = ["load_displacement", "broken_bonds", "energies", "gamma", "scaling", "broken_disc"]


def test_tensile_strength_is_eq26():
    # P = 1 kN on the study's disc (D = 10 mm, t = 5 mm): sigma_t = P / (pi R L) = 12.732 MPa.
    P, D, t = 1000.0, 0.010, 0.005
    assert brazilian.tensile_strength(P, D, t) == pytest.approx(P / (math.pi * (D / 2) * t), rel=1e-12)
    assert brazilian.tensile_strength(P, D, t) == pytest.approx(12.732395e6, rel=1e-6)
    assert brazilian.tensile_strength(2 * P, D, t) == pytest.approx(2 * 12.732395e6, rel=1e-6)


def test_linear_fit_and_spread():
    x = np.array([2.0, 2.5, 3.33, 5.0, 7.41])
    slope, intercept, r2 = brazilian.linear_fit(x, 3.0 * x + 1.0)
    assert (slope, intercept, r2) == pytest.approx((3.0, 1.0, 1.0), rel=1e-9)
    _, _, r2_noisy = brazilian.linear_fit(x, [1.0, 5.0, 2.0, 6.0, 1.5])
    assert r2_noisy < 0.5
    assert np.isnan(brazilian.linear_fit(x[:2], x[:2])[2])  # two points prove nothing
    assert brazilian.relative_spread([0.10, 0.12]) == pytest.approx(0.02 / 0.11)
    # a quarter-width band about the loading diameter holds 31.5 % of a disc's area
    assert brazilian.band_area_fraction(0.25) == pytest.approx(0.3150, abs=1e-4)


def test_nucleation_takes_the_first_one_percent():
    R = 0.005
    steps = np.arange(200.0)
    breaks = np.column_stack([steps, steps * 1e-6, np.zeros(200), np.full(200, 0.9 * R), np.zeros(200)])
    breaks[:2, 3] = 0.0  # the two earliest breaks (1 % of 200) sit at the centre
    site = brazilian.nucleation(breaks, R)
    assert site["nucleation_bonds"] == 2
    assert site["nucleation_r_over_R"] == pytest.approx(0.0)
    assert site["nucleation_site"] == "centre"
    breaks[:2, 3] = -0.85 * R
    site = brazilian.nucleation(breaks, R)
    assert site["nucleation_absy_over_R"] == pytest.approx(0.85)
    assert site["nucleation_site"] == "near the plates"


def merged_config(**changes):
    return default_config(brazilian=changes)


def test_config_checks_name_the_key():
    validate_config(merged_config())
    with pytest.raises(ConfigError, match=r"'brazilian.packings\[1\]': 'no_such_disc' is not one of the packings"):
        validate_config(merged_config(packings=["brazilian_g200", "no_such_disc"]))
    with pytest.raises(ConfigError, match=r"'brazilian.packings\[0\]': 'brazilian_g200' has shape 'box'"):
        config = merged_config()
        config["packings"]["brazilian_g200"] = {"shape": "box", "dims": [0.01, 0.01, 0.005],
                                                "radius_range": [2.5e-4, 5e-4], "seed": 1}
        validate_config(config)
    with pytest.raises(ConfigError, match=r"'brazilian.velocity_over_c': 0.5 is outside the allowed range \(0, 0.1\]"):
        validate_config(merged_config(velocity_over_c=0.5))
    with pytest.raises(ConfigError, match=r"'brazilian.stop_drop_fraction': 1.0 is outside the allowed range"):
        validate_config(merged_config(stop_drop_fraction=1.0))
    config = merged_config()
    del config["brazilian"]["displacement_cap"]
    with pytest.raises(ConfigError, match=r"'brazilian.displacement_cap' is missing"):
        validate_config(config)


@pytest.fixture(scope="module")
def brazilian_smoke(smoke_results):
    """The smoke study's results dir: conftest's session fixture runs every scene of config/smoke.yaml once."""
    missing = [t for t in TARGETS if not (smoke_results / t).exists()]
    assert not missing, f"the smoke study did not make {missing}"
    return smoke_results


def smoke_records(results):
    runs = sorted((results / "runs" / "brazilian").glob("*.h5"))
    assert [p.stem for p in runs] == ["brazilian_g200", "brazilian_g333"]
    return [read_record(str(p)) for p in runs]


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_discs_split(brazilian_smoke):
    for rec in smoke_records(brazilian_smoke):
        s = rec.series
        assert rec.attrs["status"] == "ok", rec.attrs["stop_reason"]
        assert rec.attrs["stop_reason"].startswith("failure"), rec.attrs["stop_reason"]
        assert rec.attrs["scene"] == "brazilian"
        k = int(s.load.values.argmax())
        pmax = s.load.iloc[k]
        assert 0 < k < len(s) - 1
        # the load drops after Pmax: the disc has split
        assert s.load.iloc[-1] < rec.params["stop_drop_fraction"] * pmax
        assert s.bonds_broken.iloc[-1] > s.bonds_broken.iloc[k] >= 0
        # along the loading diameter: a split, not a crushing (ESyS's model breaks 3-26 % of the smoke discs' bonds,
        # YADE's own 10 % or more)
        assert s.bonds_broken.iloc[-1] >= 0.02 * rec.attrs["bonds_initial"]
        assert brazilian.analyse(rec.path)["breaks_in_band"] > brazilian.band_area_fraction()
        # every broken bond counted was also located (nucleation and the picture use them)
        assert len(rec.datasets["breaks"]) == s.bonds_broken.iloc[-1]
        assert rec.datasets["broken_per_particle"].sum() == 2 * s.bonds_broken.iloc[-1]
        # quasi-static loading: before the first break both plates carry the same load on average within 10 % (one
        # record is no measure with ESyS's plates, 17 x stiffer than YADE's from materials: their contacts chatter)
        intact = s[s.bonds_broken == 0]
        assert intact.load.iloc[-1] > 0.2 * pmax
        loaded = intact[intact.displacement > 0.25 * intact.displacement.iloc[-1]]
        assert len(loaded) >= 5
        assert loaded.load_lower.mean() == pytest.approx(loaded.load.mean(), rel=0.10)
        # the time step obeys every bound it was checked against
        bound = min(rec.attrs["dt_bound_eq21"], rec.attrs["dt_bound_pwave"], rec.attrs["dt_bound_network"])
        assert rec.attrs["dt"] <= bound * (1 + 1e-12)


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_gamma_near_zero_in_the_elastic_start(brazilian_smoke):
    for rec in smoke_records(brazilian_smoke):
        s = brazilian.energies(rec.series)
        assert np.allclose(s.Gamma, s.W_external - s.Ekin - s.Epot, rtol=1e-9, atol=1e-15)
        intact = s[s.bonds_broken == 0]
        assert len(intact) >= 10
        # before the first break the work of the plate is all in kinetic and elastic energy: |Gamma| stays below
        # 1 % of the work done by the end of that elastic start, once the bending energy ESyS's e_pot_bend leaves out
        # (engine_model esys: half the stored one) is counted; without it, it would not
        stored = intact.Gamma - intact.E_bending_unreported
        assert np.all(np.abs(stored) <= 0.01 * intact.W_external.iloc[-1])
        if rec.attrs.get("engine_model") == "esys":
            assert np.abs(intact.Gamma).max() > 0.01 * intact.W_external.iloc[-1]
        # the elastic start stores work: W grows and the elastic energy carries most of it (0.89-0.93 of W on the
        # smoke discs with ESyS's model; the rest is kinetic, the stiff plates' contacts ring)
        elastic = intact.Epot.iloc[-1] + intact.E_bending_unreported.iloc[-1]
        assert elastic > 0.8 * intact.W_external.iloc[-1] > 0
        # breaking transfers energy out of the elastic store: Gamma at the end is a sizeable share of W
        assert s.Gamma.iloc[-1] > 0.1 * s.W_external.iloc[-1]


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_tables_claims_and_figures(brazilian_smoke):
    table = pd.read_csv(brazilian_smoke / "tables" / "brazilian_scaling.csv")
    assert list(table.run_id) == ["brazilian_g200", "brazilian_g333"]
    assert table.rmax_over_rmin.tolist() == pytest.approx([2.0, 10 / 3], rel=1e-3)
    for rec, row in zip(smoke_records(brazilian_smoke), table.itertuples()):
        pmax = rec.series.load.max()
        assert row.Pmax_N == pytest.approx(pmax, rel=1e-3)
        # sigma_t in the table is Eq. 26 of the recorded peak load on the nominal disc
        D, t = rec.attrs["disc_diameter"], rec.attrs["disc_thickness"]
        assert row.sigma_t_Pa == pytest.approx(2 * pmax / (math.pi * D * t), rel=1e-3)
        assert row.particles == rec.attrs["particles"] == len(rec.datasets["radii"])
        assert row.study_rmin_m == pytest.approx(rec.params["radius_range"][0] * 0.4, rel=1e-9)
        assert row.wall_seconds > 0
    claims = pd.read_csv(brazilian_smoke / "tables" / "brazilian_claims.csv")
    # 'undecided (why)' when the data (or their seed scatter) cannot tell the claim from its alternative
    assert all(map(is_verdict, claims.verdict))
    assert len(claims) >= 6
    assert claims.claim.str.contains("1/Rmin").any()
    # two discs cannot test a linear fit
    assert claims.loc[claims.claim.str.contains("1/Rmin"), "verdict"].item() == "not testable here"
    for name in FIGURES:
        path = brazilian_smoke / "figures" / f"brazilian_{name}.png"
        assert path.stat().st_size > 5000, path
