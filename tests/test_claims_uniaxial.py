"""Every claim of uniaxial_claims.csv (analysis/claims/uniaxial.py) against synthetic runs of the study's 39
sets (config/uniaxial_parameter_sets.csv), built in the exact format the table script builds (analyse()'s dicts
through analysis.uniaxial_tables' micro_macro_table and energy_table, beside the study's reference tables): a
positive control where the claim holds ('reproduced') and negative controls where it is false (never
'reproduced'); every claim's Decision re-judges to its verdict. Pure Python, no YADE; seeds stated."""
import os
import re

import numpy as np
import pandas as pd
import pytest

from analysis import uniaxial_tables as ut
from analysis.claims import record
from analysis.claims import uniaxial as uc
from analysis.uncertainty import SeedScatter

pytestmark = []  # needs neither an engine nor Snakemake

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(ROOT, "reference")
SETS = pd.read_csv(os.path.join(ROOT, "config", "uniaxial_parameter_sets.csv"))
MACRO_REF, POTENTIAL_REF, KINETIC_REF = ut.study_tables(REFERENCE)
STUDY_BROKE = set(POTENTIAL_REF.index)
CLAIMS = {
    "proportional": "macro Young's modulus is proportional",
    "ratio": "(constant of that proportionality)",
    "cohesion": "cohesion leaves",
    "nu": "lower micro Poisson's ratio",
    "potential": "potential energy in the breaking range",
    "kinetic": "linear kinetic energy dominates",
    "break": "which samples break",
}


def young(s):
    """A deterministic model: 0.65 micro E, falling with nu, independent of cohesion and density."""
    return 0.65 * s.micro_young * 1e6 * (1 - 0.3 * (s.micro_poisson - 0.25))


def kinetic(s):
    return 80.0 if s.micro_cohesion >= 1e4 else 94.0


def runs(young=young, broke=lambda s: s.set_id in STUDY_BROKE, shares=(60.0, 37.0, 1.0, 1.5), kinetic=kinetic):
    """analyse()-like dicts of the 39 sets (micro E, cohesion in MPa in the config as in the study's tables)."""
    out = []
    for s in SETS.itertuples():
        e = young(s)
        normal, shear, bending, twisting = shares
        lin = kinetic(s)
        out.append({
            "set_id": s.set_id, "status": "ok", "density": float(s.density_kg_m3),
            "micro_young_Pa": s.micro_young * 1e6,
            "micro_poisson": s.micro_poisson, "cohesion_Pa": s.micro_cohesion * 1e6, "tan_angle": s.tan_angle,
            "macro_young_Pa": e, "macro_poisson": 0.18, "macro_young_platen_Pa": 0.96 * e, "macro_young_fit_r2": 1.0,
            "peak_stress_Pa": 1e8, "strain_at_peak": 0.01, "broke": bool(broke(s)), "stop_reason": "synthetic",
            "engine_model": "esys", "breaking_rule": "esys", "particles": 1000, "steps": 1000, "dt": 1e-8,
            "dt_limited_by": "eq21", "dt_bound_eq21": 2e-8, "velocity_over_c": 1e-3, "wave_transits_to_peak": 100,
            "wall_seconds": 1.0, "share_E_normal": normal, "share_E_shear": shear, "share_E_bending": bending,
            "share_E_twisting": twisting, "share_Ek_linear": lin, "share_Ek_rotational": 100 - lin,
        })
    return out


def tables(results):
    micro_macro = ut.micro_macro_table(results, MACRO_REF, STUDY_BROKE)
    twins = [r["set_id"] for r in results if ut.study_twin(r, MACRO_REF) is not None]
    return micro_macro, ut.energy_table(results, POTENTIAL_REF, KINETIC_REF, twins)


def frame(results, scatter=None):
    return record.frame(uc.claims(*tables(results), scatter=scatter))


def verdicts(results, scatter=None):
    table = frame(results, scatter)
    return {k: table[table.claim.str.contains(v, regex=False)].iloc[0] for k, v in CLAIMS.items()}


def scatter(rel):
    rows = [{"scene": "uniaxial_compression", "case": "d2260_t07", "quantity": q, "seeds": "1 2 3", "values": "",
             "n": 3, "mean": m, "sd": r * m, "rel_sd": r} for q, (m, r) in rel.items()]
    return SeedScatter.from_rows(rows)


