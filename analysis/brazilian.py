"""Per-run values of the Brazilian disc test (study Section 4.3) and the claims of its Figs. 17, 19-23.

    python -m analysis.brazilian results/runs/brazilian/brazilian_g200.h5 ...   (prints one line a run)

Units are SI: load P in N, displacement d of the upper plate in m, energies in J, stresses in Pa.
Definitions (docs/brazilian.md):
- Pmax: the largest recorded load on the upper plate; d_c: the plate displacement at that record.
- Epot = E_bond + E_contact + E_plate (intact bonds, frictional particle contacts, plate contacts);
  Ekin = Ek_linear + Ek_rotational; Gamma = W - (Ekin + Epot), W the work of the upper plate.
- sigma_t = P/(pi R L) = 2 P/(pi D t) (Eq. 26) with the nominal disc diameter D and thickness t.
- Nucleation site: the bonds broken in the records up to and including the one in which the first
  1 % of all the run's broken bonds had broken (ties within that record included; at least one bond),
  given by their mean distance from the disc centre r/R, mean |y|/R (y: the loading axis) and |x|/R.
"""
import argparse
import math

import numpy as np

from analysis.claim_stats import (SEED_SD_FACTOR, band_text, bounded_verdict, curvature,
                                  curvature_verdict, undecided)
from analysis.records import breaking_rule, engine_model, read_record

ELASTIC_CHECK = 0.25      # "small displacement": d = 0.25 d_c
NUCLEATION_SHARE = 0.01   # the first 1 % of broken bonds
BAND = 0.25               # the loading-plane band |x| < BAND R (the main crack of Fig. 17)
# The study's discs (Table 8, read in MPa as config brazilian.units): a run is a study twin if it has this
# material and one of the study's Rmax/Rmin (Fig. 18: Rmin 0.1, 0.08, 0.06, 0.04, 0.027 mm at Rmax 0.2 mm).
STUDY_MATERIAL = {"young_Pa": 1.0e11, "cohesion_Pa": 1.0e9, "poisson": 0.25, "tan_angle": 1.0}
STUDY_RMAX_OVER_RMIN = (2.0, 2.5, 0.2 / 0.06, 5.0, 0.2 / 0.027)
NO_STUDY = "no study value"


def study_twin(params):
    """Whether a run is one of the study's discs (its material and one of its Rmax/Rmin), else a disc of one's own."""
    rmin, rmax = params["radius_range"]
    same = all(abs(params.get(k, float("nan")) - v) <= 1e-9 * abs(v) for k, v in STUDY_MATERIAL.items())
    return same and any(abs(rmax / rmin / g - 1) < 0.01 for g in STUDY_RMAX_OVER_RMIN)


def tensile_strength(load, diameter, thickness):
    """Eq. 26: sigma_t = P / (pi R L) = 2 P / (pi D t) (Pa for N and m)."""
    return 2.0 * load / (math.pi * diameter * thickness)


def band_area_fraction(band=BAND):
    """Share of a disc's area within |x| < band R: what uniformly scattered breaks would give."""
    a = band
    return 2.0 / math.pi * (a * math.sqrt(1.0 - a * a) + math.asin(a))


def linear_fit(x, y):
    """Least-squares line y = slope x + intercept; returns (slope, intercept, R^2); R^2 is NaN below 3 points."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2:
        return float("nan"), float("nan"), float("nan")
    slope, intercept = np.polyfit(x, y, 1)
    if len(x) < 3:
        return float(slope), float(intercept), float("nan")
    residual = y - (slope * x + intercept)
    total = np.sum((y - y.mean()) ** 2)
    r2 = 1.0 - np.sum(residual ** 2) / total if total > 0 else float("nan")
    return float(slope), float(intercept), float(r2)


def relative_spread(values):
    """(max - min) / mean."""
    v = np.asarray(values, float)
    return float((v.max() - v.min()) / v.mean()) if len(v) else float("nan")


def energies(series):
    """Add Ekin, Epot (J) to a record's series (a DataFrame, returned modified)."""
    s = series.copy()
    s["Ekin"] = s.Ek_linear + s.Ek_rotational
    s["Epot"] = s.E_bond + s.E_contact + s.E_plate
    return s


