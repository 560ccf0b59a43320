"""Every claim of brazilian_claims.csv (analysis/claims/brazilian.py) against synthetic discs in the exact format
analysis/brazilian_tables.py passes (analyse()'s rows): a positive control where the claim holds
('reproduced') and negative controls where it is false (never 'reproduced'). Each claim's Decision re-judges to its
verdict on every control (Claim checks it on construction). Pure Python, no YADE; seeds stated."""
import re
import subprocess
import sys

import numpy as np
import pytest

from analysis import brazilian
from analysis.claims import brazilian as claims_brazilian, record
from analysis.uncertainty import COLUMNS, SeedScatter

pytestmark = []  # needs neither an engine nor Snakemake

FIGURES = {k: f"{k}.png" for k in ("load", "bonds", "energies", "gamma", "scaling", "disc")}
G = (2.0, 2.5, 0.2 / 0.06, 5.0, 0.2 / 0.027)   # the study's Rmax/Rmin (default set, g741 included)
RMAX, D = 5e-4, 0.010
IDS = ["pmax_linear_in_inv_rmin", "pmax_depends_strongly_on_rmin", "dc_weak_in_rmax_over_rmin",
       "epot_dc_linear_in_rmax_over_rmin", "elastic_regime_first", "gamma_grows_monotonically",
       "epot_grows_as_square_of_d", "main_crack_on_loading_diameter"]
LINEAR = ("pmax_linear_in_inv_rmin", "epot_dc_linear_in_rmax_over_rmin")


def discs(g=G, pmax=None, epot=None, d_c=None, rel=0.01, seed=1, **per_run):
    """Rows like analyse()'s: Pmax linear in 1/Rmin (about the measured 3.7-18 kN), Epot linear in Rmax/Rmin,
    d_c constant, an elastic start, a monotone Gamma, Epot ~ d^2 and a central crack; `rel` relative scatter
    (seed `seed`) on Pmax, Epot and d_c; keyword lists override a per-run key."""
    g = np.asarray(g, float)
    rng = np.random.default_rng(seed)
    noise = lambda: 1 + rel * rng.standard_normal(len(g))  # noqa: E731
    inv = g / RMAX
    pmax = (3.6 * (inv - 4000.0) + 3600.0 if pmax is None else pmax(inv)) * noise()
    epot = (0.3 * g - 0.3 if epot is None else epot(g)) * noise()
    d_c = (np.full(len(g), 1.6e-4) if d_c is None else d_c(g)) * noise()
    rows = []
    for k, gi in enumerate(g):
        r = {"run_id": f"brazilian_g{int(round(100 * gi))}", "status": "ok", "rmax_over_rmin": gi,
             "rmin_m": RMAX / gi, "Pmax_N": pmax[k], "d_c_m": d_c[k], "d_c_over_D": d_c[k] / D, "Epot_dc_J": epot[k],
             "elastic_gamma_over_W": 0.005, "elastic_bonds_broken": 0, "gamma_dc_over_W": 0.17,
             "gamma_drawdown_over_gamma_dc": 0.0, "epot_exponent": 2.0, "breaks_in_band": 0.85,
             "nucleation_site": "centre", "nucleation_r_over_R": 0.2, "nucleation_absy_over_R": 0.1}
        for key, values in per_run.items():
            r[key] = values[k]
        rows.append(r)
    return rows


def scatter(rel, cases=("brazilian_g200",)):
    """A seed-scatter table with relative sd rel[quantity] at each of `cases` (the other discs take the pooled one)."""
    rows = [{"scene": "brazilian", "case": c, "quantity": q, "seeds": "1 2 3", "values": "", "n": 3,
             "mean": m, "sd": r * m, "rel_sd": r} for c in cases for q, (m, r) in rel.items()]
    return SeedScatter.from_rows(rows)


def claims(rows, scat=None):
    return {c.id: c for c in claims_brazilian.claims(rows, FIGURES, scatter=scat)}


def verdicts(rows, scat=None):
    """The claims table's rows by claim id."""
    frame = record.frame(claims_brazilian.claims(rows, FIGURES, scatter=scat))
    return {r.id: r for r in frame.itertuples()}


