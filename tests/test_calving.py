"""Glacier calving (study Chapter 5): the receivers' free-fall check, the study-unit map, the config
checks and the smoke scene (config/smoke.yaml: the default scene scaled by 1/5, one scenario, GenGeo 3-D blocks of
342 ice and 374 water spheres) run by Snakemake with the real YADE into a temporary results directory.
"""
import math
import os
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, default_config, run_yade_json

sys.path.insert(0, ROOT)
from analysis import calving, calving_tables  # noqa: E402
from plan.checks import ConfigError, validate_config  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.claims.record import is_verdict  # noqa: E402
from yade_scripts.calving_scene import receiver_target, stop_reason  # noqa: E402

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

TARGETS = ["tables/calving_receivers.csv", "tables/calving_receivers.md", "tables/calving_impact.csv",
           "tables/calving_claims.csv"]


@pytest.mark.engine
@pytest.mark.parametrize("rate_hz", [200.0, 1000.0])
def test_receiver_on_free_falling_particle_reads_g(rate_hz):
    r = run_yade_json("yade_scripts/calving_free_fall.py", rate_hz, 9.4e-5, 1)
    ay, ax, az = np.array(r["probe_ay"]), np.array(r["probe_ax"]), np.array(r["probe_az"])
    assert len(ay) == 50 and r["members"] == 1
    # every sample, not only the mean, reads -g within 1 %
    assert np.all(np.abs(ay / -r["g"] - 1.0) < 0.01), ay
    assert np.all(np.abs(ax) < 1e-9) and np.all(np.abs(az) < 1e-9)
    # samples come at the fixed interval (steps x dt), and the particle really fell: y = y0 - g t^2 / 2
    assert r["interval"] == pytest.approx(r["steps_per_sample"] * 9.4e-5, rel=1e-12)
    assert abs(r["interval"] - 1.0 / rate_hz) <= 0.5 * 9.4e-5  # the nearest whole number of steps
    t = np.arange(1, 51) * r["interval"]
    assert np.allclose(r["probe_y"], 100.0 - 0.5 * r["g"] * t ** 2, atol=2e-3)
    assert r["vy_final"] == pytest.approx(-r["g"] * t[-1], rel=1e-6)


@pytest.mark.engine
def test_neighbourhood_receiver_on_free_falling_group_reads_g():
    # 27 spheres of unequal mass pushing each other apart while they fall: the group's mass-weighted mean reads -g
    r = run_yade_json("yade_scripts/calving_free_fall.py", 200.0, 9.4e-5, 3)
    assert r["members"] == 27 and r["contacts"] > 0
    ay = np.array(r["probe_ay"])
    assert np.all(np.abs(ay / -r["g"] - 1.0) < 0.01), ay
    assert np.all(np.abs(r["probe_ax"]) < 0.01 * r["g"]) and np.all(np.abs(r["probe_az"]) < 0.01 * r["g"])
    # negative control: one member, pushed by its neighbours, does not read -g (so the check can fail)
    member = np.array(r["member_ay"])
    assert np.max(np.abs(member / -r["g"] - 1.0)) > 0.5


def test_study_unit_map():
    # the study's scripts: lengths in mm and gravity 9.81 in those units, i.e. g / 1000
    assert calving.time_factor(9.81) == pytest.approx(math.sqrt(1000.0), rel=1e-12)
    assert calving.to_study_acceleration(9.81, 9.81) == pytest.approx(9.81e-3, rel=1e-12)
    # free fall under g/1000 from 3, 5 and 10 m, against the study's contact times 36, 41, 55 s
    assert [round(calving.study_free_fall(h), 1) for h in (3, 5, 10)] == [24.7, 31.9, 45.2]
    assert calving.parse_window("37-50") == (37.0, 50.0)
    assert calving.parse_window("60") == (60.0, 60.0)
    assert all(math.isnan(v) for v in calving.parse_window("X"))
    assert calving.monotonic([1, 2, 3]) == "increasing"
    assert calving.monotonic([3, 2, 1]) == "decreasing"
    assert calving.monotonic([1, 3, 2]) == "neither"