def nucleation(breaks, radius, share=NUCLEATION_SHARE):
    """Where the first `share` of the broken bonds lie (see the module docstring)."""
    if len(breaks) == 0:
        return {"nucleation_bonds": 0, "nucleation_r_over_R": np.nan, "nucleation_absy_over_R": np.nan,
                "nucleation_absx_over_R": np.nan, "nucleation_site": "no break"}
    order = np.argsort(breaks[:, 0], kind="stable")
    b = breaks[order]
    m = max(1, int(math.ceil(share * len(b))))
    first = b[b[:, 0] <= b[m - 1, 0]]
    x, y = first[:, 2] / radius, first[:, 3] / radius
    r, absy, absx = float(np.mean(np.hypot(x, y))), float(np.mean(np.abs(y))), float(np.mean(np.abs(x)))
    if r < 1.0 / 3.0:
        site = "centre"
    elif absy > 2.0 / 3.0 and absx < 1.0 / 3.0:
        site = "near the plates"
    elif absx < BAND:
        site = "on the loading diameter, between centre and plates"
    else:
        site = "off the loading diameter"
    return {"nucleation_bonds": int(len(first)), "nucleation_r_over_R": r, "nucleation_absy_over_R": absy,
            "nucleation_absx_over_R": absx, "nucleation_site": site}


def analyse(path):
    """Per-run values of one record (a dict); `series` (with Ekin, Epot) and `breaks` ride along."""
    rec = read_record(path)
    p, a = rec.params, rec.attrs
    s = energies(rec.series)
    rmin, rmax = p["radius_range"]
    diameter, thickness = a["disc_diameter"], a["disc_thickness"]
    breaks = rec.datasets.get("breaks", np.zeros((0, 5)))
    k = int(s.load.values.argmax())
    d_c = float(s.displacement.iloc[k])
    pmax = float(s.load.iloc[k])
    early = s[s.displacement >= ELASTIC_CHECK * d_c].iloc[0]
    before = s[(s.displacement >= ELASTIC_CHECK * d_c) & (s.displacement <= d_c)]
    gamma = before.Gamma.values
    drawdown = float(np.max(np.maximum.accumulate(gamma) - gamma)) if len(gamma) else np.nan
    in_band = float(np.mean(np.abs(breaks[:, 2]) < BAND * diameter / 2)) if len(breaks) else np.nan
    twin = study_twin(p)
    row = {
        "run_id": p["run_id"],
        "rmax_over_rmin": rmax / rmin,
        "rmin_m": rmin,
        "rmax_m": rmax,
        "study_rmin_m": rmin * p["study_rmax"] / rmax if twin else np.nan,
        "particles": int(a["particles"]),
        "bonds_initial": int(a["bonds_initial"]),
        "coordination_number": 2.0 * a["bonds_initial"] / a["particles"],  # bonds per particle x 2
        "packer": a["packing"].get("packer", "grown"),
        "engine_model": engine_model(a, p),
        "breaking_rule": breaking_rule(p),
        "solid_fraction": float(a["packing"]["solid_fraction"]),
        "Pmax_N": pmax,
        "d_c_m": d_c,
        "d_c_over_D": d_c / diameter,
        "Epot_dc_J": float(s.Epot.iloc[k]),
        "E_bond_dc_J": float(s.E_bond.iloc[k]),
        "Ekin_dc_J": float(s.Ekin.iloc[k]),
        "W_dc_J": float(s.W_external.iloc[k]),
        "Gamma_dc_J": float(s.Gamma.iloc[k]),
        "sigma_t_Pa": tensile_strength(pmax, diameter, thickness),
        "sigma_t_over_cohesion": tensile_strength(pmax, diameter, thickness) / p["cohesion_Pa"],
        "bonds_broken_at_dc": int(s.bonds_broken.iloc[k]),
        "bonds_broken_final": int(s.bonds_broken.iloc[-1]),
        "load_final_over_Pmax": float(s.load.iloc[-1] / pmax),
        "load_imbalance_at_dc": float(abs(s.load.iloc[k] - s.load_lower.iloc[k]) / pmax),
        "elastic_gamma_over_W": float(abs(early.Gamma) / early.W_external) if early.W_external > 0 else np.nan,
        "elastic_bonds_broken": int(early.bonds_broken),
        "gamma_dc_over_W": float(s.Gamma.iloc[k] / s.W_external.iloc[k]),
        "gamma_drawdown_over_gamma_dc": drawdown / float(s.Gamma.iloc[k]) if s.Gamma.iloc[k] > 0 else np.nan,
        "epot_exponent": epot_exponent(s, d_c),
        "breaks_in_band": in_band,
        "disc_diameter_m": diameter,
        "disc_thickness_m": thickness,
        "dt_s": a["dt"],
        "dt_limited_by": a.get("dt_limited_by", ""),
        "steps": int(a["steps"]),
        "wall_seconds": float(a["wall_seconds"]),
        "status": a["status"],
        "stop_reason": a["stop_reason"],
        "verdict": "study disc (Table 8 material; the study prints no per-disc numbers: see the claims)"
        if twin else NO_STUDY,
    }
    row.update(nucleation(breaks, diameter / 2))
    row["series"] = s
    row["breaks"] = breaks
    row["final_positions"] = rec.datasets.get("final_positions")
    row["radii"] = rec.datasets.get("radii")
    row["broken_per_particle"] = rec.datasets.get("broken_per_particle")
    return row