def study_majority(s):
    """Our model's best guess where the study contradicts itself: the majority of its identical sets' outcomes."""
    key = ["density_kg_m3", "micro_young", "micro_poisson", "micro_cohesion", "tan_angle"]
    same = SETS[(SETS[key] == pd.Series(s._asdict())[key]).all(axis=1)]
    return same.set_id.isin(STUDY_BROKE).mean() > 0.5


def test_study_duplicates_found_from_the_parameters():
    """The identical sets and the self-contradictory ones, computed from config and reference (no ids typed)."""
    key = ["density_kg_m3", "micro_young", "micro_poisson", "micro_cohesion", "tan_angle"]
    expected = sorted(sorted(g.set_id) for _, g in SETS.groupby(key) if len(g) > 1)
    micro_macro, _ = tables(runs())
    assert sorted(sorted(g) for g in uc.identical_sets(micro_macro)) == expected
    contradicting = sorted(sorted(g.set_id) for _, g in SETS.groupby(key)
                           if len(g) > 1 and g.set_id.isin(STUDY_BROKE).nunique() > 1)
    assert sorted(sorted(ids) for ids, _ in uc.study_contradictions(micro_macro)) == contradicting
    assert contradicting   # the study's Table 4 has some (Tests 9/14 and 10/13/15)


def test_positive_controls():
    v = verdicts(runs(young=lambda s: young(s) * 4.85 / 0.65, broke=study_majority))
    assert {k: r.verdict for k, r in v.items()} == {k: "reproduced" for k in CLAIMS}
    for r in v.values():
        assert "no seed scatter measured" in r.uncertainty and r.test


def test_proportional_by_construction_and_the_study_judged_by_the_same_rule():
    r = verdicts(runs())["proportional"]
    assert r.verdict == "reproduced" and "by construction" in r.note
    assert "the same test on the study's data: undecided" in r.study    # its slope 0.935, R^2 0.934


@pytest.mark.parametrize("power", [0.8, 1.2])
def test_macro_e_as_a_power_of_micro_e_is_not_proportional(power):
    rng = np.random.default_rng(7)   # seed 7: 3 % scatter per set
    law = lambda s: 0.65e6 * s.micro_young ** power * (1 + 0.03 * rng.standard_normal())  # noqa: E731
    assert verdicts(runs(young=law))["proportional"].verdict == "not reproduced"


def test_proportional_with_large_scatter_is_undecided():
    rng = np.random.default_rng(8)   # seed 8: 40 % scatter per set
    law = lambda s: young(s) * (1 + 0.4 * rng.standard_normal())  # noqa: E731
    assert verdicts(runs(young=law))["proportional"].verdict.startswith("undecided")


def test_ratio_far_from_the_study_is_not_reproduced():
    assert verdicts(runs())["ratio"].verdict == "not reproduced"                 # 0.65 against 4.85
    near = verdicts(runs(young=lambda s: young(s) * 4.0 / 0.65))["ratio"]          # 4.0: 18 % below
    assert near.verdict == "reproduced"


def test_cohesion_changing_e_is_not_unchanged():
    law = lambda s: young(s) * (1 + 0.05 * np.log10(s.micro_cohesion))  # noqa: E731   +5 % a decade
    assert verdicts(runs(young=law))["cohesion"].verdict == "not reproduced"


def test_cohesion_spread_within_the_seed_band_is_undecided():
    law = lambda s: young(s) * (1 + 0.015 * np.log10(s.micro_cohesion))  # noqa: E731   6 % over 4 decades
    v = verdicts(runs(young=law), scatter({"macro_young_Pa": (6.3e10, 0.03)}))["cohesion"]
    assert v.verdict.startswith("undecided") and "seed sd 3.0 %" in v.uncertainty


def test_identical_sets_do_not_tie_the_nu_trend():
    """The study's identical sets (Tests 9 and 14 of Table 4) give one value each here: merged, not a tie."""
    v = verdicts(runs())["nu"]
    assert v.verdict == "reproduced" and "=" in v.ours


