"""Positive and negative controls of every stretching claim (analysis/stretching_tables.claims): synthetic tables in
the format main() builds, where the claim is true (-> 'reproduced') and where it is false (-> not 'reproduced').
Pure Python, no YADE."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import stretching_tables as st
from analysis.uncertainty import COLUMNS, SeedScatter

REFERENCE = Path(__file__).resolve().parents[1] / "reference"
K = {"A": 500, "B": 1000, "C": 5000, "D": 10000, "E": 20000, "F": 100000, "G": 200000}
SPEEDS = (5, 10, 50)
QUANTITIES = ("strength_Pa", "strain_at_ek_peak", "strain_at_ep_peak", "max_ek_J", "max_ep_J")
CLAIMS = ["weakly dependent on k", "almost linear in velocity", "strong increase of strength", "type I cracking",
          "strain at the kinetic-energy peak", "max kinetic energy", "max potential energy about constant",
          "strain at the potential-energy peak", "max potential energy strongly"]


def scatter(rel=0.03):
    rows = [{"scene": "stretching", "case": case, "quantity": q, "seeds": "1 2 3", "values": "", "n": 3,
             "mean": 1.0, "sd": rel, "rel_sd": rel} for case in ("A_v5", "G_v5") for q in QUANTITIES]
    return SeedScatter.from_rows(rows)


def noise(n, seed=1, size=0.01):
    return 1.0 + size * np.random.default_rng(seed).uniform(-1, 1, n)


def world(true=True):
    """(strength, cracks) of 7 models x 3 velocities; true: every claim holds, false: every claim fails."""
    rows = [(m, k, v) for m, k in K.items() for v in SPEEDS]
    n = len(rows)
    e = noise(n)
    out = []
    for (m, k, v), f in zip(rows, e):
        if true:
            strength = 150.0 * v * (1.0 if k <= 5000 else k / 20000) * f
            ek, ep = 1e-3 * v * f, 1e-5 * k * f
            s_ek, s_ep = 0.3 * f, 0.25 * f
            crack = "I" if m in ("A", "B") or v == 50 else "II"
        else:
            strength = 0.5 * k * f if k <= 5000 else 3000.0 * f   # A-C: strong in k, flat in v; E-G: flat in k
            ek, ep = 1e-5 * v ** 2 * f, 1e-3 * v * f                # Ek quadratic, Ep grows with v, flat in k
            s_ek, s_ep = 0.01 * v * f, 0.02 * v * f                 # strains grow with velocity
            crack = "I"                                             # type I everywhere: no mark of a group
        out.append({"engine_model": "esys", "model": m, "normalK": float(k), "velocity_mm_s": float(v),
                    "strength_MPa": strength, "strain_at_ek_peak": s_ek, "strain_at_ep_peak": s_ep, "max_ek_J": ek,
                    "max_ep_J": ep, "status": "ok", "study_twin": True, "crack_type": crack})
    frame = pd.DataFrame(out)
    study_young, study_strength, study_types = st.study_tables(REFERENCE)
    match = ["yes" if c == study_types.loc[int(v), m] else "no" for m, v, c in
             zip(frame.model, frame.velocity_mm_s, frame.crack_type)]
    cracks = frame[["engine_model", "model", "normalK", "velocity_mm_s", "crack_type", "status"]].assign(match=match)
    return frame, cracks, study_strength, study_types


def verdicts(strength, cracks, study_strength, study_types, sc):
    table = st.claims(strength, cracks, pd.DataFrame(), study_strength, study_types, sc)
    assert len(table) == len(CLAIMS)
    out = {}
    for key in CLAIMS:
        hit = table[table.claim.str.contains(key, regex=False)]
        assert len(hit) == 1, key
        out[key] = hit.iloc[0]
    return out


_CACHE = {}


def controls(true):
    if true not in _CACHE:
        _CACHE[true] = verdicts(*world(true), scatter())
    return _CACHE[true]


@pytest.mark.parametrize("claim", CLAIMS)
def test_positive_control(claim):
    row = controls(True)[claim]
    assert row.verdict == "reproduced", (claim, row.ours, row.verdict)
    assert row.uncertainty and row.test and row.range_ours


@pytest.mark.parametrize("claim", CLAIMS)
def test_negative_control(claim):
    row = controls(False)[claim]
    assert row.verdict == "not reproduced", (claim, row.ours, row.verdict)


def test_shuffled_crack_labels_are_not_reproduced():
    strength, cracks, study_strength, study_types = world(True)
    cracks = cracks.assign(crack_type=np.random.default_rng(3).permutation(cracks.crack_type.to_numpy()))
    row = verdicts(strength, cracks, study_strength, study_types, scatter())["type I cracking"]
    assert row.verdict != "reproduced", row.ours


def test_study_table_passes_its_own_type_i_test():
    row = controls(True)["type I cracking"]
    assert "the test passes on the study's own table" in row.study


def test_large_seed_scatter_leaves_independence_undecided():
    """A seed band larger than the tolerance cannot show independence: undecided, not reproduced."""
    row = verdicts(*world(True), scatter(rel=0.15))["strain at the kinetic-energy peak"]
    assert row.verdict.startswith("undecided"), row.verdict


def test_without_scatter_every_row_says_so():
    for row in verdicts(*world(True), None).values():
        assert row.verdict in {"reproduced", "partly reproduced", "not reproduced", "not testable here"} \
            or row.verdict.startswith(("undecided (", "not applicable ("))
        assert "no seed scatter" in row.uncertainty or "not measured" in row.uncertainty


def test_scatter_option_missing_file_is_empty(tmp_path):
    assert len(SeedScatter.from_csv(str(tmp_path / "absent.csv"))) == 0
    assert list(SeedScatter.from_rows([]).frame.columns) == COLUMNS
