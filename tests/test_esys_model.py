"""The study's engine's model in YADE (engine_model esys, yade_scripts/dem/esys_model.py) against ESyS-Particle's
rules, with the real engines: the bond's moments, its breaking rule with the moments, the wall contact, and the
scheduled application of the rule against the every-step reference (with a lax schedule as the negative control).
"""
import json
import math
import os
import sys

import numpy as np
import pytest

from conftest import ROOT, run_yade, run_yade_json
from test_esys_engine import esys

sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
from dem.breakage import esys_thresholds  # noqa: E402  (plain Python: ESyS's thresholds)

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

BOND = "tests/yade/two_sphere_bond.py"


@pytest.mark.engine
def test_bending_moment_is_half_kb_theta_in_yade():
    """engine_model esys: the bending moment is ESyS's 0.5 kb theta (kb = E I/L with Rb = d0/2, L = d0); YADE's own
    beam (criterion yade) applies kr theta with kr = E I/L: twice as much."""
    esys_model = run_yade_json(BOND, "bending", "esys_model")
    assert esys_model["measured_stiffness"] / esys_model["beam"]["kb"] == pytest.approx(0.5, rel=1e-3)
    yade_model = run_yade_json(BOND, "bending", "yade")
    assert yade_model["measured_stiffness"] / esys_model["beam"]["kb"] == pytest.approx(1.0, rel=1e-3)


@pytest.mark.engine
@pytest.mark.parametrize("mode", ["axial", "shear", "twisting"])
def test_esys_model_stiffnesses_are_esys_beam(mode):
    r = run_yade_json(BOND, mode, "esys_model")
    assert r["measured_stiffness"] == pytest.approx(r["predicted_stiffness"], rel=0.01)


@pytest.mark.engine
@pytest.mark.parametrize("rule", ["esys_model", "esys_model_every"])
@pytest.mark.parametrize("mode", ["bending", "twisting", "bending_tension", "shear_tension", "shear_compression"])
def test_bond_breaks_where_esys_rule_says(mode, rule):
    """ESyS's rule with the moments (Model/RotBondedInteraction.cpp:208-211), applied by MomentRule (scheduled and
    every step): tension plus bending (Fn/Fn0 + Mb/Mb0 = 1), shear plus tension and compression, pure bending and
    pure twisting, which YADE's own C++ never breaks (test_bond_law.test_yade_criterion_ignores_twisting_moment).
    1 %: as test_bond_law's; the rule is checked on the measured loads at the last intact state."""
    r = run_yade_json(BOND, mode, rule, "break")
    assert r["broken"], r
    assert r["carried"] <= r["predicted_strength"] + r["step_increment"]
    assert r["carried"] == pytest.approx(r["predicted_strength"], rel=0.01)
    assert r["esys_normal"] + r["esys_shear"] == pytest.approx(1.0, abs=0.01)


@pytest.mark.engine
@pytest.mark.parametrize("case", ["platen", "plate"])
def test_wall_contact_is_pi_r_normal_k_in_yade(case):
    """Compression platens (normalK = E, through the materials) and Brazilian plates (normalK = 10 E, preset
    contacts): force / overlap = pi R normalK (ESyS's Model/EWallInteraction.hpp:33) at every step."""
    r = run_yade_json("tests/yade/wall_press.py", case)
    assert r["preset"] == (0 if case == "platen" else 1)
    assert len(r["ratios"]) >= 15
    assert np.allclose(r["ratios"], 1.0, rtol=1e-5)


@pytest.mark.engine
def test_wall_contact_is_pi_r_normal_k_in_esys(tmp_path):
    """The same in ESyS-Particle: a sphere moved into an NRotElasticWallPrms wall by dx a step."""
    r, normal_k, dx = 0.5, 1000.0, 1e-3
    proc = esys("tests/esys/wall_press.py", tmp_path, r, normal_k, dx, 20, timeout=60)
    assert proc.returncode == 0, proc.stdout[-3000:]
    force = np.loadtxt(tmp_path / "force.dat")
    overlap = dx * np.arange(1, len(force) + 1)
    assert np.allclose(np.abs(force) / overlap, math.pi * r * normal_k, rtol=1e-6)


