"""The headline at the study's resolution: macro E / micro E against cylinder radius / Rmax, extrapolated to the study's.

    python -m analysis.sample_size --records R1.h5 ... --benchmarks B1.tsv ... --reference reference \
        --settings '{"study_radius_over_rmax": 16.67, "tolerance": 0.15, "insert_fails_default": 1000}' \
        --csv results/tables/uniaxial_sample_size.csv --md results/tables/uniaxial_sample_size.md \
        --figure results/figures/uniaxial_sample_size.png \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

The study's headline, macro E / micro E 4.85 (the median over its 39 sets of Tables 2 and 4), comes from a cylinder of
radius 50 mm at radii 0.3-3 mm: radius / Rmax 16.7. Ours are elastic runs (rules/sample_size.smk) of one set on
GenGeo cylinders of the same Rmax/Rmin 10 at radius / Rmax 3.3 and up. Definitions (each run gives all four):
- strain: `platen` = the platens' displacement over the sample height (the study's Eq. 22, record `strain_axial`);
  `gauge` = the gauge zone's (particle layers at 1/4 and 3/4 height, `strain_axial_gauge`);
- stress: `mean` = the mean of the two platens' forces over the cross-section pi R^2 (record `stress_axial`);
  `sum` = the sum of both platens' forces over one area, as ESyS-Particle's tutorial post-processes a wall test
  (2 x `mean`);
- macro E: the slope of stress against strain over the fit window of analysis/uniaxial.py (the records with stress
  between 10 % and 50 % of the largest).
Extrapolation: per engine and definition a least-squares line y = a + b / x in u = 1/x (x = radius / Rmax; a surface
layer of fixed thickness in Rmax changes the ratio by a share ~ 1/x), its value at the study's x and the 95 %
confidence interval of that value (t with n - 2 dof; two sizes give a line but no interval). Verdict: 'reproduced'
only if the study's 4.85 lies within our extrapolated value +- (tolerance x the value + the 95 % half-width);
'undecided (...)' when there is no interval (two sizes); 'not reproduced' otherwise. Runs on packings of another
GenGeo insert_fails than the default (the count-density test) are table rows but not fit points.
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from analysis.claim_stats import LEVEL, undecided  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.tables import add_provenance_argument, provenance, save_figure, write_table  # noqa: E402
from analysis.uniaxial import analyse  # noqa: E402
from analysis.uniaxial_tables import study_tables  # noqa: E402

# (column, strain, stress, factor on the mean-force ratio); the Eq. 22 strain is the platens'
DEFINITIONS = [
    ("ratio_platen_mean", "platen (Eq. 22)", "mean platen force / A", "macro_young_platen_Pa", 1.0),
    ("ratio_platen_sum", "platen (Eq. 22)", "sum of both platens / A (tutorial)", "macro_young_platen_Pa", 2.0),
    ("ratio_gauge_mean", "gauge zone", "mean platen force / A", "macro_young_Pa", 1.0),
    ("ratio_gauge_sum", "gauge zone", "sum of both platens / A (tutorial)", "macro_young_Pa", 2.0),
]


def benchmark_seconds(path):
    """(wall s, cpu s) of a Snakemake benchmark file (nan if absent)."""
    if not path or not os.path.exists(path):
        return np.nan, np.nan
    row = pd.read_csv(path, sep="\t").iloc[0]
    return float(row["s"]), float(row.get("cpu_time", np.nan))


def run_row(path, bench=None, height_over_radius=4.0):
    result = analyse(path)
    rec = read_record(path)
    p = rec.params
    engine = p.get("sample_size_engine") or ("esys" if "esys" in str(rec.attrs.get("engine", "")).lower() else "yade")
    row = {"engine": engine, "radius_over_rmax": p["radius_over_rmax"], "insert_fails": p.get("insert_fails"),
           "set_id": result["set_id"], "particles": result["particles"], "bonds": result["bonds_initial"],
           "status": result["status"], "steps": result["steps"], "fit_points": result.get("fit_points"),
           "fit_r2": result.get("macro_young_fit_r2"), "bonds_broken_fraction": result.get("bonds_broken_fraction"),
           "last_stress_MPa": result.get("peak_stress_Pa", np.nan) / 1e6,
           # count density: particles per Rmax^3 of the cylinder's volume pi (x Rmax)^2 h
           "particles_per_rmax3": result["particles"] / (np.pi * p["radius_over_rmax"] ** 3 * height_over_radius)}
    for column, _, _, key, factor in DEFINITIONS:
        ok = result["status"] == "ok" and key in result
        row[column] = factor * result[key] / result["micro_young_Pa"] if ok else np.nan
    row["macro_poisson"] = result.get("macro_poisson", np.nan)
    row["wall_seconds"], row["cpu_seconds"] = benchmark_seconds(bench)
    row["record"] = path
    return row


def extrapolate(x, y, x0):
    """Line y = a + b u in u = 1/x (least squares, numpy lstsq): (value at x0, 95 % half-width, a, b, dof).
    x0 = inf gives the infinite-sample limit a. Half-width inf when n - 2 < 1."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0)
    u, y = 1.0 / x[keep], y[keep]
    n = len(y)
    if n < 2 or np.ptp(u) == 0:
        return np.nan, np.inf, np.nan, np.nan, max(n - 2, 0)
    design = np.column_stack([np.ones(n), u])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    g = np.array([1.0, 0.0 if np.isinf(x0) else 1.0 / x0])
    value = float(g @ coef)
    dof = n - 2
    if dof < 1:
        return value, np.inf, float(coef[0]), float(coef[1]), dof
    s2 = float(np.sum((y - design @ coef) ** 2)) / dof
    half = float(stats.t.ppf(0.5 + LEVEL / 2, dof) * np.sqrt(s2 * g @ np.linalg.inv(design.T @ design) @ g))
    return value, half, float(coef[0]), float(coef[1]), dof


