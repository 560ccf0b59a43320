"""The smoke study through Snakemake: a tiny compression sample breaks and gets its table rows."""
import pandas as pd
import pytest

from analysis.records import read_record

pytestmark = [pytest.mark.engine, pytest.mark.workflow]


def test_compression_rows_and_breakage(smoke_results):
    table = pd.read_csv(smoke_results / "tables" / "uniaxial_micro_macro.csv")
    assert list(table.set_id) == ["d2260_t07", "d2260_t13"]
    assert (table.status == "ok").all()
    assert (table.macro_young_GPa > 0).all()
    assert table.broke.astype(str).eq("True").any()
    # the study's numbers stand beside ours
    assert table.study_macro_young_GPa.notna().all()
    claims = pd.read_csv(smoke_results / "tables" / "uniaxial_claims.csv")
    assert {"claim", "study", "ours", "verdict"} <= set(claims.columns) and len(claims) >= 6


def test_compression_record_provenance(smoke_results):
    record = read_record(str(smoke_results / "runs" / "uniaxial_compression" / "d2260_t07.h5"))
    a = record.attrs
    for key in ("params", "seed", "yade_version", "dt", "dt_fraction", "dt_bound_eq21", "dt_bound_pwave",
                "dt_bound_network", "dt_rule", "threads", "wall_seconds", "stop_reason", "status"):
        assert key in a, key
    assert a["yade_version"].startswith("2023")
    assert a["dt"] <= a["dt_fraction"] * min(a["dt_bound_eq21"], a["dt_bound_pwave"]) * (1 + 1e-12)
    # stopped at failure, not after a fixed number of steps: the stress has dropped after its peak
    stress = record.series.stress_axial
    assert a["stop_reason"].startswith("failure")
    assert stress.iloc[-1] < 0.3 * stress.max()
    assert {"E_normal", "E_shear", "E_bending", "E_twisting", "Ek_linear", "Ek_rotational", "W_external",
            "strain_diametral", "bonds_intact"} <= set(record.series.columns)