@pytest.mark.parametrize("case", ["constant", "rising", "shuffled"])
def test_nu_trend_negative_controls(case):
    if case == "constant":
        law = lambda s: 0.65e6 * s.micro_young  # noqa: E731
    elif case == "rising":
        law = lambda s: young(s) * (1 + 0.6 * (s.micro_poisson - 0.25))  # noqa: E731
    else:   # the nu values shuffled among the sets (seed 11): E follows the wrong nu
        rng = np.random.default_rng(11)
        fake = dict(zip(SETS.set_id, rng.permutation(SETS.micro_poisson.to_numpy())))
        law = lambda s: 0.65e6 * s.micro_young * (1 - 0.3 * (fake[s.set_id] - 0.25))  # noqa: E731
    word = verdicts(runs(young=law))["nu"].verdict
    assert word != "reproduced"
    if case == "rising":
        assert word == "not reproduced"


def test_potential_shares_negative_controls():
    assert verdicts(runs(shares=(30.0, 10.0, 40.0, 20.0)))["potential"].verdict == "not reproduced"
    assert verdicts(runs(shares=(60.0, 30.0, 8.0, 2.0)))["potential"].verdict == "partly reproduced"  # gap 3.75
    band = verdicts(runs(shares=(60.0, 30.0, 5.5, 4.5)), scatter({"share_E_shear": (30.0, 0.1),
                                                                  "share_E_bending": (5.5, 0.1)}))["potential"]
    assert band.verdict.startswith("undecided")   # gap 5.5, its band reaches below 5


def test_kinetic_shuffled_cohesion_labels_lose_the_grouping():
    rng = np.random.default_rng(12)   # seed 12: the linear shares assigned to random sets
    shares = dict(zip(SETS.set_id, rng.permutation([kinetic(s) for s in SETS.itertuples()])))
    words = verdicts(runs(kinetic=lambda s: shares[s.set_id]))["kinetic"].verdict
    assert words == "partly reproduced"
    assert verdicts(runs(kinetic=lambda s: 40.0))["kinetic"].verdict == "not reproduced"


def test_breaking_scored_on_the_consistent_sets():
    v = verdicts(runs(broke=study_majority))["break"]
    assert v.verdict == "reproduced" and "self-contradictory" in v.study and "at most 37 of 39" in v.study
    flipped = verdicts(runs(broke=lambda s: not study_majority(s) if s.set_id == "d940_t01" else study_majority(s)))
    assert flipped["break"].verdict == "partly reproduced"
    assert verdicts(runs(broke=lambda s: not study_majority(s)))["break"].verdict == "not reproduced"


def test_breaking_undecided_when_an_outcome_changes_with_the_seed():
    flip = scatter({"broke": (0.667, 0.866)})      # d2260_t07 broke for 2 of 3 seeds
    v = verdicts(runs(broke=lambda s: study_majority(s) and s.set_id != "d2260_t07"), flip)["break"]
    assert v.verdict.startswith("undecided") and "d2260_t07" in v.uncertainty


def test_claims_without_scatter_and_without_breaks():
    table = frame(runs(broke=lambda s: False))
    assert len(table) == 7
    assert table.verdict.str.startswith("not applicable (no set broke").sum() == 2


def test_sets_of_ones_own_without_study_twins():
    """README 'Your own material': three sets of one's own, none broke: the claims say what they cannot test."""
    own = []
    for k, e in enumerate((20e9, 40e9, 80e9)):
        r = runs()[0]
        r.update(set_id=f"own_e{k}", density=2500.0, micro_young_Pa=e, micro_poisson=0.2, cohesion_Pa=4e9 * (k + 1),
                 macro_young_Pa=0.63 * e, broke=False)
        own.append(r)
    table = frame(own).set_index("claim")
    verdict = lambda text: table[table.index.str.contains(text, regex=False)].verdict.item()  # noqa: E731
    assert verdict("which samples break") == "not applicable (no set with a study value)"
    assert verdict("(constant of that proportionality)") == "not applicable (no set with a study value)"
    assert verdict("cohesion leaves") == "not applicable (no two stable sets that differ only in cohesion)"
    assert verdict("is proportional") == "reproduced" or verdict("is proportional").startswith("undecided (")
    assert not table.verdict.str.contains("nan").any()


