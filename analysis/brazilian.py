"""Per-run values of the Brazilian disc test (study Section 4.3); its claims: analysis/claims/brazilian.py.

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
