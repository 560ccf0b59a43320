"""A researcher's own parameter sets and materials run and tabulate through Snakemake.

Each test writes a parameter-set CSV and an override config of its own, merged over config/smoke.yaml as a
user would, and runs the real YADE through Snakemake in a results dir of its own (tmp_path). The tables must
exist and hold the expected rows: sets without a study twin get empty study columns and the verdict
"no study value"; claims the runs have no data for say "not applicable (why)".
"""
import pandas as pd
import pytest
import yaml

from conftest import snakemake

pytestmark = [pytest.mark.engine, pytest.mark.workflow]

HEADER = "set_id,density_kg_m3,micro_young,micro_poisson,micro_cohesion,tan_angle\n"
UNIAXIAL_TABLES = ("uniaxial_micro_macro.csv", "uniaxial_micro_macro.md", "uniaxial_energy_shares.csv",
                   "uniaxial_energy_shares.md", "uniaxial_claims.csv")
NO_BREAK = "not applicable (no set broke: no breaking range)"


def own_config(tmp_path, sets=None, extra="", scatter=False):
    """An override config (`extra` YAML, plus the own sets CSV with sets: all) and the results dir of this test.
    Without `scatter`, no seed scatter (for time: tests/test_uncertainty.py runs it on the smoke study)."""
    config = yaml.safe_load(extra) or {}
    if not scatter:
        config.setdefault("uncertainty", {"seeds": []})
    if sets is not None:
        csv = tmp_path / "own_sets.csv"
        csv.write_text(HEADER + "".join(f"{row}\n" for row in sets))
        config.setdefault("uniaxial_compression", {}).update(parameter_sets=str(csv), sets="all")
    path = tmp_path / "own.yaml"
    path.write_text(yaml.safe_dump(config))
    return path, tmp_path / "results"


def run(config, results, *targets, check=True):
    """Snakemake on config/smoke.yaml + the override, one job at a time, results in the test's own dir."""
    return snakemake(*targets, "--profile", "profiles/default", "--cores", "1", "--configfile",
                     "config/smoke.yaml", str(config), "--config", f"results_dir={results}", check=check)


def uniaxial(config, results):
    run(config, results, *(f"{results}/tables/{name}" for name in UNIAXIAL_TABLES))
    for name in UNIAXIAL_TABLES:
        assert (results / "tables" / name).stat().st_size > 0, name
    tables = results / "tables"
    # one stress-strain figure per density of the own sets (none of the study's 940 and 2260 unless a set has it)
    densities = pd.read_csv(tables / "uniaxial_micro_macro.csv").density_kg_m3
    expected = {f"uniaxial_stress_strain_{d:g}.png" for d in densities} | {
        "uniaxial_energy_shares.png", "uniaxial_micro_vs_macro_young.png"}
    assert {p.name for p in (results / "figures").glob("uniaxial_*.png")} == expected
    for name in expected:
        assert (results / "figures" / name).stat().st_size > 0, name
    return (pd.read_csv(tables / "uniaxial_micro_macro.csv"), pd.read_csv(tables / "uniaxial_energy_shares.csv"),
            pd.read_csv(tables / "uniaxial_claims.csv").set_index("claim"))


def claim(claims, start):
    return claims.loc[[c for c in claims.index if c.startswith(start)]].iloc[0]


def test_own_sets_none_break(tmp_path):
    """Three sets of one's own (cohesion/E 0.2: none breaks within the strain cap), sets: all."""
    config, results = own_config(tmp_path, sets=[
        "own_e20,2500,20000.0,0.2,4000.0,1.0", "own_e40,2500,40000.0,0.2,8000.0,1.0",
        "own_e80,2500,80000.0,0.2,16000.0,1.0"], extra="scenes: [uniaxial_compression]\n"
                                                      "uniaxial_compression: {strain_cap: 0.015}\n")
    # the default target plans without complaint: the ladder's base run (d2260_t07) is not checked ...
    proc = run(config, results, "-n")
    assert "uniaxial_compression_run" in proc.stdout
    # ... until the ladder is asked for: then the error names the key and what it can be set to
    proc = run(config, results, "ladder", "-n", check=False)
    assert proc.returncode != 0
    assert "ladder.uniaxial_compression.run" in proc.stdout and "'d2260_t07'" in proc.stdout
    assert "set it to one of ['own_e20', 'own_e40', 'own_e80']" in proc.stdout

    micro_macro, energy, claims = uniaxial(config, results)
    assert list(micro_macro.set_id) == ["own_e20", "own_e40", "own_e80"]
    assert (micro_macro.status == "ok").all()
    assert not micro_macro.broke.astype(bool).any()
    assert micro_macro.stop_reason.str.startswith("strain cap").all()
    for column in ("study_macro_young_GPa", "study_macro_over_micro_young", "study_macro_poisson", "study_broke"):
        assert micro_macro[column].isna().all(), column
    assert (micro_macro.verdict == "no study value").all()
    # macro E scales with micro E (same packing, same dimensionless loading)
    young = micro_macro.set_index("set_id").macro_young_GPa
    assert young["own_e40"] / young["own_e20"] == pytest.approx(2.0, rel=0.02)
    assert young["own_e80"] / young["own_e20"] == pytest.approx(4.0, rel=0.02)
    # energy shares: one line saying that no set broke
    assert list(energy.set_id) == ["none"]
    assert energy.verdict.iloc[0].startswith("no set broke (of 3 runs)")
    assert claim(claims, "potential energy in the breaking range").verdict == NO_BREAK
    assert claim(claims, "linear kinetic energy dominates").verdict == NO_BREAK
    assert claim(claims, "which samples break").verdict == "not applicable (no set with a study value)"
    assert claim(claims, "(constant of that proportionality)").verdict == "not applicable (no set with a study value)"
    # three sets: the slope's t interval (1 dof) may be too wide to show the equivalence with 1 +- 0.05
    proportional = claim(claims, "macro Young's modulus is proportional").verdict
    assert proportional == "reproduced" or proportional.startswith("undecided ("), proportional
    assert not claims.verdict.str.contains("nan").any()


