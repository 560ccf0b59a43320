"""Every claim of brazilian_claims.csv (analysis.brazilian.claims) against synthetic discs in the exact format
analysis/brazilian_tables.py passes (analyse()'s rows): a positive control where the claim holds
('reproduced') and negative controls where it is false (never 'reproduced'). Pure Python, no YADE; seeds stated."""
import numpy as np
import pytest

from analysis import brazilian
from analysis.tables import claims_frame
from analysis.uncertainty import COLUMNS, SeedScatter

FIGURES = {k: f"{k}.png" for k in ("load", "bonds", "energies", "gamma", "scaling", "disc")}
G = (2.0, 2.5, 0.2 / 0.06, 5.0, 0.2 / 0.027)   # the study's Rmax/Rmin (default set, g741 included)
RMAX, D = 5e-4, 0.010
CLAIMS = {
    "linear_pmax": "Pmax is linear in 1/Rmin",
    "strong": "Pmax depends strongly on Rmin",
    "dc": "The critical displacement d_c",
    "linear_epot": "The potential energy at d_c is linear",
    "elastic": "Elastic regime first",
    "gamma": "Gamma grows monotonically",
    "square": "grows as the square of the displacement",
    "crack": "A main tensile crack",
}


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


def scatter(rel):
    """A seed-scatter table with relative sd rel[quantity] at g200 (the other discs take its pooled one)."""
    rows = [{"scene": "brazilian", "case": "brazilian_g200", "quantity": q, "seeds": "1 2 3", "values": "", "n": 3,
             "mean": m, "sd": r * m, "rel_sd": r} for q, (m, r) in rel.items()]
    return SeedScatter.from_rows(rows)


def verdicts(rows, scat=None):
    frame = claims_frame(brazilian.claims(rows, FIGURES, scatter=scat))
    return {k: frame[frame.claim.str.contains(v, regex=False)].iloc[0] for k, v in CLAIMS.items()}


def test_positive_controls_every_claim_reproduced():
    v = verdicts(discs())
    assert {k: r.verdict for k, r in v.items()} == {k: "reproduced" for k in CLAIMS}
    for r in v.values():
        assert "no seed scatter measured" in r.uncertainty and r.test and "7.41" in r.range_study
        assert "short of" not in r.range_ours


def test_every_row_has_the_claims_columns():
    frame = claims_frame(brazilian.claims(discs(), FIGURES))
    assert not frame[["claim", "study", "ours", "uncertainty", "range_study", "range_ours", "verdict",
                      "test"]].isin(["", None]).any().any()


@pytest.mark.parametrize("p, rejected", [(-0.5, 5), (-2.0, 24)])
def test_pmax_as_a_power_of_rmin_is_not_linear(p, rejected):
    """Pmax ~ Rmin^-0.5 or Rmin^-2 (same range of Pmax), 2 % scatter, seeds 0-29, no seed-scatter table (the
    interval from the residuals, 2 dof): never 'reproduced'; mostly 'not reproduced' for Rmin^-2, often
    'undecided' for Rmin^-0.5, the harder alternative to tell."""
    law = lambda inv: 3600.0 * (inv / inv[0]) ** (-p)  # noqa: E731
    words = [verdicts(discs(pmax=law, rel=0.02, seed=s))["linear_pmax"].verdict for s in range(30)]
    assert "reproduced" not in words
    assert sum(w == "not reproduced" for w in words) >= rejected
    # the former R^2 test passed them
    _, _, r2 = brazilian.linear_fit(1 / np.array([RMAX / g for g in G]), law(np.array(G) / RMAX))
    assert r2 > 0.95


def test_pmax_linear_with_the_seed_scatter_of_esys_is_undecided():
    """The same linear Pmax, but ESyS's seed scatter (about 20 % at g200): the curvature test cannot decide."""
    v = verdicts(discs(), scatter({"Pmax_N": (3657.0, 0.2)}))
    assert v["linear_pmax"].verdict.startswith("undecided")
    assert "seed sd 20.0 %" in v["linear_pmax"].uncertainty


def test_constant_pmax_is_not_strong():
    v = verdicts(discs(pmax=lambda inv: np.full(len(inv), 5000.0)))
    assert v["strong"].verdict == "not reproduced"
    assert v["linear_pmax"].verdict != "reproduced"


def test_strong_pmax_undecided_when_the_band_reaches_the_threshold():
    law = lambda inv: 3600.0 * (inv / inv[0]) ** 0.35  # noqa: E731   ratio 1.58 over 2-7.41
    v = verdicts(discs(pmax=law, rel=0.0), scatter({"Pmax_N": (3600.0, 0.15)}))
    assert v["strong"].verdict.startswith("undecided")


def test_dc_growing_with_rmax_over_rmin_is_not_weak():
    v = verdicts(discs(d_c=lambda g: 1.0e-4 * g / 2))
    assert v["dc"].verdict == "not reproduced"


@pytest.mark.parametrize("p", [0.5, 2.0])
def test_epot_as_a_power_of_g_is_not_linear(p):
    law = lambda g: 0.3 * (g / 2.0) ** p  # noqa: E731
    words = [verdicts(discs(epot=law, rel=0.02, seed=s))["linear_epot"].verdict for s in range(30)]
    assert "reproduced" not in words


def test_gamma_at_small_displacement_not_elastic():
    n = len(G)
    assert verdicts(discs(elastic_gamma_over_W=[0.2] * n))["elastic"].verdict == "not reproduced"
    assert verdicts(discs(elastic_bonds_broken=[3] * n))["elastic"].verdict == "partly reproduced"


def test_gamma_falling_is_not_monotone():
    n = len(G)
    v = verdicts(discs(gamma_drawdown_over_gamma_dc=[0.3] * n))
    assert v["gamma"].verdict == "not reproduced"
    v = verdicts(discs(gamma_dc_over_W=[0.001] * n))   # no non-elastic transfer
    assert v["gamma"].verdict == "not reproduced"


def test_linear_energy_growth_is_not_square():
    assert verdicts(discs(epot_exponent=[1.0] * len(G)))["square"].verdict == "not reproduced"
    band = verdicts(discs(epot_exponent=[2.15] * len(G)), scatter({"epot_exponent": (2.15, 0.05)}))["square"]
    assert band.verdict.startswith("undecided")


def test_uniformly_scattered_breaks_are_no_central_crack():
    share = brazilian.band_area_fraction()
    assert verdicts(discs(breaks_in_band=[share] * len(G)))["crack"].verdict == "not reproduced"


def test_range_short_of_the_study_is_said():
    v = verdicts(discs(g=G[:4]))
    assert "short of the study's range: only to 5" in v["linear_pmax"].range_ours


def test_one_disc_and_two_discs():
    one = verdicts(discs(g=G[:1]))
    for k in ("linear_pmax", "strong", "dc", "linear_epot"):
        assert one[k].verdict == "not applicable (one disc)"
    two = verdicts(discs(g=G[:2]))
    assert two["linear_pmax"].verdict == "not testable here"   # a curvature needs 4 discs
    assert two["strong"].verdict in ("reproduced", "partly reproduced", "not reproduced")


def test_claims_without_scatter_argument_still_work():
    assert len(brazilian.claims(discs(), FIGURES)) == 8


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