def epot_exponent(s, d_c, lo=0.2, hi=0.8):
    """Slope of log Epot against log d over lo d_c <= d <= hi d_c (2 for harmonic loading, Fig. 21)."""
    w = s[(s.displacement >= lo * d_c) & (s.displacement <= hi * d_c) & (s.Epot > 0)]
    if len(w) < 3:
        return float("nan")
    return float(np.polyfit(np.log(w.displacement), np.log(w.Epot), 1)[0])


# ---------------------------------------------------------------------------------------------
# Claims (Section 4.3.3). Thresholds are fixed here, before any comparison; every number a verdict reads carries
# its uncertainty band (claim_stats.SEED_SD_FACTOR x its seed sd, analysis/uncertainty.py) and a verdict holds only
# if it holds over the whole band ('undecided (why)' otherwise, claim_stats.bounded_verdict).
STRONG_PMAX = (1.5, 1.1)        # Pmax(largest Rmax/Rmin) / Pmax(smallest): strong / some dependence
WEAK_DC = 0.25                  # relative spread (max-min)/mean of d_c that counts as weak
ELASTIC_GAMMA = (0.02, 0.10)    # |Gamma|/W at 0.25 d_c: near zero / small
MONOTONE = 0.05                 # largest fall of Gamma below its running maximum, / Gamma(d_c)
NONELASTIC = 0.01               # Gamma(d_c)/W(d_c) above which non-elastic transfer is visible
EXPONENT = ((1.8, 2.2), (1.5, 2.5))
BAND_SHARE = 0.5                # share of broken bonds in the loading-plane band for a central crack
STUDY_RANGE = (min(STUDY_RMAX_OVER_RMIN), max(STUDY_RMAX_OVER_RMIN))
SCENE = "brazilian"             # the scene's name in the seed-scatter table
CURVATURE_TEST = ("curvature test (claim_stats.curvature): fit {y} = a + b u + c u^2, u = {x} mapped onto [-1, 1] "
                  "(points weighted by 1/seed sd where measured); not reproduced if c's 95 % interval excludes 0; "
                  "reproduced only if it holds 0 and excludes the c of {y} = a + b ({x})^0.5 and = a + b ({x})^2 fitted "
                  "to the same points; else undecided; fewer than 4 runs: not testable here")


def _few(n):
    """Verdict of a claim across discs when there are too few stable runs (one disc: a material of one's own)."""
    return "not applicable (one disc)" if n == 1 else "not testable here"


def _empty_scatter():
    from analysis.uncertainty import SeedScatter

    return SeedScatter()


def _sds(scatter, quantity, runs):
    """Each run's seed sd of `quantity` (its own seeds, else its value x the pooled relative sd)."""
    return np.array([scatter.sd(SCENE, quantity, r["run_id"], r[quantity]) for r in runs], float)


def _uncertainty(scatter, quantity, *args):
    return scatter.band_note(SCENE, quantity, *args)


