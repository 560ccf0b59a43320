"""Uniaxial stretching (study Section 4.4): the NRot bond on two spheres, the viscous drag, the network
time-step bound, the crack-type classifier on synthetic series, crack clusters, the config checks,
and the smoke plate through Snakemake (real YADE; config/smoke.yaml: a 4 x 4 x 1 mm plate of about 180
particles, models A and G at 1 and 50 mm/s, a few CPU seconds per run).
"""
import copy
import math
import os
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, run_yade_json, snakemake

sys.path.insert(0, ROOT)
from analysis import stretching  # noqa: E402
from plan.checks import ConfigError, validate_config  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.claims.record import is_verdict  # noqa: E402

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

SCRIPT = os.path.join(ROOT, "tests", "yade", "two_sphere_nrot.py")


FIGURES = ["k_to_young", "stress_strain", "kinetic_energy", "potential_energy", "bonds", "broken_bonds",
           "max_energies", "snapshots"]
TABLES = ["k_to_young", "strength", "crack_types"]


# --- the bond, the drag and the time step on the real YADE -------------------------------------------

@pytest.fixture(scope="module")
def pull():
    return run_yade_json(SCRIPT, "pull")


@pytest.mark.engine
def test_nrot_spring_constant_follows_esys_scaling(pull):
    r1, r2 = pull["r1"], pull["r2"]
    # ESyS-Particle NRotBondPrms, scaling=True: k = normalK (R1+R2)/4 (effA = ((R1+R2)/2)^2, effL = R1+R2)
    assert pull["kn"] == pytest.approx(pull["normal_k"] * (r1 + r2) / 4.0, rel=1e-12)
    assert pull["k_measured"] == pytest.approx(pull["kn"], rel=1e-6)
    # not the beam of Eq. 19 (pi Rb^2 / L), which would be pi times stiffer
    assert abs(pull["k_measured"] - math.pi * pull["kn"]) > 0.5 * pull["kn"]
    # the bond pulls sphere 2 back (-x); no shear spring, no moments
    assert pull["force_on_2"] < 0
    assert pull["max_shear"] == 0.0
    assert pull["max_moment"] == 0.0


@pytest.mark.engine
def test_nrot_bond_breaks_at_break_distance_times_r1_plus_r2(pull):
    expected = pull["break_distance"] * (pull["r1"] + pull["r2"])
    # the bond was bonded across a gap (d0 > R1+R2) yet breaks at the ESyS separation, measured from R1+R2
    assert pull["d0"] > pull["r1"] + pull["r2"]
    assert pull["broken_separation"] is not None
    assert pull["last_intact_separation"] <= expected * (1 + 1e-9)
    assert pull["broken_separation"] > expected
    assert pull["broken_separation"] - pull["last_intact_separation"] <= pull["step_length"] * 1.001


@pytest.mark.engine
def test_network_bound_keeps_the_springs_to_kinematic_particles(pull):
    # dem.time_step.network_time_step drops the pair whose other member is fixed: no bound at all (inf)
    assert pull["bound_dem"] is None
    m, k = pull["mass2"], pull["kn"]
    assert pull["bound_bond_only"] == pytest.approx(2.0 * math.sqrt(m / k), rel=1e-9)
    # with contact_young, the stiffer contact that may replace the bond (2 E R1 R2 / (R1+R2)) sets it
    k_contact = 2.0 * pull["normal_k"] * pull["r1"] * pull["r2"] / (pull["r1"] + pull["r2"])
    assert pull["bound_nrot"] == pytest.approx(2.0 * math.sqrt(m / k_contact), rel=1e-9)


@pytest.mark.engine
def test_viscous_drag_decays_velocity_as_exp_minus_viscosity_t():
    out = run_yade_json(SCRIPT, "drag")
    assert out["engines"] == 1
    assert out["v_ratio"] == pytest.approx(math.exp(-out["viscosity"] * out["time"]), rel=2e-3)


# --- the classifier on synthetic series -----------------------------------------------------------

def synthetic(kind, n=400):
    """Stress-strain curve and bonds broken per record built to be crack type I, II or III."""
    strain = np.linspace(0.0, 0.8, n)
    broken = np.zeros(n)
    if kind == "III":  # smooth linear rise, one sudden drop, every bond breaks in it
        stress = np.where(strain <= 0.4, strain / 0.4, 0.0)
        stress[(strain > 0.4) & (strain < 0.41)] = 0.5
        broken[(strain > 0.4) & (strain < 0.41)] = 20
    elif kind == "II":  # the same single drop, but micro-cracks on the way up: noisy rise, early breaks
        stress = np.where(strain <= 0.4, strain / 0.4, 0.0)
        rng = np.random.default_rng(1)
        rise = strain < 0.4
        stress[rise] *= 1.0 - 0.05 * (rng.random(rise.sum()) < 0.3)
        broken[rise] = rng.random(rise.sum()) < 0.3
        broken[(strain > 0.4) & (strain < 0.41)] = 20
    else:  # type I: the stress peaks early and decays slowly while bonds break all along
        stress = np.minimum(strain / 0.05, 1.0) * np.clip(1.0 - (strain - 0.05) / 0.75, 0.0, 1.0)
        broken[strain > 0.05] = 1
    split = 0.41 if kind != "I" else 0.8
    return strain, stress, broken, split