def merged_config(**changes):
    return default_config(calving=changes)


def test_config_checks_name_the_key():
    validate_config(merged_config())
    with pytest.raises(ConfigError, match=r"'calving.dt_fraction': 1.5 gives dt = .* above the stability bound .*allowed range \(0, 1\]"):
        validate_config(merged_config(dt_fraction=1.5))
    config = merged_config()
    config["calving"]["ice"]["poisson"] = 0.7
    with pytest.raises(ConfigError, match=r"'calving.ice.poisson': 0.7 is outside the allowed range \(-1, 0.5\]"):
        validate_config(config)
    config = merged_config()
    config["calving"]["receivers"]["water"][0]["depth"] = -1.0
    with pytest.raises(ConfigError, match=r"'calving.receivers.water.0.depth': -1.0 is outside the allowed range"):
        validate_config(config)
    config = merged_config()
    config["calving"]["receivers"]["water"][3]["depth"] = 18.0  # R4 with both levels
    with pytest.raises(ConfigError, match=r"'calving.receivers.water.3': give exactly one of depth .* and above_bottom"):
        validate_config(config)
    config = merged_config()
    config["calving"]["receivers"]["water"][3]["above_bottom"] = 20.0
    with pytest.raises(ConfigError, match=r"'calving.receivers.water.3.above_bottom': 20.0 is outside the allowed "
                                          r"range \[0, 20.0\) \(the water block is 20.0 m high\)"):
        validate_config(config)
    config = merged_config()
    del config["calving"]["after_impact_s"]
    with pytest.raises(ConfigError, match=r"'calving.after_impact_s' is missing"):
        validate_config(config)
    with pytest.raises(ConfigError, match=r"config key 'calving': Additional properties are not allowed "
                                          r"\('sample_every' was unexpected\)"):
        validate_config(merged_config(sample_every=10))


def test_deep_receiver_stands_in_the_water_whatever_its_surface():
    """A deep receiver given by its depth below the surface ends up under the bottom of a tank that settled low (the
    3-D tank settles to y = -3.4 m): the scene refuses it, naming the entry; from the bottom it stands in the water."""
    deep = {"name": "R4", "x": -10.0, "depth": 18.0}
    with pytest.raises(ValueError, match=r"calving.receivers.water R4: depth 18.0 m puts its point at y = -21.40 m, "
                                         r"outside the settled water .*allowed: depth in \[0, 16.60\) m"):
        receiver_target(deep, "water", surface_y=-3.4, bottom_y=-20.0, ledge_y=1.6, z=1.0)
    assert receiver_target(deep, "water", surface_y=0.0, bottom_y=-20.0, ledge_y=5.0, z=1.0) == (-10.0, -18.0, 1.0)
    from_bottom = {"name": "R4", "x": -10.0, "above_bottom": 2.0}
    for surface_y in (-3.4, 0.0):
        assert receiver_target(from_bottom, "water", surface_y, -20.0, surface_y + 5.0, 1.0) == (-10.0, -18.0, 1.0)
    assert receiver_target({"name": "R1", "x": -3.0, "height": 5.0}, "ice", -3.4, -20.0, 1.6, 1.0) == (-3.0, 6.6, 1.0)
    # the default config's deep receivers are given from the bottom
    assert all("above_bottom" in r for r in merged_config()["calving"]["receivers"]["water"] if r["name"] in calving_tables.DEEP)