def verdict(value, half, study, tolerance):
    """'reproduced' only if the study's value lies within value +- (tolerance |value| + half)."""
    if not np.isfinite(value):
        return "not testable here"
    if not np.isfinite(half):
        return undecided("two sizes give no interval of the extrapolation")
    return "reproduced" if abs(study - value) <= tolerance * abs(value) + half else "not reproduced"


def fit_table(runs, study, settings):
    x0 = settings["study_radius_over_rmax"]
    tol = settings["tolerance"]
    rows = []
    for engine, group in runs.groupby("engine"):
        group = group[group.fit_point]
        for column, strain, stress, _, _ in DEFINITIONS:
            value, half, a, b, dof = extrapolate(group.radius_over_rmax, group[column], x0)
            rows.append({"quantity": "macro E / micro E", "engine": engine, "strain": strain, "stress": stress, "sizes": len(group),
                         "radius_over_rmax": " ".join(f"{v:.3g}" for v in group.radius_over_rmax),
                         "at_study_radius_over_rmax": x0, "extrapolated": value, "half_width_95": half,
                         "lo_95": value - half, "hi_95": value + half, "limit_infinite_a": a, "slope_b": b, "dof": dof,
                         "study": study, "tolerance": tol,
                         "accepted_lo": value - tol * abs(value) - half, "accepted_hi": value + tol * abs(value) + half,
                         "verdict": verdict(value, half, study, tol)})
    # GenGeo's count density at insert_fails default, extrapolated the same way, times the study's cylinder volume
    packs = runs[runs.fit_point].drop_duplicates("radius_over_rmax")
    value, half, a, b, dof = extrapolate(packs.radius_over_rmax, packs.particles_per_rmax3, x0)
    volume = np.pi * x0 ** 3 * settings.get("height_over_radius", 4.0)
    count = settings.get("study_count", 1e5)
    rows.append({"quantity": "GenGeo particles in the study's cylinder", "engine": "gengeo",
                 "strain": "", "stress": "", "sizes": len(packs),
                 "radius_over_rmax": " ".join(f"{v:.3g}" for v in packs.radius_over_rmax),
                 "at_study_radius_over_rmax": x0, "extrapolated": value * volume, "half_width_95": half * volume,
                 "lo_95": (value - half) * volume, "hi_95": (value + half) * volume, "limit_infinite_a": a * volume,
                 "slope_b": b * volume, "dof": dof, "study": count, "tolerance": tol,
                 "accepted_lo": (value * (1 - tol) - half) * volume, "accepted_hi": (value * (1 + tol) + half) * volume,
                 "verdict": verdict(value * volume, half * volume, count, tol)})
    return pd.DataFrame(rows)