@pytest.mark.parametrize("kind", ["I", "II", "III"])
def test_classifier_returns_each_type(kind):
    strain, stress, broken, split = synthetic(kind)
    found, metrics = stretching.classify(strain, stress, broken, split)
    assert found == kind, metrics


def test_classifier_thresholds_decide():
    strain, stress, broken, split = synthetic("II")
    _, metrics = stretching.classify(strain, stress, broken, split)
    assert metrics["pre_peak"] > stretching.CLASSIFIER_DEFAULTS["pre_peak"]
    assert metrics["main_drop"] > 0.9
    # without the micro-crack criteria the same series is a single crack
    found, _ = stretching.classify(strain, stress, broken, split, {"pre_peak": 0.99, "noise": 9.0})
    assert found == "III"
    # demanding a larger drop than the series has turns it into dispersed cracking
    strain, stress, broken, split = synthetic("III")
    found, _ = stretching.classify(strain, stress, broken, split, {"main_drop": 1.0, "burst": 1.0})
    assert found == "III"  # the drop of III is the whole peak (1.0): not below 1.0
    found, _ = stretching.classify(strain, 0.5 + 0.5 * stress, broken, split, {"main_drop": 0.9})
    assert found == "I"
    assert stretching.classify(strain, stress, np.zeros_like(strain), split)[0] == "none"


def test_crack_clusters_connect_neighbouring_broken_bonds():
    # a chain 0-1-2-3-4-5-6 plus a cross bond 0-3
    bonds = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (0, 3)]
    broken = np.zeros(len(bonds), dtype=bool)
    assert stretching.crack_clusters(bonds, broken) == []
    broken[[0, 5]] = True  # 0-1 and 5-6: far apart
    assert stretching.crack_clusters(bonds, broken) == [1, 1]
    broken[1] = True  # 1-2 shares particle 1 with 0-1
    assert stretching.crack_clusters(bonds, broken) == [2, 1]
    # 4-5 breaks: it shares 5 with 5-6; 3-4 still intact joins nothing new
    broken[4] = True
    assert stretching.crack_clusters(bonds, broken) == [2, 2]
    # particles 2 and 3 were bonded (2-3 intact): the crack faces 1-2 and 3-4 are neighbours
    broken[:] = False
    broken[[1, 3]] = True
    assert stretching.crack_clusters(bonds, broken) == [2]
    labels = stretching.fragments(7, bonds, ~broken)
    # 3-4 broken cuts the chain: {0, 1, 2, 3} (held by 0-1, 2-3 and the cross bond 0-3) and {4, 5, 6}
    assert len(set(labels)) == 2 and len(set(labels[:4])) == 1 and len(set(labels[4:])) == 1
    broken[3] = False  # only 1-2 broken: the cross bond 0-3 keeps the chain in one piece
    assert len(set(stretching.fragments(7, bonds, ~broken))) == 1


def test_macro_young_fits_the_rising_part():
    strain = np.linspace(0, 0.5, 501)
    stress = np.where(strain < 0.4, 3e9 * strain, 0.0)
    young, r2, (e0, e1) = stretching.macro_young(strain, stress, (0.3, 0.8))
    assert young == pytest.approx(3e9, rel=1e-9)
    assert r2 == pytest.approx(1.0)
    assert e0 == pytest.approx(0.12, abs=1e-3) and e1 == pytest.approx(0.32, abs=1e-3)


# --- config ---------------------------------------------------------------------------------------

def base_config():
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        return yaml.safe_load(f)


def test_run_params_are_si():
    from plan import stretching as plan

    config = base_config()
    p = plan.run_params(config, "C_v5")
    assert p["normalK"] == 5000 and p["normalK_Pa"] == pytest.approx(5e9)
    assert p["shearK_Pa"] == pytest.approx(1e8)
    assert p["velocity"] == 5e-3 and p["calibration"] is False and p["rotations"] is False
    assert plan.run_params(config, "C_v1")["calibration"] is True  # calibration_velocity 1 mm/s


@pytest.mark.parametrize("key,value", [("break_distance", -0.5), ("dt_fraction", 1.5), ("velocities", []),
                                       ("viscosity", -1.0), ("max_strain_per_step", 0.5)])
def test_config_checks_name_the_key(key, value):
    config = base_config()
    validate_config(copy.deepcopy(config))
    config["stretching"][key] = value
    with pytest.raises(ConfigError) as err:
        validate_config(config)
    assert f"stretching.{key}" in str(err.value)