def test_stop_rule_both_engines_share():
    """The stop rule of both engines' scenes (yade_scripts/calving_scene.py): each reason fires at its own condition."""
    p = {"speed_cap_factor": 3.0, "after_impact_s": 3.0, "detach_timeout_s": 2.0, "max_time_s": 10.0}
    nan = float("nan")
    before = {"t_detach": nan, "t_impact": nan}
    after = {"t_detach": 0.3, "t_impact": 1.0}
    keys = ("time", "vmax")
    assert stop_reason({"time": 1.0, "vmax": 5.0}, keys, before, p, v_cap=30.0) is None
    assert stop_reason({"time": 1.0, "vmax": nan}, keys, before, p, 30.0) == "unstable: NaN in the record"
    assert stop_reason({"time": 1.0, "vmax": 31.0}, keys, before, p, 30.0).startswith("unstable: particle speed")
    assert stop_reason({"time": 2.0, "vmax": 5.0}, keys, before, p, 30.0).startswith("no break-off")
    assert stop_reason({"time": 3.9, "vmax": 5.0}, keys, after, p, 30.0) is None
    assert stop_reason({"time": 4.0, "vmax": 5.0}, keys, after, p, 30.0) == "end: 3.0 s after impact"
    assert stop_reason({"time": 10.0, "vmax": 5.0}, keys, {"t_detach": 0.3, "t_impact": nan}, p, 30.0) == "time cap 10.0 s"


@pytest.fixture(scope="module")
def calving_smoke(smoke_results):
    """The smoke study's results dir: conftest's session fixture runs every scene of config/smoke.yaml once."""
    missing = [t for t in TARGETS if not (smoke_results / t).exists()]
    assert not missing, f"the smoke study did not make {missing}"
    return smoke_results


