"""The seed scatter (plan/uncertainty.py, analysis/uncertainty.py): which runs it adds, how its table is made and
read, and the smoke study's table from real YADE runs on packings of two seeds."""
import math
import os

import pandas as pd
import pytest

from analysis.tables import PROVENANCE_COLUMNS
from analysis.uncertainty import COLUMNS, SeedScatter, scatter_rows
from plan import uncertainty
from plan.checks import ConfigError, validate_config
from plan.packings import packing_id, specs
from tests.conftest import ROOT, default_config

pytestmark = []  # the tests that run an engine or Snakemake carry their markers


def test_default_cases_are_runs_of_other_seeds():
    config = default_config()
    runs = uncertainty.runs(config)
    seeds = {(scene, seed) for scene, _, seed, _ in runs}
    for scene in ("uniaxial_compression", "brazilian", "stretching", "calving"):
        assert {(scene, 1), (scene, 2), (scene, 3)} <= seeds, scene
    # the default study's own record is the seed-1 member; the others are runs of their own
    assert ["brazilian", "brazilian_g200", 1, "results/runs/brazilian/brazilian_g200.h5"] in runs
    assert ["brazilian", "brazilian_g200", 2, "results/runs/uncertainty/brazilian/brazilian_g200_s2.h5"] in runs
    params = uncertainty.run_params(config, "brazilian", "brazilian_g200", 2)
    assert params["seed"] == 2 and params["radius_range"] == config["packings"]["brazilian_g200"]["radius_range"]
    # every other-seed packing is one the packing rule can make, the same spec but its seed
    spec = uncertainty.packing_spec(config, "calving", "h5_L10", 3)
    assert spec["seed"] == 3 and spec["dims"] == config["packings"]["calving_ice"]["dims"]
    assert packing_id(config, spec) in specs(config)


def test_unknown_case_and_own_seed_are_refused_before_any_job():
    config = default_config(uncertainty={"stretching": ["Z_v5"]})
    with pytest.raises(ConfigError, match=r"uncertainty\.stretching.*'Z_v5' is not a run"):
        validate_config(config, ladder=False)
    config = default_config(uncertainty={"seeds": [1, 2]})
    with pytest.raises(ConfigError, match=r"uncertainty\.seeds.*\[1\]"):
        validate_config(config, ladder=False)
    assert uncertainty.outputs(default_config(uncertainty={"seeds": []})) == []


def test_a_study_of_ones_own_scatters_a_default_case_unless_its_block_names_its_own(capsys):
    """Own sets with config.yaml's block (the study's d2260_t07, d940_t11): the middle own set, said at the check."""
    own = {"parameter_sets": "config/examples/own_material_sets.csv", "sets": "all"}
    ids = list(pd.read_csv(os.path.join(ROOT, "config", "examples", "own_material_sets.csv")).set_id)
    config = default_config(uniaxial_compression=own)
    middle = ids[(len(ids) - 1) // 2]
    assert uncertainty.cases(config, "uniaxial_compression") == [middle] != ids[:1]
    assert [scene for scene, case, *_ in uncertainty.runs(config) if case == middle] == ["uniaxial_compression"] * 3
    validate_config(config, ladder=False)
    note = capsys.readouterr().err
    assert f"'uncertainty.uniaxial_compression' names d2260_t07, d940_t11" in note and f"takes {middle} instead" in note
    # a block of one's own wins, silently
    config = default_config(uniaxial_compression=own, uncertainty={"uniaxial_compression": [ids[-1]]})
    assert uncertainty.cases(config, "uniaxial_compression") == [ids[-1]] and uncertainty.notes(config) == []
    # a subset of the study's sets keeps the named cases it runs and leaves out the others, saying so
    config = default_config(uniaxial_compression={"sets": ["d2260_t07"]})
    assert uncertainty.cases(config, "uniaxial_compression") == ["d2260_t07"]
    assert "names d940_t11" in uncertainty.notes(config)[0]
    # the same for any scene: a disc of one's own
    config = default_config(brazilian={"packings": ["brazilian_g500"]})
    assert uncertainty.cases(config, "brazilian") == ["brazilian_g500"]
    assert "its only run" in uncertainty.notes(config)[0]
    # a name that is no run of the study nor of the config is refused as before
    config = default_config(uniaxial_compression=own, uncertainty={"uniaxial_compression": ["d2260_t7"]})
    with pytest.raises(ConfigError, match=r"'d2260_t7' is not a run"):
        validate_config(config, ladder=False)


def test_scatter_rows_and_lookup():
    entries = [("brazilian", seed, "brazilian_g200", {"Pmax_N": value}) for seed, value in ((1, 90.0), (2, 100.0), (3, 110.0))]
    entries += [("brazilian", 1, "brazilian_g500", {"Pmax_N": 400.0})]
    scatter = SeedScatter.from_rows(scatter_rows(entries))
    assert scatter.sd("brazilian", "Pmax_N", "brazilian_g200") == pytest.approx(10.0)
    assert scatter.rel_sd("brazilian", "Pmax_N", "brazilian_g200") == pytest.approx(0.1)
    # a case without seeds of its own takes the scene's pooled relative scatter (rms over the cases measured)
    assert scatter.sd("brazilian", "Pmax_N", "brazilian_g500", value=400.0) == pytest.approx(40.0)
    assert "pooled over brazilian_g200 10.0 %" in scatter.text("brazilian", "Pmax_N", "brazilian_g500")
    entries += [("brazilian", seed, "brazilian_g333", {"Pmax_N": value}) for seed, value in ((1, 200.0), (2, 200.0),
                                                                                           (3, 200.0))]
    pooled = SeedScatter.from_rows(scatter_rows(entries))
    assert pooled.rel_sd("brazilian", "Pmax_N") == pytest.approx((0.1 ** 2 / 2) ** 0.5)
    assert pooled.rel_sd("brazilian", "Pmax_N", "brazilian_g333") == 0
    assert math.isnan(scatter.rel_sd("brazilian", "d_c_m"))
    assert "no seed scatter" in SeedScatter.from_csv("/nonexistent.csv").text("brazilian", "Pmax_N")


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_seed_scatter(smoke_results):
    """Real runs: the smoke cylinder and disc on GenGeo seed 8 beside the smoke study's own."""
    table = pd.read_csv(smoke_results / "tables" / "seed_scatter.csv", dtype={"seeds": str})
    assert list(table.columns) == list(PROVENANCE_COLUMNS) + COLUMNS  # what made it, then the scatter
    assert not table.quantity.isin(["wall_seconds", "cpu_seconds"]).any()  # a run's cost is no result of its seed
    young = table[(table.scene == "uniaxial_compression") & (table.quantity == "macro_over_micro_young")].iloc[0]
    assert young["case"] == "d2260_t07" and young.n == 2 and young.seeds == "7 8"
    # two packings of one recipe give two different samples: a scatter, but a small one for a modulus
    assert 0 < young.rel_sd < 0.2
    pmax = table[(table.scene == "brazilian") & (table.quantity == "Pmax_N")].iloc[0]
    assert pmax.n == 2 and pmax.rel_sd > 0
    # the claims read it
    claims = pd.read_csv(smoke_results / "tables" / "brazilian_claims.csv")
    assert claims.uncertainty.str.contains("seed sd").any()
