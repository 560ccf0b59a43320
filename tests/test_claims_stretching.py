"""Positive and negative controls of every stretching claim (analysis/claims/stretching.py): synthetic tables in the
format analysis/stretching_tables.main() builds, where the claim is true (-> 'reproduced') and where it is false
(-> not 'reproduced'); and the claims' records: unique ids, decisions that re-judge to the verdict, undecided claims
with a band that more seeds or points would narrow. Pure Python, no YADE."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import stretching_tables as st
from analysis.claims import record
from analysis.claims import stretching as sc_claims
from analysis.uncertainty import COLUMNS, SeedScatter

pytestmark = []  # needs neither an engine nor Snakemake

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


def claim_list(strength, cracks, study_strength, study_types, sc):
    return sc_claims.claims(strength, cracks, pd.DataFrame(), study_strength, study_types, sc)


def verdicts(strength, cracks, study_strength, study_types, sc):
    table = record.frame(claim_list(strength, cracks, study_strength, study_types, sc))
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


# --- the claims as records (analysis/claims/record.py) ------------------------------------------------------------

def shuffled_world():
    strength, cracks, study_strength, study_types = world(True)
    return strength, cracks.assign(crack_type=np.random.default_rng(3).permutation(cracks.crack_type.to_numpy())), \
        study_strength, study_types


def untwinned_world():
    strength, cracks, study_strength, study_types = world(True)
    return strength.assign(study_twin=False), cracks, study_strength, study_types


WORLDS = {"true": lambda: (*world(True), scatter()), "false": lambda: (*world(False), scatter()),
          "wide seeds": lambda: (*world(True), scatter(rel=0.15)), "no scatter": lambda: (*world(True), None),
          "shuffled": lambda: (*shuffled_world(), scatter()), "no twins": lambda: (*untwinned_world(), scatter())}


@pytest.fixture(scope="module")
def every_world():
    """Building the claims checks each decision's rule against its verdict (Claim.__post_init__)."""
    return {name: claim_list(*make()) for name, make in WORLDS.items()}


def test_ids_unique_short_and_stable(every_world):
    ids = [c.id for c in every_world["true"]]
    assert len(set(ids)) == len(ids) == len(CLAIMS)
    assert all(len(i) <= 32 and i == i.lower() and " " not in i for i in ids)
    for claims in every_world.values():
        assert [c.id for c in claims] == ids


def test_texts_short(every_world):
    for claims in every_world.values():
        for c in claims:
            assert 0 < len(c.summary_study) <= 60, (c.id, c.summary_study)
            assert len(c.uncertainty) <= sc_claims.UNCERTAINTY_CHARS, (c.id, c.uncertainty)


def test_every_decision_rejudges_to_its_verdict(every_world):
    for name, claims in every_world.items():
        for c in claims:
            if c.decision is None:
                assert c.verdict.startswith(("not applicable", "not testable")), (name, c.id, c.verdict)
            elif not c.verdict.startswith(("not applicable", "not testable")):
                assert c.decision.verdict() == c.verdict, (name, c.id)
                assert c.decision.basis in record.BASES


def test_undecided_claims_have_a_band_that_samples_narrow(every_world):
    undecided = [(name, c) for name, claims in every_world.items() for c in claims if record.is_undecided(c.verdict)]
    assert undecided, "the wide-seeds world leaves the strain claims undecided"
    for name, c in undecided:
        assert c.decision.basis in ("seeds", "points"), (name, c.id)
        assert c.decision.band > 0, (name, c.id)


def test_bases():
    basis = {c.id: c.decision.basis for c in claim_list(*world(True), scatter())}
    assert basis == {"strength_weak_in_k_models_a_c": "points", "strength_linear_in_v_models_a_c": "points",
                     "strength_strong_in_k_models_e_g": "points", "type_i_marks_weak_or_fast": "none",
                     "ek_peak_strain_independent": "seeds", "ep_peak_strain_independent": "seeds",
                     "max_ek_linear_in_v": "points", "max_ep_constant_in_v": "points", "max_ep_strong_in_k": "points"}


def by_id(claims):
    return {c.id: c for c in claims}


def test_seed_band_decides_the_strain_claim(every_world):
    """The wide seed band leaves the strain claim undecided; the same cv with a band below the tolerance passes
    (more seeds would decide it), and the band is SEED_SD_FACTOR x the seed's relative sd."""
    c = by_id(every_world["wide seeds"])["ek_peak_strain_independent"]
    d = c.decision
    assert d.band == pytest.approx(2 * 0.15) and set(d.cases) == {"A_v5", "G_v5"}
    assert d.verdict(bands=[0.05]) == "reproduced"
    assert d.verdict(values=[0.5], bands=[0.05]) == "not reproduced"


def test_slope_rule_rebuilds_the_interval():
    """Each fit's interval moves with the value and scales with the band in proportion; today's numbers give
    today's interval."""
    slope = sc_claims.claim_stats.Slope(0.4, 0.25, 0.6, 0.0, 1.0, 5)
    same = sc_claims.moved(slope, 0.4, sc_claims.half_width(slope))
    assert (same.lo, same.hi) == (0.25, 0.6)
    narrow = sc_claims.moved(slope, 0.4, sc_claims.half_width(slope) / 5)
    assert narrow.lo == pytest.approx(0.4 - 0.03) and narrow.hi == pytest.approx(0.4 + 0.04)
    c = by_id(claim_list(*world(False), scatter()))["strength_weak_in_k_models_a_c"]
    assert c.verdict == "not reproduced" and c.decision.basis == "points" and c.decision.points == 9
    assert c.decision.verdict(values=[0.0]) == "reproduced"
    assert c.decision.verdict(values=[0.24]).startswith("undecided")     # 0.24 +- 0.02 straddles 0.25


def test_combined_claim_shows_the_deciding_model():
    claims = by_id(claim_list(*world(False), scatter()))
    d = claims["max_ek_linear_in_v"].decision
    assert len(d.values) == 7 and d.points == 3 and d.dof == 1
    ones = np.ones(7)
    assert d.verdict(values=ones, bands=0.1 * ones) == "reproduced"
    assert d.verdict(values=np.r_[ones[:6], 2.0], bands=0.1 * ones) == "partly reproduced"


def test_type_i_decision_reads_the_shares_and_p(every_world):
    d = by_id(every_world["false"])["type_i_marks_weak_or_fast"].decision
    assert d.basis == "none" and d.index == 1 and d.value == 1.0        # type I everywhere: the others' share decides
    assert d.verdict(values=[1.0, 0.0, 0.001]) == "reproduced"
    assert d.verdict(values=[1.0, 0.0, 0.5]).startswith("undecided")


def test_no_study_model_makes_the_model_claims_not_applicable(every_world):
    claims = by_id(every_world["no twins"])
    for key in ("strength_weak_in_k_models_a_c", "strength_linear_in_v_models_a_c",
                "strength_strong_in_k_models_e_g", "type_i_marks_weak_or_fast"):
        assert claims[key].verdict.startswith("not applicable ("), key
        assert claims[key].decision is None


def test_write_gives_csv_and_markdown(tmp_path, every_world):
    path = str(tmp_path / "stretching_claims.csv")
    table = record.write(every_world["true"], path, sc_claims.TITLE)
    back = record.read(path)
    assert list(back.columns) == record.COLUMNS and list(back.verdict) == list(table.verdict)
    assert open(path[:-4] + ".md").read().startswith(f"# {sc_claims.TITLE}")