def smoke_record(results):
    runs = sorted((results / "runs" / "calving").glob("*.h5"))
    assert [p.stem for p in runs] == ["h1_L2"]
    return read_record(str(runs[0]))


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_water_settled(calving_smoke):
    settled = list((calving_smoke / "packings").glob("calving_water_settled_*.h5"))
    assert len(settled) == 1
    rec = read_record(str(settled[0]))
    assert rec.attrs["status"] == "ok", rec.attrs["stop_reason"]
    assert rec.attrs["kinetic_over_mgH_final"] < rec.params["kinetic_tolerance"]
    # the packing was grown up to y = 0; under gravity it settles below, and its surface is nearly flat
    assert rec.attrs["surface_y"] < 0.0
    assert rec.attrs["surface_y_max"] - rec.attrs["surface_y_min"] < 4 * rec.attrs["rmax"]


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_block_breaks_off_and_receivers_record(calving_smoke):
    rec = smoke_record(calving_smoke)
    a, s = rec.attrs, rec.series
    assert a["status"] == "ok", a["stop_reason"]
    assert a["stop_reason"].startswith("end:"), a["stop_reason"]
    assert a["detached"] and a["falling_particles"] > 0
    # the study's design goals at the smoke's cohesion: the main body stands, the block breaks into pieces
    assert a["main_body_kept_fraction"] >= 0.95, a["main_body_kept_fraction"]
    assert a["falling_fragments_ge3"] >= 2 or a["largest_fragment_share"] < 0.8  # the claim's rule (analysis/claims/calving.py)
    assert 0.0 <= a["t_crack"] < a["t_impact"]
    # the block cannot reach the water faster than free fall from the fall height
    assert a["t_impact"] > a["t_free_fall"]
    assert s.time.iloc[-1] >= a["t_impact"] + rec.params["after_impact_s"] - a["sample_interval_s"]
    assert a["bonds_broken_final"] > 0
    assert np.all(np.diff(s.bonds_broken.to_numpy()) >= 0)
    # all ten receivers, sampled at one fixed interval (not every step) from the release on
    receivers = a["receivers"]
    assert sorted((r["medium"], r["name"]) for r in receivers) == sorted(
        [("water", f"R{k}") for k in range(1, 7)] + [("ice", f"R{k}") for k in range(1, 5)])
    assert a["sample_steps"] > 1
    assert a["sample_interval_s"] == pytest.approx(a["sample_steps"] * a["dt"], rel=1e-12)
    assert np.allclose(np.diff(s.time.to_numpy()), a["sample_interval_s"], rtol=1e-6)
    for r in receivers:
        key = f"{r['medium']}_{r['name']}"
        for q in ("ax", "ay", "az", "x", "y", "z"):
            assert np.all(np.isfinite(s[f"{key}_{q}"])), key + q
        # a neighbourhood: the particles within the stated radius, their mass centre near the receiver's place
        assert r["members"] >= 2 and r["radius_m"] == rec.params["receivers"]["radius_m"]
        assert r["distance_to_target"] < r["radius_m"]
    assert a["planar"].startswith("no")  # 3-D blocks: the particles move out of the plane too
    assert np.any(s["water_R1_az"] != 0.0)
    # R1, at the surface near the impact, sees the impact far above its noise while nothing can have reached the
    # water yet (free fall from the ledge): loose spheres of the main body's edge (GenGeo's clusters never bonded to
    # the block, no part of the falling block whose first contact is t_impact) may reach it before the block does
    t, ax, ay, az = calving.receiver_series(rec, "water", "R1")
    mag = np.sqrt(ax ** 2 + ay ** 2 + az ** 2)
    assert mag[t > a["t_impact"]].max() > 10 * mag[t < a["t_free_fall"] - 0.02].max()
    # snapshots before release, at first contact and at the end, one row per particle
    for k in ("snapshot_release", "snapshot_impact", "snapshot_end"):
        assert rec.datasets[k].shape == (a["particles"], 4)
    # the time step obeys every bound it was checked against
    bound = min(a["dt_bound_eq21"], a["dt_bound_pwave"], a["dt_bound_network"])
    assert a["dt"] <= bound * (1 + 1e-12)


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_tables_have_their_rows(calving_smoke):
    rec = smoke_record(calving_smoke)
    table = pd.read_csv(calving_smoke / "tables" / "calving_receivers.csv")
    assert len(table) == 10
    assert set(table.medium) == {"water", "ice"}
    for column in ("acc_min_mm_s2", "acc_max_mm_s2", "main_event_start_s", "main_event_end_s", "impact_s",
                   "study_acc_min_mm_s2", "study_acc_max_mm_s2", "acc_min_in_study_units_mm_s2"):
        assert column in table.columns
    assert np.all(table.acc_min_mm_s2 < 0) and np.all(table.acc_max_mm_s2 > 0)
    assert np.all(table.main_event_start_s <= table.main_event_end_s)
    assert table.impact_s.iloc[0] == pytest.approx(rec.attrs["t_impact"], rel=1e-3)  # CSV keeps 4 digits
    # mm/s2 in the table, m/s2 in the record
    t, ax, ay, az = calving.receiver_series(rec, "water", "R1")
    r1 = table[(table.medium == "water") & (table.receiver == "R1")].iloc[0]
    assert r1.acc_max_mm_s2 == pytest.approx(1e3 * max(ax.max(), ay.max(), az.max()), rel=1e-3)
    impact = pd.read_csv(calving_smoke / "tables" / "calving_impact.csv")
    assert len(impact) == 1
    assert impact.t_free_fall_s.iloc[0] == pytest.approx(math.sqrt(2 * 1.0 / 9.81), rel=1e-3)
    claims = pd.read_csv(calving_smoke / "tables" / "calving_claims.csv")
    assert len(claims) >= 10
    # the smoke's 1 m fall is none of the study's heights (3, 5, 10 m): the contact-time claim has nothing to
    # compare with; every other claim keeps the four verdicts
    contact = claims.claim.str.startswith("Contact time")
    assert claims.verdict[contact].tolist() == ["not applicable (no fall height of the study's: 3, 5, 10 m)"]
    assert all(map(is_verdict, claims.verdict[~contact]))
    assert (calving_smoke / "tables" / "calving_receivers.md").read_text().count("\n") >= 12
    for name in ("seismograms_h1_L2", "snapshots_h1_L2", "surface_attenuation", "impact_times", "onset_times"):
        assert (calving_smoke / "figures" / f"calving_{name}.png").stat().st_size > 10000
