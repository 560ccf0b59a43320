"""The audit of the study's own time steps (analysis/study_settings_audit.py); no YADE needed."""
import math
import os

import pandas as pd
import pytest
import yaml

from analysis import study_settings_audit as audit
from plan.audit import readings as readings_of

pytestmark = []  # needs neither an engine nor Snakemake

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(ROOT, "reference")


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    out = tmp_path_factory.mktemp("audit")
    audit.main(["--reference", REFERENCE, "--tables", str(out), "--provenance", '{"engine_model": "none", "tier": "laptop"}'])
    return pd.read_csv(out / "study_settings_audit.csv"), (out / "study_settings_audit.md").read_text()


def test_stiffest_compression_set_matches_the_issue_figure():
    # E = 1e12 Pa (1e6 MPa), rho 2260, Rmin 0.3 mm, Rmax 3 mm: about 9e-9 s (docs/study_settings_audit.md)
    bound = audit.eq21_bound(2260.0, 1e12, 0.3e-3, 3e-3)
    assert 8.5e-9 < bound < 9.5e-9
    assert bound == pytest.approx(math.sqrt(4 / 3 * math.pi * 2260 * 0.3e-3 ** 3 / (1e12 * 3e-3)), rel=1e-12)


def test_every_set_of_the_study_has_a_row(tables):
    frame, _ = tables
    comp = frame[frame.scene == "uniaxial_compression"]
    n940 = len(pd.read_csv(os.path.join(REFERENCE, "table2_uniaxial_micro_macro_940.csv")))
    n2260 = len(pd.read_csv(os.path.join(REFERENCE, "table4_uniaxial_micro_macro_2260.csv")))
    assert len(comp) == n940 + n2260 == 39
    assert comp.set.is_unique
    bz = frame[frame.scene == "brazilian"]
    assert len(bz) == 2 * len(audit.BRAZILIAN_RMIN_M)          # Table 8's dt and the text's, per Rmin
    assert set(bz.dt_s) == {2e-6, 5e-6}
    assert sorted(frame[frame.scene == "stretching"].set) == [f"model {m}" for m in "ABCDEFG"]
    assert sorted(frame[frame.scene == "calving"].set) == ["ice", "water"]


def test_ratios_are_computed_from_the_parameters(tables):
    frame, _ = tables
    for _, r in frame.iterrows():
        if r.scene == "stretching":
            m = 4 / 3 * math.pi * r.rho_kg_m3 * r.rmin_m ** 3
            k = r.E_Pa * 2 * r.rmax_m / 4
            expected = 2 * math.sqrt(m / (2 * k))
        else:
            expected = math.sqrt(4 / 3 * math.pi * r.rho_kg_m3 * r.rmin_m ** 3 / (r.E_Pa * r.rmax_m))
        assert r.bound_s == pytest.approx(expected, rel=1e-3)
        assert r.dt_over_bound == pytest.approx(r.dt_s / r.bound_s, rel=1e-3)
        assert r.bound_pwave_s == pytest.approx(r.rmin_m * math.sqrt(r.rho_kg_m3 / r.E_Pa), rel=1e-3)
        assert r.verdict.startswith("unstable" if r.dt_over_bound > 1 else "stable")


def test_unit_readings_come_from_the_config(tmp_path):
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        config = yaml.safe_load(f)
    readings = readings_of(config)
    frame, _ = audit.audit(REFERENCE, readings)
    readings["compression_young_to_Pa"] *= 100.0
    scaled, _ = audit.audit(REFERENCE, readings)
    a = frame[frame.scene == "uniaxial_compression"].dt_over_bound.to_numpy()
    b = scaled[scaled.scene == "uniaxial_compression"].dt_over_bound.to_numpy()
    assert b == pytest.approx(10.0 * a, rel=1e-9)                 # bound ~ E^-1/2


def test_anomalies_are_flagged_and_compared(tables):
    frame, md = tables
    flagged = set(frame[frame.anomaly.fillna("") != ""].set)
    assert {"d940_t01", "d2260_t09", "d2260_t14", "d2260_t20"} <= flagged
    assert "anomalies against their neighbours" in md
    assert "unstable_as_printed" in md