def test_own_sets_without_an_uncertainty_block_scatter_a_default_case(tmp_path):
    """README "Your own material": parameter_sets and sets: all, no `uncertainty:` block. The base config's cases (the
    smoke study's d2260_t07) are no run of these sets: the seed scatter takes the middle own set and says so; a
    block of one's own still wins, and a name that is no run at all is still refused."""
    sets = ["own_e20,2500,20000.0,0.2,4000.0,1.0", "own_e40,2500,40000.0,0.2,8000.0,1.0",
            "own_e80,2500,80000.0,0.2,16000.0,1.0"]
    config, results = own_config(tmp_path, sets=sets, extra="scenes: [uniaxial_compression]\n", scatter=True)
    proc = run(config, results, "-n")
    assert ("note: seed scatter of uniaxial_compression: config key 'uncertainty.uniaxial_compression' names "
            "d2260_t07: the study's runs (config.yaml), which this config does not run; it takes own_e40 instead, the "
            "middle one of its 3 runs") in proc.stdout, proc.stdout[-3000:]
    assert f"{results}/runs/uncertainty/uniaxial_compression/own_e40_s8.h5" in proc.stdout  # smoke's seed 8
    assert "rule seed_scatter:" in proc.stdout and "d2260_t07.h5" not in proc.stdout and "d2260_t07_s" not in proc.stdout

    own_block = tmp_path / "own_block"
    own_block.mkdir()
    config, results = own_config(own_block, sets=sets, scatter=True, extra="scenes: [uniaxial_compression]\n"
                                 "uncertainty: {uniaxial_compression: [own_e80]}\n")
    proc = run(config, results, "-n")
    assert "note: seed scatter" not in proc.stdout
    assert f"{results}/runs/uncertainty/uniaxial_compression/own_e80_s8.h5" in proc.stdout
    assert "own_e40_s8" not in proc.stdout

    typo = tmp_path / "typo"
    typo.mkdir()
    config, results = own_config(typo, sets=sets, scatter=True, extra="scenes: [uniaxial_compression]\n"
                                 "uncertainty: {uniaxial_compression: [own_e4O]}\n")
    proc = run(config, results, "-n", check=False)
    assert proc.returncode != 0
    assert "'uncertainty.uniaxial_compression': 'own_e4O' is not a run of the uniaxial_compression scene" in proc.stdout


