"""Positive and negative controls of every calving claim (analysis/calving_tables.claims): synthetic receiver
metrics and scenario summaries in the format load() builds, where the claim is true (-> 'reproduced') and where it
is false (-> not 'reproduced'); the ladder's resolution error widens the bands. Pure Python, no YADE."""
import math
from pathlib import Path

import pandas as pd
import pytest

from analysis import calving, calving_tables as ct
from analysis.uncertainty import SeedScatter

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


def verdicts(true, sc, lad, **kw):
    metrics, summaries = world(true, **kw)
    table = ct.claims(metrics, summaries, TABLE14, "results/figures", sc, lad)
    assert len(table) == len(CLAIMS)
    out = {}
    for key in CLAIMS:
        hit = table[table.claim.str.contains(key, regex=False)]
        assert len(hit) == 1, key
        out[key] = hit.iloc[0]
    return out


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
    assert ct.NO_LADDER in rows["Contact time"].uncertainty
    assert ct.NO_LADDER in rows["acceleration decreases with distance"].uncertainty


def test_read_ladder_absent_and_present(tmp_path):
    assert ct.read_ladder(None) is None and ct.read_ladder(str(tmp_path / "absent.csv")) is None
    frame = pd.concat([ladder(0.1, 0.1), ladder(0.1, 0.1).assign(scene="brazilian")])
    frame.to_csv(tmp_path / "e.csv", index=False)
    got = ct.read_ladder(str(tmp_path / "e.csv"))
    assert set(got.scene) == {"calving"}
    rel, text = ct.ladder_error(got, "impact_time_s")
    assert rel == pytest.approx(0.1) and "10 %" in text


def test_one_scenario_is_not_enough_to_reject_a_random_order():
    metrics, summaries = world(True)
    keep = "h5_L10"
    table = ct.claims(metrics[metrics.scenario == keep], summaries[summaries.scenario == keep], TABLE14,
                      "results/figures", scatter(), ladder(0.05, 0.02))
    row = table[table.claim.str.contains("acceleration decreases with distance")].iloc[0]
    assert row.verdict.startswith("undecided"), row.verdict
