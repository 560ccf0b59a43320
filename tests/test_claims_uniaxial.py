"""Every claim of uniaxial_claims.csv (analysis.uniaxial_tables.claims) against synthetic runs of the study's 39
sets (config/uniaxial_parameter_sets.csv), built in the exact format the table script builds (analyse()'s dicts
through micro_macro_table and energy_table, beside the study's reference tables): a positive control where the
claim holds ('reproduced') and negative controls where it is false (never 'reproduced'). Pure Python, no YADE;
seeds stated."""
import os

import numpy as np
import pandas as pd
import pytest

from analysis import uniaxial_tables as ut
from analysis.uncertainty import SeedScatter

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


def verdicts(results, scatter=None):
    frame = ut.claims(*tables(results), scatter=scatter)
    return {k: frame[frame.claim.str.contains(v, regex=False)].iloc[0] for k, v in CLAIMS.items()}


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
    assert sorted(sorted(g) for g in ut.identical_sets(micro_macro)) == expected
    contradicting = sorted(sorted(g.set_id) for _, g in SETS.groupby(key)
                           if len(g) > 1 and g.set_id.isin(STUDY_BROKE).nunique() > 1)
    assert sorted(sorted(ids) for ids, _ in ut.study_contradictions(micro_macro)) == contradicting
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
    micro_macro, energy = tables(runs(broke=lambda s: False))
    frame = ut.claims(micro_macro, energy)
    assert len(frame) == 7
    assert frame.verdict.str.startswith("not applicable (no set broke").sum() == 2


def test_sets_of_ones_own_without_study_twins():
    """README 'Your own material': three sets of one's own, none broke: the claims say what they cannot test."""
    own = []
    for k, e in enumerate((20e9, 40e9, 80e9)):
        r = runs()[0]
        r.update(set_id=f"own_e{k}", density=2500.0, micro_young_Pa=e, micro_poisson=0.2, cohesion_Pa=4e9 * (k + 1),
                 macro_young_Pa=0.63 * e, broke=False)
        own.append(r)
    frame = ut.claims(*tables(own)).set_index("claim")
    verdict = lambda text: frame[frame.index.str.contains(text, regex=False)].verdict.item()  # noqa: E731
    assert verdict("which samples break") == "not applicable (no set with a study value)"
    assert verdict("(constant of that proportionality)") == "not applicable (no set with a study value)"
    assert verdict("cohesion leaves") == "not applicable (no two stable sets that differ only in cohesion)"
    assert verdict("is proportional") == "reproduced" or verdict("is proportional").startswith("undecided (")
    assert not frame.verdict.str.contains("nan").any()
