"""Positive and negative controls of every calving claim (analysis/claims/calving.py): synthetic receiver
metrics and scenario summaries in the format calving_tables.load() builds, where the claim is true (-> 'reproduced')
and where it is false (-> not 'reproduced'); the ladder's resolution error widens the bands. Every claim is a Claim
whose Decision re-judges to its verdict (Claim checks it on construction). Pure Python, no YADE."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import calving, calving_tables as ct
from analysis.claims import calving as cc, power, record
from analysis.uncertainty import SeedScatter

pytestmark = []  # needs neither an engine nor Snakemake

TABLE14 = pd.read_csv(Path(__file__).resolve().parents[1] / "reference" / "table14_calving_water_receivers.csv")
G = 9.81
TF = calving.time_factor(G)
CLAIMS = ["acceleration decreases with distance", "on the volume", "on the height", "arrives later",
          "Deep receivers", "Ice receivers start", "Ice signals depend neither", "breaks off under its own weight",
          "main body does not collapse", "breaks into pieces", "Contact time"]
UP_DOWN = (1.0, 3.0, 1.0)


def ladder(peak_error, impact_error):
    rows = []
    for output, err, ref in (("R1_peak_acceleration_m_s2", peak_error, 3000.0), ("impact_time_s", impact_error, 1.0),
                             ("fall_time_s", impact_error, 0.9)):
        rows += [{"scene": "calving", "output": output, "rung": "r1_dt0.5_v1", "role": "default config",
                  "value": ref * (1 + err), "reference": ref, "relative_error": err},
                 {"scene": "calving", "output": output, "rung": "r0.8_dt0.25_v1", "role": "reference (finest)",
                  "value": ref, "reference": ref, "relative_error": 0.0}]
    return pd.DataFrame(rows)


def scatter(rel=0.02):
    rows = [{"scene": "calving", "case": "h5_L10", "quantity": q, "seeds": "1 2 3", "values": "", "n": 3,
             "mean": 1.0, "sd": rel * scale, "rel_sd": rel}
            for q, scale in [(f"{m}_{r}_peak_abs", 1.0) for m in ("water", "ice") for r in ("R1", "R2", "R3", "R4",
                                                                                          "R5", "R6")]
            + [(f"water_R{i}_peak_after_trigger", 0.0) for i in range(1, 7)]
            + [(f"ice_R{i}_onset_after_trigger", 0.0) for i in range(1, 5)]
            + [("t_impact", 1.0), ("main_body_kept_fraction", 1.0), ("largest_fragment_share", 0.3)]]
    return SeedScatter.from_rows(rows)


def world(true=True, ordered_surface=None):
    """(metrics, summaries) of 9 scenarios (3, 5, 10 m x overhangs 9-11 m); true: every claim holds, false: every
    claim fails (ordered_surface: keep the surface arrival order, so that the deep receivers' lag can be judged)."""
    summaries, metrics = [], []
    for ih, h in enumerate((3, 5, 10)):
        for il, overhang in enumerate((9, 10, 11)):
            scen, volume = f"h{h}_L{overhang}", 20.0 * overhang
            t_ff = math.sqrt(2 * h / G)
            delay = (ct.STUDY_CONTACT_S[h] - calving.study_free_fall(h)) / TF if true else 0.0
            t_impact = t_ff + delay
            summaries.append({
                "scenario": scen, "engine_model": "esys", "height_m": h, "overhang_m": overhang, "volume_m3": volume,
                "status": "ok", "stop_reason": "end", "t_crack": 0.02, "t_detach": 0.01, "t_impact": t_impact,
                "t_free_fall": t_ff, "gravity": G, "detached": true, "main_body_kept_fraction": 0.99 if true else 0.5,
                "main_body_max_drop_m": 0.1, "falling_particles": 900, "falling_fragments_ge3": 6 if true else 1,
                "largest_fragment_share": 0.3 if true else 0.97, "falling_bonds": 1200, "falling_bonds_broken": 900,
                "bonds_initial": 5000, "bonds_broken_final": 1000, "particles": 3200, "steps": 50000,
                "wall_seconds": 100.0, "dt": 1e-4, "sample_interval_s": 0.005, "main_body_margin_m": 2.0})
            # peaks: up and down over volume and height (true) or growing with both (false)
            level = UP_DOWN[il] * UP_DOWN[ih] if true else 3.0 ** il * 3.0 ** ih
            surface = (9.0, 3.0, 1.0) if true else (1.0, 3.0, 9.0)
            times = (0.05, 0.6, 1.2) if (true if ordered_surface is None else ordered_surface) else (1.2, 0.6, 0.05)
            deep_t = 0.1 if true else 1.2
            for k, r in enumerate(("R1", "R2", "R3", "R4", "R5", "R6")):
                peak = 1000.0 * level * (surface[k] if k < 3 else 0.5)
                t = times[k] if k < 3 else deep_t
                metrics.append({"medium": "water", "receiver": r, "depth_or_height": 0.5 if k < 3 else 16.0,
                                "distance_m": (2.5, 10.0, 25.0)[k % 3], "peak_abs": peak, "peak_time": t_impact + t,
                                "peak_after_trigger": t, "onset_after_trigger": 0.0})
            ice_peak = (1.0, 3.0, 1.0, 3.0) if true else (8.0, 4.0, 2.0, 1.0)
            onset = (0.005, 0.25, 0.5, 0.8) if true else (0.005, 0.005, 0.005, 0.005)
            for k, r in enumerate(("R1", "R2", "R3", "R4")):
                metrics.append({"medium": "ice", "receiver": r, "depth_or_height": 5.0,
                                "distance_m": (1.6, 8.1, 16.1, 25.7)[k],
                                "peak_abs": 1000.0 * ice_peak[k] * (UP_DOWN[il] if true else 3.0 ** -il),
                                "peak_time": 0.7, "peak_after_trigger": 0.7, "onset_after_trigger": onset[k]})
            for m in metrics[-10:]:
                m.update({"scenario": scen, "height_m": h, "overhang_m": overhang, "volume_m3": volume, "status": "ok",
                          "t_impact": t_impact, "gravity": G})
    return pd.DataFrame(metrics), pd.DataFrame(summaries)


def claim_list(true, sc, lad, **kw):
    metrics, summaries = world(true, **kw)
    return cc.claims(metrics, summaries, TABLE14, "results/figures", sc, lad)


def verdicts(true, sc, lad, **kw):
    """{key of CLAIMS: the claim's row (record.COLUMNS)}."""
    table = record.frame(claim_list(true, sc, lad, **kw))
    assert len(table) == len(CLAIMS)
    out = {}
    for key in CLAIMS:
        hit = table[table.claim.str.contains(key, regex=False)]
        assert len(hit) == 1, key
        out[key] = hit.iloc[0]
    return out


WORLDS = {"positive": (True, {}), "negative": (False, {}),
          "negative, surface ordered": (False, {"ordered_surface": True})}
DESIGNS = {"ladder 5 %, 2 %": (scatter(), ladder(0.05, 0.02)), "ladder 60 %, 2 %": (scatter(), ladder(0.6, 0.02)),
           "ladder 26 %, 21 %": (scatter(), ladder(0.26, 0.21)), "no scatter, no ladder": (None, None)}


@pytest.mark.parametrize("claim", CLAIMS)
def test_positive_control(claim):
    row = verdicts(True, scatter(), ladder(0.05, 0.02))[claim]
    assert row.verdict == "reproduced", (claim, row.ours, row.verdict)
    assert row.uncertainty and row.test and row.range_ours


@pytest.mark.parametrize("claim", CLAIMS)
def test_negative_control(claim):
    kw = {"ordered_surface": True} if claim == "Deep receivers" else {}
    row = verdicts(False, scatter(), ladder(0.05, 0.02), **kw)[claim]
    assert row.verdict == "not reproduced", (claim, row.ours, row.verdict)


def test_ladder_error_of_the_default_rung_leaves_contact_time_undecided():
    """The ladder's 21 % error of the impact time (default rung against the finest) is about 9 study-s: it holds
    the study's 9-11 s break-off delay and zero alike."""
    row = verdicts(True, scatter(), ladder(0.26, 0.21))["Contact time"]
    assert row.verdict.startswith("undecided"), row.ours
    assert "engine_model yade, not these runs' model" in row.uncertainty  # a table without the column: YADE's


def test_large_peak_error_makes_peak_orders_undecided():
    rows = verdicts(True, scatter(), ladder(0.6, 0.02))
    for key in ("on the volume", "Ice signals depend neither"):
        assert rows[key].verdict.startswith("undecided"), (key, rows[key].ours)


def test_without_ladder_the_uncertainty_says_so():
    rows = verdicts(True, None, None)
    assert cc.NO_LADDER in rows["Contact time"].uncertainty
    assert cc.NO_LADDER in rows["acceleration decreases with distance"].uncertainty


def test_read_ladder_absent_and_present(tmp_path):
    assert ct.read_ladder(None) is None and ct.read_ladder(str(tmp_path / "absent.csv")) is None
    frame = pd.concat([ladder(0.1, 0.1), ladder(0.1, 0.1).assign(scene="brazilian")])
    frame.to_csv(tmp_path / "e.csv", index=False)
    got = ct.read_ladder(str(tmp_path / "e.csv"))
    assert set(got.scene) == {"calving"}
    rel, text, short = cc.ladder_error(got, "impact_time_s")
    assert rel == pytest.approx(0.1) and "10 %" in text and "10 %" in short


def test_one_scenario_is_not_enough_to_reject_a_random_order():
    metrics, summaries = world(True)
    keep = "h5_L10"
    table = record.frame(cc.claims(metrics[metrics.scenario == keep], summaries[summaries.scenario == keep], TABLE14,
                                   "results/figures", scatter(), ladder(0.05, 0.02)))
    row = table[table.claim.str.contains("acceleration decreases with distance")].iloc[0]
    assert row.verdict.startswith("undecided"), row.verdict


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("world_", WORLDS)
def test_claims_are_records_with_their_rule(world_, design):
    """Every claim of the controls (each built as a Claim: its Decision's rule gives its verdict on today's numbers)
    has a unique short id, a short uncertainty and study summary, a Decision whose rule recounts the verdict from
    the values and bands, and an undecided one has bands that more seeds shrink (basis 'seeds' or 'points')."""
    true, kw = WORLDS[world_]
    got = claim_list(true, *DESIGNS[design], **kw)
    ids = [c.id for c in got]
    assert len(set(ids)) == len(ids) == len(CLAIMS)
    for c in got:
        assert c.scene == "calving" and len(c.id) <= 32 and c.id == c.id.lower(), c.id
        assert 0 < len(c.summary_study) <= 60 and 0 < len(c.uncertainty) <= 160, (c.id, c.uncertainty)
        d = c.decision
        assert d is not None, c.id
        assert d.verdict() == c.verdict
        assert d.judge(d.values, d.bands) == c.verdict
        assert d.cases and set(d.cases) <= {f"h{h}_L{o}" for h in (3, 5, 10) for o in (9, 10, 11)}, (c.id, d.cases)
        assert len(d.floors) == len(d.values) and np.all(d.floors <= d.bands)
        if record.is_undecided(c.verdict):
            assert d.basis in ("seeds", "points"), c.id


def test_judges_recount_from_other_bands():
    """The per-scenario claims recount: zero bands decide every step on the values alone (the overlap counts
    vanish), huge bands make every order claim undecided; the power analysis runs the rules on drawn values."""
    got = {c.id: c for c in claim_list(True, scatter(), ladder(0.6, 0.02))}
    d = got["no_water_trend_on_volume"].decision
    assert record.is_undecided(d.verdict())
    assert d.verdict(bands=np.zeros_like(d.bands)) == "reproduced"
    d = got["surface_peak_falls_with_distance"].decision
    assert d.verdict(bands=np.zeros_like(d.bands)) == "reproduced"
    assert d.verdict(bands=1e9 * np.ones_like(d.bands)) == "undecided (the bands overlap in 9 of 9 scenarios)"
    for c in got.values():
        if c.decision.basis == "seeds":
            assert 0.0 <= power.power(c.decision, 4, draws=20) <= 1.0


def test_ladder_error_is_the_floor_of_the_peak_bands():
    """The ladder's relative error of R1's peak is the part of each peak band more seeds do not shrink; one sampling
    interval is that of each receiver time's band; the impact's ladder error that of the contact-time bands."""
    got = {c.id: c.decision for c in claim_list(True, scatter(), ladder(0.05, 0.02))}
    d = got["surface_peak_falls_with_distance"]
    assert d.floors == pytest.approx(0.05 * np.abs(d.values))
    assert np.all(d.bands > d.floors)  # + 2 x the seed sd
    d = got["arrival_later_with_distance"]
    assert d.floors == pytest.approx(np.full(len(d.values), 0.005))
    d = got["contact_is_free_fall_plus_delay"]
    assert np.all(d.floors > 0) and np.all(d.floors < d.bands)


def test_not_applicable_without_a_study_height():
    metrics, summaries = world(True)
    shift = {3: 3.5, 5: 5.5, 10: 10.5}
    metrics, summaries = metrics.assign(height_m=metrics.height_m.map(shift)), summaries.assign(
        height_m=summaries.height_m.map(shift))
    got = {c.id: c for c in cc.claims(metrics, summaries, TABLE14, "results/figures", scatter(), ladder(0.05, 0.02))}
    contact = got["contact_is_free_fall_plus_delay"]
    assert contact.verdict == cc.NO_STUDY_HEIGHT and contact.decision is None


def test_no_stable_scenario_is_not_testable():
    metrics, summaries = world(True)
    got = cc.claims(metrics.assign(status="unstable"), summaries.assign(status="unstable"), TABLE14,
                    "results/figures", scatter(), ladder(0.05, 0.02))
    assert "contact_is_free_fall_plus_delay" not in [c.id for c in got]  # no stable run: no contact row (as before)
    assert all(c.verdict == "not testable here" for c in got), [(c.id, c.verdict) for c in got]