# Every control below, for the checks every claim must pass on all of them.
ESYS_SCATTER = {"Pmax_N": (3657.0, 0.2), "d_c_m": (1.6e-4, 0.3), "Epot_dc_J": (0.3, 0.3),
                "elastic_gamma_over_W": (0.005, 0.2), "gamma_dc_over_W": (0.17, 0.5),
                "gamma_drawdown_over_gamma_dc": (0.01, 1.7), "epot_exponent": (2.0, 0.15),
                "breaks_in_band": (0.85, 0.1)}
CONTROLS = {
    "positive": (discs(), None),
    "positive, esys scatter at three discs": (discs(), scatter(ESYS_SCATTER, ("brazilian_g200", "brazilian_g250",
                                                                              "brazilian_g333"))),
    "pmax ~ rmin^-2": (discs(pmax=lambda inv: 3600.0 * (inv / inv[0]) ** 2, rel=0.02), None),
    "constant pmax": (discs(pmax=lambda inv: np.full(len(inv), 5000.0)), None),
    "strong pmax in the band": (discs(pmax=lambda inv: 3600.0 * (inv / inv[0]) ** 0.35, rel=0.0),
                                scatter({"Pmax_N": (3600.0, 0.15)})),
    "growing d_c": (discs(d_c=lambda g: 1.0e-4 * g / 2), None),
    "epot ~ g^2": (discs(epot=lambda g: 0.3 * (g / 2.0) ** 2, rel=0.02), None),
    "not elastic": (discs(elastic_gamma_over_W=[0.2] * len(G)), None),
    "falling gamma": (discs(gamma_drawdown_over_gamma_dc=[0.3] * len(G)), None),
    "exponent 2.15 in the band": (discs(epot_exponent=[2.15] * len(G)), scatter({"epot_exponent": (2.15, 0.05)})),
    "uniform breaks": (discs(breaks_in_band=[brazilian.band_area_fraction()] * len(G)), None),
    "four discs": (discs(g=G[:4]), None),
    "two discs": (discs(g=G[:2]), None),
    "one disc": (discs(g=G[:1]), None),
    "no disc": ([], None),
}


def test_positive_controls_every_claim_reproduced():
    v = verdicts(discs())
    assert list(v) == IDS
    assert {k: r.verdict for k, r in v.items()} == {k: "reproduced" for k in IDS}
    for r in v.values():
        assert "no seed scatter measured" in r.uncertainty and r.test and "7.41" in r.range_study
        assert "short of" not in r.range_ours


def test_every_row_has_the_claims_columns():
    frame = record.frame(claims_brazilian.claims(discs(), FIGURES))
    assert not frame[["id", "claim", "study", "ours", "uncertainty", "range_study", "range_ours", "verdict", "test",
                      "decided_by", "threshold"]].isin(["", None]).any().any()


@pytest.mark.parametrize("p, rejected", [(-0.5, 5), (-2.0, 24)])
def test_pmax_as_a_power_of_rmin_is_not_linear(p, rejected):
    """Pmax ~ Rmin^-0.5 or Rmin^-2 (same range of Pmax), 2 % scatter, seeds 0-29, no seed-scatter table (the
    interval from the residuals, 2 dof): never 'reproduced'; mostly 'not reproduced' for Rmin^-2, often
    'undecided' for Rmin^-0.5, the harder alternative to tell."""
    law = lambda inv: 3600.0 * (inv / inv[0]) ** (-p)  # noqa: E731
    words = [verdicts(discs(pmax=law, rel=0.02, seed=s))["pmax_linear_in_inv_rmin"].verdict for s in range(30)]
    assert "reproduced" not in words
    assert sum(w == "not reproduced" for w in words) >= rejected
    # the former R^2 test passed them
    _, _, r2 = brazilian.linear_fit(1 / np.array([RMAX / g for g in G]), law(np.array(G) / RMAX))
    assert r2 > 0.95


def test_pmax_linear_with_the_seed_scatter_of_esys_is_undecided():
    """The same linear Pmax, but ESyS's seed scatter (about 20 % at g200): the curvature test cannot decide."""
    v = verdicts(discs(), scatter({"Pmax_N": (3657.0, 0.2)}))
    assert v["pmax_linear_in_inv_rmin"].verdict.startswith("undecided")
    assert "seed sd 20.0 %" in v["pmax_linear_in_inv_rmin"].uncertainty
    assert "brazilian_g200 20.0 %" in v["pmax_linear_in_inv_rmin"].note   # the scatter per case: in the note