def _range_texts(g):
    study = (f"Rmax/Rmin {STUDY_RANGE[0]:.3g}-{STUDY_RANGE[1]:.3g} ({len(STUDY_RMAX_OVER_RMIN)} discs, Rmin 0.1-0.027 "
             "mm at Rmax 0.2 mm)")
    if not len(g):
        return study, "no stable run"
    ours = f"Rmax/Rmin {g.min():.3g}-{g.max():.3g} ({len(g)} runs)"
    short = [f"from {g.min():.3g}" if g.min() > STUDY_RANGE[0] * 1.01 else "",
             f"to {g.max():.3g}" if g.max() < STUDY_RANGE[1] * 0.99 else ""]
    short = " and ".join(s for s in short if s)
    return study, ours + (f"; short of the study's range: only {short}" if short else "")


def _count_verdict(lo_passes, hi_passes, n, partly_if):
    """Verdict of 'every run passes' from the runs that pass over their whole band (lo_passes) and those that pass
    somewhere in it (hi_passes): the verdict must be the same at both ends, else undecided."""
    def rule(k):
        return "reproduced" if k == n else "partly reproduced" if partly_if(k) else "not reproduced"
    lo, hi = rule(lo_passes), rule(hi_passes)
    if lo == hi:
        return lo
    return undecided(f"{hi_passes - lo_passes} of {n} runs within their seed band of the threshold")


def _curvature_row(x, y, sigma):
    curv = curvature(x, y, None if sigma is None or not np.all(np.isfinite(sigma)) else sigma)
    return curv, curvature_verdict(curv)