def _rerun(record_path, out, **changes):
    """The scene of a finished record again with some parameters changed; its record."""
    from analysis.records import read_record
    r = read_record(str(record_path))
    scene = r.attrs["scene"]
    proc = run_yade(f"yade_scripts/{scene}.py", "--packing", r.attrs["packing_file"], "--params",
                    json.dumps(dict(r.params, **changes)), "--out", out)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return read_record(str(out))


@pytest.mark.engine
@pytest.mark.workflow
@pytest.mark.parametrize("scene,run", [("brazilian", "brazilian_g333"), ("uniaxial_compression", "d2260_t07")])
def test_scheduled_rule_breaks_as_the_every_step_check(smoke_results, tmp_path, scene, run):
    """The smoke study's runs (the scheduled rule, the default) against the same scene with every bond refreshed every
    step: the same peak within 1 % and the same step at which the first broken bond is found. A lax schedule (bonds
    refreshed every 10,000 steps at most: the moment terms never seen) is the negative control: it must fail both."""
    sys.path.insert(0, ROOT)
    from analysis.records import read_record
    default = read_record(str(smoke_results / "runs" / scene / f"{run}.h5"))
    assert default.attrs["engine_model"] == "esys" and default.params["esys_rule"] == "scheduled"
    every = _rerun(default.path, tmp_path / "every.h5", esys_rule="every_step")
    lax = _rerun(default.path, tmp_path / "lax.h5", esys_rule_index_growth=1e-6, esys_rule_index_growth_intact=1e-6,
                 esys_rule_index_growth_near=1e-6, esys_rule_safety=1.0, esys_rule_margin=0.0,
                 esys_rule_max_interval=10000)
    peak = lambda r: float((r.series.stress_axial if "stress_axial" in r.series else r.series.load).max())  # noqa: E731
    assert peak(default) == pytest.approx(peak(every), rel=0.01)
    assert default.attrs["esys_rule_first_break_found"] == every.attrs["esys_rule_first_break_found"] > 0
    assert default.attrs["esys_rule_refreshes"] < 0.2 * every.attrs["esys_rule_refreshes"]
    assert abs(peak(lax) / peak(every) - 1.0) > 0.05, "a rule that never sees the moments must not pass"
    assert lax.attrs["esys_rule_first_break_found"] != every.attrs["esys_rule_first_break_found"]


@pytest.mark.engine
@pytest.mark.workflow
def test_records_and_tables_say_which_model_made_them(smoke_results):
    import pandas as pd
    sys.path.insert(0, ROOT)
    from analysis.records import engine_model, read_record
    for scene in ("uniaxial_compression", "brazilian", "stretching", "calving"):
        for path in (smoke_results / "runs" / scene).glob("*.h5"):
            r = read_record(str(path))
            assert r.attrs["engine_model"] == engine_model(r) == "esys", path
    for name in ("uniaxial_micro_macro", "uniaxial_energy_shares", "brazilian_scaling", "stretching_strength",
                 "stretching_k_to_young", "calving_impact"):
        table = pd.read_csv(smoke_results / "tables" / f"{name}.csv")
        assert set(table.engine_model.dropna()) == {"esys"}, name


@pytest.mark.engine
@pytest.mark.workflow
def test_spring_clamps_carry_the_stretching_load(smoke_results):
    """engine_model esys glues the stretching clamps by ESyS's springs: the record says so, and the stress read from
    the anchors' forces rises from zero and peaks before the plate splits."""
    sys.path.insert(0, ROOT)
    from analysis.records import read_record
    r = read_record(str(smoke_results / "runs" / "stretching" / "G_v1.h5"))
    assert r.attrs["clamps"].startswith("springs")
    stress = r.series.stress.to_numpy()
    assert abs(stress[0]) < 0.01 * stress.max() and stress.max() > 0
    assert np.argmax(stress) < len(stress) - 1


def test_esys_thresholds_tan_zero():
    """tan(phi) = 0: ESyS's Fn0 = Mb0 = inf (MomentRule keeps such a bond's tension threshold at 1e300)."""
    t = esys_thresholds(1.0, 0.0, 2.0)
    assert math.isinf(t["Fn0"]) and math.isinf(t["Mb0"]) and t["Fs0"] == pytest.approx(math.pi)