def test_constant_pmax_is_not_strong():
    v = verdicts(discs(pmax=lambda inv: np.full(len(inv), 5000.0)))
    assert v["pmax_depends_strongly_on_rmin"].verdict == "not reproduced"
    assert v["pmax_linear_in_inv_rmin"].verdict != "reproduced"


def test_strong_pmax_undecided_when_the_band_reaches_the_threshold():
    law = lambda inv: 3600.0 * (inv / inv[0]) ** 0.35  # noqa: E731   ratio 1.58 over 2-7.41
    c = claims(discs(pmax=law, rel=0.0), scatter({"Pmax_N": (3600.0, 0.15)}))["pmax_depends_strongly_on_rmin"]
    assert c.verdict.startswith("undecided")
    # the rule re-judged: without the band the ratio 1.58 is strong
    assert c.decision.verdict(bands=[0.0]) == "reproduced"
    assert c.decision.cases == ("brazilian_g741", "brazilian_g200") and c.decision.basis == "seeds"


def test_dc_growing_with_rmax_over_rmin_is_not_weak():
    v = verdicts(discs(d_c=lambda g: 1.0e-4 * g / 2))
    assert v["dc_weak_in_rmax_over_rmin"].verdict == "not reproduced"


@pytest.mark.parametrize("p", [0.5, 2.0])
def test_epot_as_a_power_of_g_is_not_linear(p):
    law = lambda g: 0.3 * (g / 2.0) ** p  # noqa: E731
    words = [verdicts(discs(epot=law, rel=0.02, seed=s))["epot_dc_linear_in_rmax_over_rmin"].verdict
             for s in range(30)]
    assert "reproduced" not in words


def test_gamma_at_small_displacement_not_elastic():
    n = len(G)
    assert verdicts(discs(elastic_gamma_over_W=[0.2] * n))["elastic_regime_first"].verdict == "not reproduced"
    assert verdicts(discs(elastic_bonds_broken=[3] * n))["elastic_regime_first"].verdict == "partly reproduced"


def test_elastic_shows_the_worst_run():
    c = claims(discs(elastic_gamma_over_W=[0.005, 0.005, 0.05, 0.005, 0.005]))["elastic_regime_first"]
    assert c.verdict == "partly reproduced" and c.decision.value == 0.05 and c.decision.index == 2


def test_gamma_falling_is_not_monotone():
    n = len(G)
    v = verdicts(discs(gamma_drawdown_over_gamma_dc=[0.3] * n))
    assert v["gamma_grows_monotonically"].verdict == "not reproduced"
    v = verdicts(discs(gamma_dc_over_W=[0.001] * n))   # no non-elastic transfer
    assert v["gamma_grows_monotonically"].verdict == "not reproduced"


def test_linear_energy_growth_is_not_square():
    v = verdicts(discs(epot_exponent=[1.0] * len(G)))
    assert v["epot_grows_as_square_of_d"].verdict == "not reproduced"
    c = claims(discs(epot_exponent=[2.15] * len(G)),
               scatter({"epot_exponent": (2.15, 0.05)}))["epot_grows_as_square_of_d"]
    assert c.verdict.startswith("undecided")
    assert c.decision.verdict(bands=np.zeros(len(G))) == "reproduced"   # more seeds would decide it


def test_uniformly_scattered_breaks_are_no_central_crack():
    share = brazilian.band_area_fraction()
    assert verdicts(discs(breaks_in_band=[share] * len(G)))["main_crack_on_loading_diameter"].verdict \
        == "not reproduced"


def test_range_short_of_the_study_is_said():
    v = verdicts(discs(g=G[:4]))
    assert "short of the study's range: only to 5" in v["pmax_linear_in_inv_rmin"].range_ours


def test_one_disc_and_two_discs():
    one = verdicts(discs(g=G[:1]))
    for k in ("pmax_linear_in_inv_rmin", "pmax_depends_strongly_on_rmin", "dc_weak_in_rmax_over_rmin",
              "epot_dc_linear_in_rmax_over_rmin"):
        assert one[k].verdict == "not applicable (one disc)"
    two = verdicts(discs(g=G[:2]))
    assert two["pmax_linear_in_inv_rmin"].verdict == "not testable here"   # a curvature needs 4 discs
    assert two["pmax_depends_strongly_on_rmin"].verdict in ("reproduced", "partly reproduced", "not reproduced")