# ---------------------------------------------------------------------------------------------
# The claim records: ids, decisions, bases (analysis/claims/record.py).
IDS = {"proportional": "macro_e_proportional_to_micro_e", "ratio": "macro_over_micro_e_ratio",
       "cohesion": "cohesion_leaves_macro_e", "nu": "lower_nu_raises_macro_e", "potential": "potential_normal_gt_shear",
       "kinetic": "linear_kinetic_dominates", "break": "which_samples_break"}
COHESION_LAW = lambda s: young(s) * (1 + 0.015 * np.log10(s.micro_cohesion))  # noqa: E731   6 % over 4 decades


def controls():
    """The positive and negative controls above (results, scatter), each a name."""
    rng = np.random.default_rng(7)
    power = lambda s: 0.65e6 * s.micro_young ** 1.2 * (1 + 0.03 * rng.standard_normal())  # noqa: E731
    noisy = np.random.default_rng(8)
    return {
        "positive": (runs(young=lambda s: young(s) * 4.85 / 0.65, broke=study_majority), None),
        "default": (runs(), None),
        "power": (runs(young=power), None),
        "scatter_40": (runs(young=lambda s: young(s) * (1 + 0.4 * noisy.standard_normal())), None),
        "cohesion_band": (runs(young=COHESION_LAW), scatter({"macro_young_Pa": (6.3e10, 0.03)})),
        "rising_nu": (runs(young=lambda s: young(s) * (1 + 0.6 * (s.micro_poisson - 0.25))), None),
        "shares": (runs(shares=(60.0, 30.0, 5.5, 4.5)), scatter({"share_E_shear": (30.0, 0.1),
                                                                 "share_E_bending": (5.5, 0.1)})),
        "kinetic_40": (runs(kinetic=lambda s: 40.0), None),
        "flip": (runs(broke=lambda s: study_majority(s) and s.set_id != "d2260_t07"),
                 scatter({"broke": (0.667, 0.866)})),
        "no_breaks": (runs(broke=lambda s: False), None),
    }


@pytest.fixture(scope="module")
def all_claims():
    return {name: uc.claims(*tables(results), scatter=sc) for name, (results, sc) in controls().items()}


def test_ids_unique_stable_and_in_the_old_order(all_claims):
    for claims in all_claims.values():
        assert [c.id for c in claims] == list(IDS.values())
        assert [c.claim.startswith(CLAIMS[k]) or CLAIMS[k] in c.claim for k, c in zip(IDS, claims)] == [True] * 7
    assert len(set(IDS.values())) == len(IDS)
    assert all(re.fullmatch(r"[a-z0-9_]{1,32}", i) for i in IDS.values())


def test_short_texts(all_claims):
    for claims in all_claims.values():
        for c in claims:
            assert c.scene == "uniaxial_compression"
            assert 0 < len(c.summary_study) <= 60, (c.id, c.summary_study)
            assert len(c.uncertainty) <= 160, (c.id, c.uncertainty)


def test_every_decision_rejudges_to_its_verdict(all_claims):
    """Claim checks it on construction; here explicitly, on every control, with the decision's own numbers."""
    decided = 0
    for name, claims in all_claims.items():
        for c in claims:
            if c.decision is None:
                assert c.verdict.startswith("not applicable"), (name, c.id)
                continue
            decided += 1
            d = c.decision
            assert d.verdict() == c.verdict, (name, c.id)
            assert d.basis in record.BASES and len(d.values) == len(d.bands) and 0 <= d.index < len(d.values)
            assert d.quantity and d.threshold
            if d.basis == "points":
                assert d.points >= 2 and d.dof >= 0 and len(d.cases) >= d.points
    assert decided >= 60