def claims(rows, figures, scatter=None):
    """Claims table rows (dicts with CLAIM_COLUMNS) from the stable runs' per-run values; `scatter` is the seed
    scatter (analysis.uncertainty.SeedScatter; None: nothing measured)."""
    scatter = _empty_scatter() if scatter is None else scatter
    ok = sorted([r for r in rows if r["status"] == "ok"], key=lambda r: r["rmax_over_rmin"])
    n = len(ok)
    g = np.array([r["rmax_over_rmin"] for r in ok])
    inv_rmin = np.array([1.0 / r["rmin_m"] for r in ok])
    pmax = np.array([r["Pmax_N"] for r in ok])
    d_c = np.array([r["d_c_m"] for r in ok])
    epot = np.array([r["Epot_dc_J"] for r in ok])
    fig23, fig19, fig22, fig21, fig17 = (figures[k] for k in ("scaling", "load", "gamma", "energies", "disc"))
    range_study, range_ours = _range_texts(g)
    ranges = {"range_study": range_study, "range_ours": range_ours}
    out = []

    slope, intercept, r2 = linear_fit(inv_rmin, pmax)
    sd_p = _sds(scatter, "Pmax_N", ok)
    curv, verdict = _curvature_row(inv_rmin, pmax, sd_p)
    out.append({
        "claim": "Pmax is linear in 1/Rmin at fixed Rmax (Fig. 23)",
        "study": "'almost perfectly linear' (Fig. 23; no numbers printed)",
        "ours": (f"Pmax = {slope:.4g} N m x (1/Rmin) + {intercept:.4g} N ({n} runs); " + curv.text()) if n >= 2
        else "no stable run" if n == 0 else "one run",
        "uncertainty": _uncertainty(scatter, "Pmax_N", "the curvature's interval from each point's seed sd, "
                                    "widened by the misfit", "the curvature's interval from the residuals alone "
                                    "(t, n - 3 dof)"),
        **ranges,
        "verdict": _few(n) if n < 2 else verdict,
        "test": CURVATURE_TEST.format(y="Pmax", x="1/Rmin"),
        "note": f"figure {fig23}; R^2 of the line {r2:.4f} (the former test, R^2 >= 0.95, also passes "
                "Pmax ~ Rmin^-0.5 and Rmin^-2 on these abscissae)",
    })

    ratio = pmax[-1] / pmax[0] if n >= 2 else np.nan
    rel = np.hypot(sd_p[-1] / pmax[-1], sd_p[0] / pmax[0]) if n >= 2 else np.nan
    band = SEED_SD_FACTOR * ratio * rel if np.isfinite(rel) else np.nan
    out.append({
        "claim": "Pmax depends strongly on Rmin: discs of smaller particles are stronger (Figs. 19, 23)",
        "study": "'strongly depend', 'significant mechanical strengthening' (no numbers printed)",
        "ours": f"Pmax(Rmax/Rmin={g[-1]:.3g}) / Pmax(Rmax/Rmin={g[0]:.3g}) = {band_text(ratio, band)}; relative "
                f"spread {relative_spread(pmax):.3f}" if n >= 2 else "fewer than 2 stable runs",
        "uncertainty": _uncertainty(scatter, "Pmax_N", "the ratio's band from both ends' sd (independent seeds)"),
        **ranges,
        "verdict": _few(n) if n < 2 else bounded_verdict(ratio, band, *STRONG_PMAX),
        "test": f"ratio of the largest to the smallest Rmax/Rmin's Pmax: reproduced if ratio - band >= "
                f"{STRONG_PMAX[0]}, partly if the band lies in [{STRONG_PMAX[1]}, {STRONG_PMAX[0]}), not reproduced "
                f"if ratio + band < {STRONG_PMAX[1]}, else undecided",
        "note": f"figure {fig19}",
    })

    spread_dc, spread_p = (relative_spread(d_c), relative_spread(pmax)) if n >= 2 else (np.nan, np.nan)
    sd_dc = _sds(scatter, "d_c_m", ok)
    band = (SEED_SD_FACTOR * np.hypot(sd_dc[np.argmax(d_c)], sd_dc[np.argmin(d_c)]) / np.mean(d_c)
            if n >= 2 else np.nan)
    if n < 2:
        verdict = _few(n)
    else:
        verdict = bounded_verdict(spread_dc, band, WEAK_DC, above=False)
        if verdict == "reproduced" and not spread_dc < spread_p:
            verdict = "partly reproduced"
    dc_over_d = [r["d_c_over_D"] for r in ok]
    out.append({
        "claim": "The critical displacement d_c depends only weakly on Rmax/Rmin (Figs. 19, 23)",
        "study": "d_c from about 0.10 to 0.12 mm (relative spread 0.18) on D = 10 mm (d_c/D 0.010-0.012)",
        "ours": f"d_c/D {min(dc_over_d):.4f}-{max(dc_over_d):.4f}; relative spread {band_text(spread_dc, band)} "
                f"(Pmax: {spread_p:.3f})" if n >= 2 else "fewer than 2 stable runs",
        "uncertainty": _uncertainty(scatter, "d_c_m", "the spread's band from the sd of its largest and smallest "
                                                      "d_c (independent seeds)"),
        **ranges,
        "verdict": verdict,
        "test": f"relative spread (max - min) / mean of d_c: reproduced if spread + band <= {WEAK_DC} and the spread "
                f"is below Pmax's, partly if only the first, not reproduced if spread - band > {WEAK_DC}, else "
                "undecided",
        "note": f"figure {fig23}",
    })

    slope, intercept, r2 = linear_fit(g, epot)
    sd_e = _sds(scatter, "Epot_dc_J", ok)
    curv, verdict = _curvature_row(g, epot, sd_e)
    out.append({
        "claim": "The potential energy at d_c is linear in Rmax/Rmin (Fig. 23)",
        "study": "'a quite similar behaviour' to Pmax's almost perfect linearity (no numbers printed)",
        "ours": (f"Epot(d_c) = {slope:.4g} J x Rmax/Rmin + {intercept:.4g} J ({n} runs); " + curv.text()) if n >= 2
        else "no stable run" if n == 0 else "one run",
        "uncertainty": _uncertainty(scatter, "Epot_dc_J", "the curvature's interval from each point's seed sd, "
                                    "widened by the misfit", "the curvature's interval from the residuals alone "
                                    "(t, n - 3 dof)"),
        **ranges,
        "verdict": _few(n) if n < 2 else verdict,
        "test": CURVATURE_TEST.format(y="Epot(d_c)", x="Rmax/Rmin"),
        "note": f"figure {fig23}; Epot = bonds + particle contacts + plate contacts; R^2 of the line {r2:.4f} (the "
                "former R^2 test could not tell a line from x^0.5 or x^2)",
    })

    elastic = np.array([r["elastic_gamma_over_W"] for r in ok], float)
    worst_i = int(np.nanargmax(elastic)) if n and np.isfinite(elastic).any() else None
    worst = elastic[worst_i] if worst_i is not None else np.nan
    sd_el = _sds(scatter, "elastic_gamma_over_W", ok)
    band = SEED_SD_FACTOR * sd_el[worst_i] if worst_i is not None else np.nan
    broken = max((r["elastic_bonds_broken"] for r in ok), default=0)
    verdict = bounded_verdict(worst, band, ELASTIC_GAMMA[0], ELASTIC_GAMMA[1], above=False)
    if verdict == "reproduced" and broken > 0:
        verdict = "partly reproduced"
    out.append({
        "claim": "Elastic regime first: at small displacement the load's work is all stored, Gamma ~ 0, "
                 "no bond breaks (Figs. 20, 22)",
        "study": "'for small, elastic deformations ... Gamma vanishes'; 'no particle bond breaking'",
        "ours": f"largest |Gamma|/W at d = {ELASTIC_CHECK} d_c over the runs: {band_text(worst, band, '{:.2e}')}; "
                f"bonds broken there: at most {broken}",
        "uncertainty": _uncertainty(scatter, "elastic_gamma_over_W", "the band of the worst run"),
        **ranges,
        "verdict": verdict,
        "test": f"reproduced if |Gamma|/W + band <= {ELASTIC_GAMMA[0]} and no bond broke, partly if it is "
                f"<= {ELASTIC_GAMMA[1]} over the whole band (or bonds broke), not reproduced if |Gamma|/W - band > "
                f"{ELASTIC_GAMMA[1]}, else undecided",
        "note": f"figure {fig22}",
    })

    sd_g = _sds(scatter, "gamma_dc_over_W", ok)
    sd_dd = _sds(scatter, "gamma_drawdown_over_gamma_dc", ok)
    per_run = []
    for r, s1, s2 in zip(ok, sd_g, sd_dd):
        a = bounded_verdict(r["gamma_dc_over_W"], SEED_SD_FACTOR * s1, NONELASTIC)
        b = bounded_verdict(r["gamma_drawdown_over_gamma_dc"], SEED_SD_FACTOR * s2, MONOTONE, above=False)
        per_run.append((a == b == "reproduced",
                        all(v == "reproduced" or v.startswith("undecided") for v in (a, b))))
    lo = sum(p for p, _ in per_run)
    hi = sum(q for _, q in per_run)
    out.append({
        "claim": "Gamma grows monotonically with displacement before failure (non-elastic transfer, Fig. 22)",
        "study": "'At the intermediate loading stage a monotonic increase of Gamma'",
        "ours": "Gamma(d_c)/W(d_c) " + ", ".join(f"{r['gamma_dc_over_W']:.3f}" for r in ok)
                + "; largest fall below its running maximum / Gamma(d_c) "
                + ", ".join(f"{r['gamma_drawdown_over_gamma_dc']:.3f}" for r in ok)
                + f" (Rmax/Rmin ascending); {lo} of {n} runs pass over their whole band"
                + (f", {hi - lo} within their band" if hi > lo else ""),
        "uncertainty": _uncertainty(scatter, "gamma_dc_over_W", "each run's band")
                       + "; " + _uncertainty(scatter, "gamma_drawdown_over_gamma_dc", "each run's band"),
        **ranges,
        "verdict": "not testable here" if n == 0 else _count_verdict(lo, hi, n, lambda k: 2 * k >= n),
        "test": f"a run passes if Gamma(d_c)/W(d_c) - band >= {NONELASTIC} and the fall on [{ELASTIC_CHECK} d_c, "
                f"d_c] + band <= {MONOTONE} Gamma(d_c); reproduced if every run passes, partly if half do; "
                "undecided if runs within their band change the verdict",
        "note": f"figure {fig22}",
    })

    expo = np.array([r["epot_exponent"] for r in ok], float)
    sd_x = SEED_SD_FACTOR * _sds(scatter, "epot_exponent", ok)
    sd_x = np.where(np.isfinite(sd_x), sd_x, 0.0)

    def level(lo_e, hi_e, whole):
        """2: in the first range, 1: in the second, 0: outside; whole: the whole band, else any of it."""
        for k, (a, b) in enumerate(EXPONENT):
            if (a <= lo_e and hi_e <= b) if whole else (lo_e <= b and hi_e >= a):
                return 2 - k
        return 0
    finite = np.isfinite(expo)
    if not finite.any():
        verdict = "not testable here"
    else:
        words = {2: "reproduced", 1: "partly reproduced", 0: "not reproduced"}
        worst_level = min(level(e - s, e + s, True) for e, s in zip(expo[finite], sd_x[finite]))
        best_level = min(level(e - s, e + s, False) for e, s in zip(expo[finite], sd_x[finite]))
        verdict = (words[worst_level] if worst_level == best_level else
                   undecided(f"the exponents' bands reach from '{words[worst_level]}' to '{words[best_level]}'"))
    out.append({
        "claim": "The potential energy grows as the square of the displacement at small and intermediate "
                 "loads (Fig. 21)",
        "study": "'a change in the total potential energy should be proportional to the squared sample "
                 "deformation. Such a behavior is indeed visible'",
        "ours": "log-log slope of Epot vs d on [0.2, 0.8] d_c: "
                + ", ".join(band_text(e, s, "{:.2f}") if s > 0 else f"{e:.2f}" for e, s in zip(expo, sd_x))
                + " (Rmax/Rmin ascending)",
        "uncertainty": _uncertainty(scatter, "epot_exponent", "each run's band"),
        **ranges,
        "verdict": verdict,
        "test": f"reproduced if every slope's band lies in {list(EXPONENT[0])}, partly if in {list(EXPONENT[1])}, "
                "not reproduced if one lies outside it; undecided if the bands reach across a bound",
        "note": f"figure {fig21}",
    })

    shares = np.array([r["breaks_in_band"] for r in ok], float)
    sd_b = SEED_SD_FACTOR * _sds(scatter, "breaks_in_band", ok)
    sd_b = np.where(np.isfinite(sd_b), sd_b, 0.0)
    lo_pass = shares - sd_b >= BAND_SHARE
    hi_pass = shares + sd_b >= BAND_SHARE
    words = lambda passes: ("reproduced" if np.all(passes) else "partly reproduced" if np.any(passes)  # noqa: E731
                            else "not reproduced")
    sites = "; ".join(f"{r['run_id']}: {r['nucleation_site']} (r/R {r['nucleation_r_over_R']:.2f}, "
                      f"|y|/R {r['nucleation_absy_over_R']:.2f})" for r in ok)
    out.append({
        "claim": "A main tensile crack splits the disc along the loading diameter (Figs. 16, 17)",
        "study": "Fig. 17: 'the creation of a tensile crack ... in the middle of the sample'; the study "
                 "discusses centre vs near-surface nucleation (Hudson et al. 1972) without a number",
        "ours": "share of broken bonds within |x| < R/4 of the loading diameter: "
                + ", ".join(band_text(b, s, "{:.2f}") if s > 0 else f"{b:.2f}" for b, s in zip(shares, sd_b))
                + f" (uniform scatter: {band_area_fraction():.2f}); first 1 % of breaks: " + sites,
        "uncertainty": _uncertainty(scatter, "breaks_in_band", "each run's band"),
        **ranges,
        "verdict": ("not testable here" if n == 0 else words(lo_pass) if words(lo_pass) == words(hi_pass)
                    else undecided("runs within their seed band of the threshold")),
        "test": f"reproduced if every run has share - band >= {BAND_SHARE} of its breaks in the band, partly if "
                "some run has, not reproduced if none reaches it; undecided if the bands change the verdict",
        "note": f"figure {fig17}",
    })
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", nargs="+")
    for path in parser.parse_args().records:
        r = analyse(path)
        print(f"{r['run_id']}: Rmax/Rmin {r['rmax_over_rmin']:.3g}, {r['particles']} particles, "
              f"Pmax {r['Pmax_N']:.4g} N at d_c {r['d_c_m']:.4g} m, sigma_t {r['sigma_t_Pa']:.4g} Pa, "
              f"Epot(d_c) {r['Epot_dc_J']:.4g} J, {r['status']}: {r['stop_reason']}")


if __name__ == "__main__":
    main()