def test_claims_without_scatter_argument_still_work():
    assert len(claims_brazilian.claims(discs(), FIGURES)) == 8


def test_empty_scatter_table_reads_as_none(tmp_path):
    assert len(SeedScatter.from_csv(str(tmp_path / "missing.csv"))) == 0
    assert len(SeedScatter.from_rows([])) == 0 and list(SeedScatter.from_rows([]).frame.columns) == COLUMNS


def test_ladder_resolution_error_is_reported_not_added(tmp_path):
    from analysis.brazilian_tables import ladder_text

    assert ladder_text(None) == "" and ladder_text(str(tmp_path / "missing.csv")) == ""
    path = tmp_path / "error_vs_runtime.csv"
    path.write_text("scene,output,rung,role,value\nbrazilian,Pmax_N,r1,default config,11450\n"
                    "brazilian,Pmax_N,r0.7,reference (finest),9610\ncalving,x,r1,default config,1\n")
    text = ladder_text(str(path))
    assert "Pmax_N 19 %" in text and "not added" in text


@pytest.mark.parametrize("name", list(CONTROLS))
def test_every_control_builds_every_claim_with_a_rejudging_decision(name):
    """On every control: unique short ids in the old order, a short study summary and uncertainty, and each
    decision's rule gives the claim's verdict (Claim checks it on construction; again here)."""
    rows, scat = CONTROLS[name]
    out = claims_brazilian.claims(rows, FIGURES, scatter=scat)
    assert [c.id for c in out] == IDS
    for c in out:
        assert re.fullmatch(r"[a-z0-9_]{1,32}", c.id)
        assert 0 < len(c.summary_study) <= 60 and 0 < len(c.uncertainty) <= 160, c.id
        if c.decision is not None:
            assert c.decision.verdict() == c.verdict
            assert c.decision.basis in ("seeds", "points") and c.decision.cases
        else:   # too few runs: nothing was decided on numbers
            assert c.verdict.startswith(("not testable", "not applicable")), c.id
        if record.is_undecided(c.verdict):
            assert c.decision.basis in ("seeds", "points")
    record.frame(out)   # raises on a repeated id


def test_curvature_claims_are_decided_over_the_points():
    for scat, t_based in ((None, True), (scatter({"Pmax_N": (3657.0, 0.2), "Epot_dc_J": (0.3, 0.3)}), False)):
        c = claims(discs(), scat)
        for cid in LINEAR:
            d = c[cid].decision
            assert (d.basis, d.points, d.dof, d.t_based, d.degree) == ("points", 5, 2, t_based, 2)
            assert d.cases == tuple(r["run_id"] for r in discs()) and len(d.x) == 5
            assert d.verdict(bands=[10 * d.band]).startswith("undecided")   # a wide interval holds x^0.5 and x^2


def test_undecided_claims_carry_a_design_basis():
    """The ESyS-like scatter at three discs leaves claims undecided: each has a seed or point basis."""
    rows, scat = CONTROLS["positive, esys scatter at three discs"]
    out = claims_brazilian.claims(rows, FIGURES, scatter=scat)
    undecided = [c for c in out if record.is_undecided(c.verdict)]
    assert undecided
    assert all(c.decision is not None and c.decision.basis in ("seeds", "points") for c in undecided)


def test_markdown_twin(tmp_path):
    path = tmp_path / "brazilian_claims.csv"
    table = record.write(claims_brazilian.claims(discs(), FIGURES), str(path),
                         "Brazilian disc test: the study's claims (Section 4.3.3)")
    assert list(table.id) == IDS
    md = (tmp_path / "brazilian_claims.md").read_text()
    assert md.startswith("# Brazilian disc test: the study's claims (Section 4.3.3)")
    assert "## main_crack_on_loading_diameter:" in md


def test_the_per_run_module_imports_no_claims():
    """analysis/brazilian.py (per-run values) must not import the claims or the seed scatter: no import circle."""
    code = ("import sys, analysis.brazilian; "
            "print(sorted(m for m in sys.modules if m.startswith(('analysis.claims', 'analysis.uncertainty'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