def test_undecided_claims_read_a_band_that_more_samples_shrink(all_claims):
    """Undecided on a band: basis 'seeds' or 'points', and a narrower band decides it. The break count is undecided
    only through sets whose outcome changes with the seed (basis 'none': more seeds do not stop a set flipping)."""
    undecided = {(name, c.id): c for name, claims in all_claims.items() for c in claims
                 if record.is_undecided(c.verdict)}
    assert {("cohesion_band", IDS["cohesion"]), ("scatter_40", IDS["proportional"]), ("shares", IDS["potential"]),
            ("flip", IDS["break"])} <= set(undecided)
    for (name, claim_id), c in undecided.items():
        d = c.decision
        if claim_id == IDS["break"]:
            assert d.basis == "none" and "change outcome with the seed" in c.verdict and d.bands.any()
            assert d.verdict(bands=0 * d.bands) in ("reproduced", "partly reproduced", "not reproduced")
            continue
        assert d.basis in ("seeds", "points"), (name, claim_id)
        assert not record.is_undecided(d.verdict(bands=d.bands / 100)), (name, claim_id)


def test_cohesion_claim_seed_band_and_its_cases():
    """Today's undecided claim (largest spread 5.6 % +- 7.0 %): basis 'seeds', the cases the sets of the group with
    the largest spread, the band 2 x sqrt(2) x the seed sd; with a hundredth of the band it is decided."""
    c = uc.claims(*tables(runs(young=COHESION_LAW)), scatter=scatter({"macro_young_Pa": (6.3e10, 0.03)}))[2]
    d = c.decision
    assert c.id == IDS["cohesion"] and d.basis == "seeds" and c.verdict.startswith("undecided")
    assert d.band == pytest.approx(2 * np.sqrt(2) * 0.03) and d.value == pytest.approx(d.values.max())
    shown_group = re.search(r"\(([^()]*)\)$", c.ours).group(1).split("/")
    assert list(d.cases) == [i for ids in shown_group for i in ids.split("=")]
    assert d.verdict(bands=d.bands / 100) == "reproduced"           # largest spread 4.3 % < 5 %


def test_proportional_and_nu_read_a_fitted_slope_interval():
    claims = uc.claims(*tables(runs()))
    for c in (claims[0], claims[3]):
        d = c.decision
        assert d.basis == "points" and d.t_based and d.dof == d.points - (2 if c is claims[0] else 7)
    prop = claims[0].decision
    assert prop.points == 35 and len(prop.cases) == 39                 # identical sets merged: 35 points of 39 runs
    assert prop.verdict(bands=[0.2]).startswith("undecided (the 95 % interval")
    with_sd = uc.claims(*tables(runs()), scatter=scatter({"macro_young_Pa": (6.3e10, 0.03)}))[0].decision
    assert not with_sd.t_based


def test_break_count_values_per_consistent_set():
    c = uc.claims(*tables(runs(broke=lambda s: not study_majority(s) if s.set_id == "d940_t01"
                                 else study_majority(s))))[6]
    d = c.decision
    assert c.verdict == "partly reproduced" and d.basis == "none" and len(d.values) == 34
    assert d.values.sum() == 33 and d.value == 0.0                     # the shown set is the one that differs
    assert d.verdict(values=np.ones(34)) == "reproduced" and d.verdict(values=np.zeros(34)) == "not reproduced"


def test_written_as_csv_and_markdown(tmp_path):
    path = str(tmp_path / "uniaxial_claims.csv")
    table = record.write(uc.claims(*tables(runs())), path, "Uniaxial compression: the study's claims (Section 4.2.4)",
                         tiers={"quick": str(tmp_path / "missing.csv")})
    back = record.read(path)
    assert list(back.columns) == record.COLUMNS + ["verdict_quick"] and list(back.id) == list(IDS.values())
    assert list(back.verdict) == list(table.verdict)
    md = open(str(tmp_path / "uniaxial_claims.md")).read()
    assert md.startswith("# Uniaxial compression: the study's claims (Section 4.2.4)")
    assert all(f"## {i}: " in md for i in IDS.values())


def test_undecided_cohesion_claim_gets_a_design():
    """power.py reads the Decision: the undecided cohesion claim's design repeats the sets of its widest group."""
    from analysis.claims import power

    claims = uc.claims(*tables(runs(young=COHESION_LAW)), scatter=scatter({"macro_young_Pa": (6.3e10, 0.03)}))
    rows = power.design_rows(claims, draws=200)
    assert list(rows.id) == [IDS["cohesion"]] and rows.basis.item() == "seeds"
    assert rows.cases.item() == " ".join(claims[2].decision.cases) and rows.today.item() == 1
