"""Macro parameters and energy shares of one uniaxial compression record (study Section 4.2).

    python -m analysis.uniaxial results/runs/uniaxial_compression/d2260_t07.h5

Definitions (stated here once, used by the tables):
- Fit window: the pre-peak records with axial stress between FIT_LOW and FIT_HIGH of the peak stress.
- Macro Young's modulus: least-squares slope of axial stress against the gauge-zone axial strain
  (particle layers at 1/4 and 3/4 height, away from the platen contacts) in the fit window.
  The slope against the platen strain is reported too (`macro_young_platen`).
- Macro Poisson's ratio, as the study: macro E divided by the slope of axial stress against the
  diametral strain (mantle particles of the middle half) in the same window.
- Broke: the run stopped at failure (stress fell below the stop fraction of its peak after the peak).
- Breaking range (study Fig. 12): from the first record at or above BREAK_START of the peak stress
  to the end of the run (the failure stop). Energy shares are the time averages over that range of
  each component, as percent of the averaged total (study's Steps 1-3).
"""
import argparse
import json

import numpy as np

from analysis.records import breaking_rule, engine_model, read_record

FIT_LOW, FIT_HIGH = 0.10, 0.50
BREAK_START = 0.90
POTENTIAL = ["E_bending", "E_normal", "E_shear", "E_twisting"]
KINETIC = ["Ek_linear", "Ek_rotational"]


def linear_fit(x, y):
    """Slope, intercept and R^2 of a least-squares line."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2 or np.ptp(x) == 0:
        return float("nan"), float("nan"), float("nan")
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    total = np.sum((y - y.mean()) ** 2)
    return float(slope), float(intercept), float(1 - np.sum(residual ** 2) / total) if total > 0 else 1.0


def fit_window(stress):
    """Indices of the pre-peak records with FIT_LOW <= stress/peak <= FIT_HIGH."""
    stress = np.asarray(stress, float)
    peak_index = int(np.argmax(stress))
    peak = stress[peak_index]
    index = np.arange(peak_index + 1)
    return index[(stress[: peak_index + 1] >= FIT_LOW * peak) & (stress[: peak_index + 1] <= FIT_HIGH * peak)]


def macro_elastic(strain_axial, strain_diametral, stress):
    """(E, nu, R^2 of the E fit, window size) from the curves, with the module's definitions."""
    window = fit_window(stress)
    e, _, r2 = linear_fit(np.asarray(strain_axial)[window], np.asarray(stress)[window])
    slope_d, _, _ = linear_fit(np.asarray(strain_diametral)[window], np.asarray(stress)[window])
    nu = e / slope_d if slope_d and np.isfinite(slope_d) else float("nan")
    return e, nu, r2, len(window)


def breaking_range(stress):
    """Indices of the breaking range: first record >= BREAK_START x peak, to the end."""
    stress = np.asarray(stress, float)
    start = int(np.argmax(stress >= BREAK_START * stress.max()))
    return np.arange(start, len(stress))


def shares(series, columns, index):
    """Percent share of each column in the sum of the columns' time averages over `index`."""
    means = {c: float(np.mean(series[c].to_numpy()[index])) for c in columns}
    total = sum(means.values())
    return {c: 100.0 * v / total if total > 0 else float("nan") for c, v in means.items()}


def analyse(path):
    """Everything the tables need from one record, as a flat dict."""
    record = read_record(path)
    s = record.series
    a = record.attrs
    p = record.params
    broke = a.get("stop_reason", "").startswith("failure")
    result = {
        "set_id": p.get("set_id"),
        "status": a.get("status"),
        "stop_reason": a.get("stop_reason"),
        "broke": broke,
        "density": p.get("density"),
        "micro_young_Pa": p.get("young_Pa"),
        "micro_poisson": p.get("poisson"),
        "cohesion_Pa": p.get("cohesion_Pa"),
        "tan_angle": p.get("tan_angle"),
        "particles": a.get("particles"),
        "engine_model": engine_model(a, p),
        "breaking_rule": breaking_rule(p),
        "bonds_initial": a.get("bonds_initial"),
        "steps": a.get("steps"),
        "wall_seconds": a.get("wall_seconds"),
        "dt": a.get("dt"),
        "dt_fraction": a.get("dt_fraction"),
        "dt_bound_eq21": a.get("dt_bound_eq21"),
        "dt_bound_pwave": a.get("dt_bound_pwave"),
        "dt_bound_network": a.get("dt_bound_network"),
        "dt_limited_by": a.get("dt_limited_by"),
        "velocity_over_c": a.get("velocity_over_c"),
        "wave_transits_to_peak": a.get("wave_transits_to_peak"),
        "yade_version": a.get("yade_version"),
    }
    if len(s) < 3:
        return result
    stress = s.stress_axial.to_numpy()
    e, nu, r2, n = macro_elastic(s.strain_axial_gauge, s.strain_diametral, stress)
    e_platen, _, _, _ = macro_elastic(s.strain_axial, s.strain_diametral, stress)
    peak = int(np.argmax(stress))
    result.update({
        "macro_young_Pa": e,
        "macro_poisson": nu,
        "macro_young_fit_r2": r2,
        "fit_points": n,
        "macro_young_platen_Pa": e_platen,
        "peak_stress_Pa": float(stress[peak]),
        "strain_at_peak": float(s.strain_axial.iloc[peak]),
        "bonds_broken_fraction": 1.0 - float(s.bonds_intact.iloc[-1]) / float(s.bonds_intact.iloc[0]),
    })
    if broke:
        window = breaking_range(stress)
        result.update({f"share_{c}": v for c, v in shares(s, POTENTIAL, window).items()})
        result.update({f"share_{c}": v for c, v in shares(s, KINETIC, window).items()})
        result["breaking_range_records"] = len(window)
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", nargs="+")
    args = parser.parse_args()
    for path in args.records:
        print(json.dumps(analyse(path), default=str))


if __name__ == "__main__":
    main()