def test_config_rejects_unknown_stretching_key():
    config = base_config()
    config["stretching"]["breakDistance"] = 0.5
    with pytest.raises(ConfigError) as err:
        validate_config(config)
    assert "stretching" in str(err.value)


# --- the smoke plate through Snakemake ------------------------------------------------------------

@pytest.fixture(scope="module")
def stretching_smoke(tmp_path_factory):
    results = tmp_path_factory.mktemp("stretching_smoke") / "results"
    targets = [str(results / "tables" / f"stretching_{t}.csv") for t in TABLES + ["claims"]]
    snakemake("--cores", "2", *targets, "--configfile", "config/smoke.yaml", "--config", f"results_dir={results}")
    return results


def smoke_records(results):
    folder = results / "runs" / "stretching"
    return {p.stem: read_record(str(p)) for p in sorted(folder.glob("*.h5"))}


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_plates_split_and_get_a_crack_type(stretching_smoke):
    records = smoke_records(stretching_smoke)
    assert sorted(records) == ["A_v1", "A_v50", "G_v1", "G_v50"]
    for name, rec in records.items():
        s = rec.series
        assert rec.attrs["status"] == "ok", rec.attrs["stop_reason"]
        assert rec.attrs["rotations"] == 0
        assert s.connected.iloc[0] == 1.0
        if rec.params["calibration"]:  # 1 mm/s: stops once the stress fell below 20 % of its peak
            assert name.endswith("_v1")
            assert rec.attrs["stop_reason"].startswith("calibration"), rec.attrs["stop_reason"]
            assert s.stress.iloc[-1] < rec.params["calibration_drop_fraction"] * s.stress.max()
        else:  # the pulls run until no bond path links the clamps (or the stress stays ~0)
            assert rec.attrs["stop_reason"].startswith("split"), rec.attrs["stop_reason"]
            assert s.connected.iloc[-1] == 0.0 or "stress below" in rec.attrs["stop_reason"]
        assert 0 < s.bonds_broken.sum() == (rec.datasets["bond_break_time"] >= 0).sum()
        assert s.bonds_intact.iloc[-1] == rec.attrs["bonds_initial"] - s.bonds_broken.sum()
        # the stress rose and came down again after the peak: below half of it with kinematic clamps; ESyS's spring
        # clamps (engine_model esys) still drag the halves after the split, so the fall is slower
        k = int(s.stress.values.argmax())
        drop = 0.5 if rec.attrs.get("clamps", "kinematic") == "kinematic" else 0.9
        assert 0 < k < len(s) - 1 and s.stress.iloc[-1] < drop * s.stress.iloc[k]
        # the time step obeys the bounds it was checked against and the strain resolution
        bound = min(rec.attrs["dt_bound_eq21"], rec.attrs["dt_bound_pwave"], rec.attrs["dt_bound_network_nrot"])
        assert rec.attrs["dt"] <= rec.attrs["dt_fraction"] * bound * (1 + 1e-12)
        assert rec.attrs["dt"] <= rec.attrs["dt_resolution"] * (1 + 1e-12)
        kind, _ = stretching.classify(s.strain, s.stress, s.bonds_broken, rec.attrs["split_strain"])
        assert kind in ("I", "II", "III"), name
    # stiffer bonds, stronger plate: G (normalK 400 x A's) is at least 100 x stronger at 1 mm/s
    assert records["G_v1"].series.stress.max() > 100 * records["A_v1"].series.stress.max()


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_tables_claims_and_figures(stretching_smoke):
    t = stretching_smoke / "tables"
    young = pd.read_csv(t / "stretching_k_to_young.csv")
    assert list(young.model) == ["A", "G"]
    assert (young.E_GPa > 0).all() and list(young.E_study_GPa) == [1.57, 363.89]
    strength = pd.read_csv(t / "stretching_strength.csv")
    assert len(strength) == 4
    row = strength[(strength.model == "G") & (strength.velocity_mm_s == 50)].iloc[0]
    assert row.strength_study_MPa == 16302
    assert row.strength_MPa == pytest.approx(smoke_records(stretching_smoke)["G_v50"].series.stress.max() * 1e-6)
    cracks = pd.read_csv(t / "stretching_crack_types.csv")
    assert set(cracks.crack_type) <= {"I", "II", "III"}
    assert (cracks.crack_clusters >= 1).all()
    assert cracks.loc[(cracks.model == "A") & (cracks.velocity_mm_s == 50), "crack_type_study"].item() == "I"
    claims = pd.read_csv(t / "stretching_claims.csv")
    assert all(map(is_verdict, claims.verdict)) and len(claims) >= 7
    for name in FIGURES:
        path = stretching_smoke / "figures" / f"stretching_{name}.png"
        assert path.stat().st_size > 5000, path