def plot(runs, fits, study, settings, path):
    x0 = settings["study_radius_over_rmax"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    colors = {"ratio_platen_mean": "C0", "ratio_platen_sum": "C1", "ratio_gauge_mean": "C2", "ratio_gauge_sum": "C3"}
    for ax, engine in zip(axes, ("yade", "esys")):
        group = runs[(runs.engine == engine) & runs.fit_point]
        other = runs[(runs.engine == engine) & ~runs.fit_point]
        xs = np.linspace(min(group.radius_over_rmax.min() if len(group) else 3, 3), x0 * 1.05, 100)
        for column, strain, stress, _, _ in DEFINITIONS:
            c = colors[column]
            if not len(group):
                continue
            ax.plot(group.radius_over_rmax, group[column], "o", color=c, label=f"{strain}, {stress}")
            if len(other):
                ax.plot(other.radius_over_rmax, other[column], "x", color=c, ms=8)
            f = fits[(fits.engine == engine) & (fits.strain == strain) & (fits.stress == stress)]
            if len(f) and np.isfinite(f.limit_infinite_a.iloc[0]):
                ax.plot(xs, f.limit_infinite_a.iloc[0] + f.slope_b.iloc[0] / xs, "-", color=c, lw=0.8)
                half = f.half_width_95.iloc[0]
                ax.errorbar([x0], [f.extrapolated.iloc[0]], yerr=[[half], [half]] if np.isfinite(half) else None,
                            fmt="s", color=c, capsize=3)
        if len(other):
            ax.plot([], [], "x", color="grey", label="x: packings of insert_fails "
                    + ", ".join(f"{f:g}" for f in sorted(other.insert_fails.unique())) + " (not fitted)")
        ax.axhline(study, color="k", ls="--", lw=1, label=f"study: {study:.2f} at {x0:.3g}")
        ax.axvline(x0, color="grey", ls=":", lw=1)
        ax.set_title(f"{engine}: fit a + b/(R/Rmax), 95 % interval at {x0:.3g}")
        ax.set_xlabel("cylinder radius / Rmax (Rmax/Rmin 10)")
        ax.set_ylim(0, max(9.5, study * 1.9))
    axes[0].set_ylabel("macro E / micro E")
    for ax in axes:
        ax.legend(fontsize=7, loc="upper right", framealpha=0.9)
    save_figure(fig, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--records", nargs="+", required=True)
    p.add_argument("--benchmarks", nargs="*", default=[], help="Snakemake benchmark files, one per record, same order")
    p.add_argument("--reference", required=True, help="the study's tables (reference/)")
    p.add_argument("--settings", required=True, help="JSON: study_radius_over_rmax, tolerance, insert_fails_default")
    p.add_argument("--csv", required=True)
    p.add_argument("--md", required=True)
    p.add_argument("--figure", required=True)
    add_provenance_argument(p)
    a = p.parse_args(argv)
    made_with = provenance(a)  # the YADE runs' model; ESyS-Particle's runs are the rows of engine 'esys'
    settings = json.loads(a.settings)
    macro_ref, _, _ = study_tables(a.reference)
    study = float((macro_ref.macro_young_GPa * 1e3 / macro_ref.micro_young_MPa).median())
    benches = a.benchmarks if len(a.benchmarks) == len(a.records) else [None] * len(a.records)
    runs = pd.DataFrame([run_row(r, b, settings.get("height_over_radius", 4.0)) for r, b in zip(a.records, benches)])
    runs["fit_point"] = runs.insert_fails == settings["insert_fails_default"]
    runs = runs.sort_values(["engine", "insert_fails", "radius_over_rmax"], ascending=[False, False, True])
    runs = runs.reset_index(drop=True)
    fits = fit_table(runs, study, settings)
    write_table(runs.drop(columns=["record"]), a.csv, a.md, provenance=made_with)
    fit_csv = a.csv.replace(".csv", "_fit.csv")
    write_table(fits, fit_csv, a.md.replace(".md", "_fit.md"), provenance=made_with)
    plot(runs, fits, study, settings, a.figure)
    pd.set_option("display.width", 250)
    print(runs.drop(columns=["record"]).to_string())
    print(fits[["quantity", "engine", "strain", "stress", "sizes", "extrapolated", "half_width_95", "limit_infinite_a", "study",
                "verdict"]].to_string())


if __name__ == "__main__":
    main()