def test_own_sets_some_break(tmp_path):
    """Two brittle sets of one's own that break, one tough one that does not, and one of the study's sets."""
    config, results = own_config(tmp_path, sets=[
        "own_brittle_a,2500,20000.0,0.2,100.0,1.0", "own_brittle_b,2700,60000.0,0.2,300.0,1.0",
        "own_tough,2500,30000.0,0.2,6000.0,1.0", "d2260_t07,2260,100000.0,0.25,100.0,1.0"],
        extra="scenes: [uniaxial_compression]\nuniaxial_compression: {strain_cap: 0.03}\n")
    micro_macro, energy, claims = uniaxial(config, results)
    rows = micro_macro.set_index("set_id")
    assert list(rows.index) == ["own_brittle_a", "own_brittle_b", "own_tough", "d2260_t07"]
    assert (rows.status == "ok").all()
    assert rows.broke.astype(str).to_dict() == {"own_brittle_a": "True", "own_brittle_b": "True",
                                                "own_tough": "False", "d2260_t07": "True"}
    own = rows.loc[["own_brittle_a", "own_brittle_b", "own_tough"]]
    assert own.study_macro_young_GPa.isna().all() and own.study_broke.isna().all()
    assert (own.verdict == "no study value").all()
    # the study's set keeps its study columns and gets a verdict of its own
    assert rows.loc["d2260_t07", "study_macro_young_GPa"] > 0
    assert rows.loc["d2260_t07", "verdict"] == "same outcome as the study"
    # energy shares for the sets that broke, ours filled in; the study's only for its own set
    shares = energy.set_index("set_id")
    assert list(shares.index) == ["own_brittle_a", "own_brittle_b", "d2260_t07"]
    assert shares.normal_pct.notna().all() and shares.kinetic_linear_pct.notna().all()
    assert shares.loc[["own_brittle_a", "own_brittle_b"], "study_normal_pct"].isna().all()
    assert (shares.loc[["own_brittle_a", "own_brittle_b"], "verdict"] == "no study value").all()
    assert shares.loc["d2260_t07", "study_normal_pct"] > 0
    assert shares.loc["d2260_t07", "verdict"] in ("same ranking as the study", "ranking differs from the study")
    which = claim(claims, "which samples break")
    assert which.ours == "3 broke; same outcome as the study for 1 of 1 sets" and which.verdict == "reproduced"
    assert not claim(claims, "potential energy in the breaking range").verdict.startswith("not applicable")
    assert not claims.verdict.str.contains("nan").any()


@pytest.fixture(scope="module")
def single_set_and_disc(tmp_path_factory):
    """One compression set of one's own and one Brazilian disc of one's own material and size, one Snakemake run."""
    tmp_path = tmp_path_factory.mktemp("own_single")
    config, results = own_config(tmp_path, sets=["own_only,2400,30000.0,0.22,150.0,0.8"], extra="""\
scenes: [uniaxial_compression, brazilian]
packings:
  own_disc: {shape: cylinder, dims: [0.003, 0.002], radius_range: [2.0e-4, 4.0e-4], seed: 1}
brazilian:
  packings: [own_disc]
  young: 4.0e+4
  poisson: 0.2
  cohesion: 200.0
  tan_angle: 1.0
  density: 2500.0
""")
    tables = results / "tables"
    run(config, results, "study")
    return tables


def test_single_own_set(single_set_and_disc):
    tables = single_set_and_disc
    micro_macro = pd.read_csv(tables / "uniaxial_micro_macro.csv")
    assert list(micro_macro.set_id) == ["own_only"] and micro_macro.status.item() == "ok"
    assert micro_macro.macro_young_GPa.item() > 0 and micro_macro.verdict.item() == "no study value"
    assert micro_macro.study_macro_young_GPa.isna().all()
    energy = pd.read_csv(tables / "uniaxial_energy_shares.csv")
    broke = str(micro_macro.broke.item()) == "True"
    assert list(energy.set_id) == (["own_only"] if broke else ["none"])
    claims = pd.read_csv(tables / "uniaxial_claims.csv").set_index("claim")
    assert claim(claims, "macro Young's modulus is proportional").verdict == \
        "not applicable (fewer than two stable sets of different micro E)"
    assert claim(claims, "cohesion leaves").verdict == \
        "not applicable (no two stable sets that differ only in cohesion)"
    assert not claims.verdict.str.contains("nan").any()


def test_brazilian_disc_of_own_material(single_set_and_disc):
    tables = single_set_and_disc
    for name in ("brazilian_scaling.csv", "brazilian_scaling.md", "brazilian_claims.csv"):
        assert (tables / name).stat().st_size > 0, name
    figures = tables.parent / "figures"
    for name in ("load_displacement", "broken_bonds", "energies", "gamma", "scaling", "broken_disc"):
        assert (figures / f"brazilian_{name}.png").stat().st_size > 0, name
    scaling = pd.read_csv(tables / "brazilian_scaling.csv")
    assert list(scaling.run_id) == ["own_disc"]
    row = scaling.iloc[0]
    assert row.status == "ok" and row.Pmax_N > 0 and row.rmax_over_rmin == pytest.approx(2.0)
    assert pd.isna(row.study_rmin_m) and row.verdict == "no study value"
    # the bond strength is the user's: sigma_t is read against 200 MPa, not the study's 1000 MPa
    assert row.sigma_t_over_cohesion == pytest.approx(row.sigma_t_Pa / 200e6, rel=2e-3)  # CSV: 4 digits
    claims = pd.read_csv(tables / "brazilian_claims.csv").set_index("claim")
    across = [c for c in claims.index if "Rmin" in c or "Rmax/Rmin" in c]
    assert len(across) == 4
    assert (claims.loc[across, "verdict"] == "not applicable (one disc)").all()
    others = claims.drop(index=across)
    assert not others.verdict.str.startswith("not applicable").any()
