"""Brazilian disc test: scaling table, claims and figures (study Section 4.3, Figs. 17, 19-23).

    python -m analysis.brazilian_tables --records results/runs/brazilian/*.h5 \
        --tables results/tables --figures results/figures [--scatter results/tables/seed_scatter.csv] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

Writes brazilian_scaling.{csv,md} (one row per Rmin), brazilian_claims.{csv,md} (analysis/claims/brazilian.py;
--tier NAME=CSV adds a further tier's verdicts) and the figures brazilian_load_displacement.png (Fig. 19),
brazilian_broken_bonds.png (Fig. 20), brazilian_energies.png (Fig. 21), brazilian_gamma.png (Fig. 22),
brazilian_scaling.png (Fig. 23) and brazilian_broken_disc.png (Fig. 17). Unstable runs are listed but never enter a
fit or a claim.
"""
import dataclasses
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from analysis import brazilian  # noqa: E402
from analysis.claims import brazilian as brazilian_claims, record  # noqa: E402
from analysis.claim_stats import ALTERNATIVE_EXPONENTS, curvature  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402
from analysis.tables import provenance, save_figure, table_parser, tiers, write_table  # noqa: E402

FIGURES = {"load": "brazilian_load_displacement.png", "bonds": "brazilian_broken_bonds.png",
           "energies": "brazilian_energies.png", "gamma": "brazilian_gamma.png",
           "scaling": "brazilian_scaling.png", "disc": "brazilian_broken_disc.png"}
TITLE = "Brazilian disc test: the study's claims (Section 4.3.3)"
MM = 1e3

SCALING_COLUMNS = [
    "run_id", "rmax_over_rmin", "rmin_m", "rmax_m", "study_rmin_m", "packer", "engine_model", "breaking_rule", "particles", "bonds_initial", "coordination_number",
    "solid_fraction", "Pmax_N",
    "d_c_m", "d_c_over_D", "Epot_dc_J", "E_bond_dc_J", "sigma_t_Pa", "sigma_t_over_cohesion",
    "bonds_broken_at_dc", "bonds_broken_final", "load_final_over_Pmax", "load_imbalance_at_dc",
    "gamma_dc_over_W", "nucleation_bonds", "nucleation_r_over_R", "nucleation_absy_over_R",
    "nucleation_absx_over_R", "nucleation_site", "breaks_in_band", "dt_s", "dt_limited_by", "steps",
    "wall_seconds", "status", "stop_reason", "verdict",
]


def label(r):
    if not np.isfinite(r["study_rmin_m"]):  # a disc of one's own: no study twin
        return f"{r['run_id']}, Rmax/Rmin {r['rmax_over_rmin']:.3g}"
    return f"Rmax/Rmin {r['rmax_over_rmin']:.3g} (study Rmin {r['study_rmin_m'] * MM:.3g} mm)"


def plot_series(rows, column, ylabel, path, scale=1.0, title=""):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for r in rows:
        s = r["series"]
        ax.plot(s.displacement * MM, s[column] * scale, label=label(r), lw=1.2)
    ax.set_xlabel("upper plate displacement d (mm)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def plot_energies(rows, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in rows:
        s = r["series"]
        axes[0].plot(s.displacement * MM, s.Ek_linear, label=label(r) + " linear", lw=1.2)
        axes[0].plot(s.displacement * MM, s.Ekin, ls=":", lw=1.0, color=axes[0].lines[-1].get_color())
        axes[1].plot(s.displacement * MM, s.Epot, label=label(r), lw=1.2)
    axes[0].set_title("kinetic energy (solid: linear, as Fig. 21; dotted: + rotational)", fontsize=9)
    axes[1].set_title("potential energy: bonds + particle contacts + plate contacts", fontsize=9)
    for ax, name in zip(axes, ("Ekin (J)", "Epot (J)")):
        ax.set_xlabel("upper plate displacement d (mm)")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    save_figure(fig, path)


def seed_sds(frame, quantity, scatter):
    """Each run's seed sd of `quantity` (its own seeds, else its value x the pooled relative sd), as the claims read
    it; None unless every run has one (then the curvature test is unweighted too)."""
    sd = np.array([scatter.sd(brazilian_claims.SCENE, quantity, run, value)
                   for run, value in zip(frame.run_id, frame[quantity])], float)
    return sd if len(sd) and np.all(np.isfinite(sd)) else None


def curvature_curves(x, y, sigma, xs):
    """The curves the curvature test compares, on the abscissae `xs`: the quadratic it fits (a + b u + c u^2, u
    affine in x: the same curve as a quadratic in x; key 'quadratic') and y = a + b x^p for p in
    claim_stats.ALTERNATIVE_EXPONENTS (key p), each weighted by 1/sigma as the test is (a point of sd 0 left out, as
    there). {} below the test's 4 points."""
    keep = np.isfinite(x) & np.isfinite(y)  # the points claim_stats.curvature keeps
    if sigma is not None:
        keep &= np.isfinite(sigma) & (sigma > 0)
    x, y = x[keep], y[keep]
    sigma = None if sigma is None else sigma[keep]
    if len(x) < 4 or np.ptp(x) == 0:
        return {}
    w = np.ones_like(y) if sigma is None else 1.0 / sigma
    curves = {"quadratic": np.polyval(np.polyfit(x, y, 2, w=w), xs)}
    if np.all(x > 0):
        for p in ALTERNATIVE_EXPONENTS:
            design = np.column_stack([np.ones_like(x), x ** p])
            beta, *_ = np.linalg.lstsq(design * w[:, None], y * w, rcond=None)
            curves[p] = beta[0] + beta[1] * xs ** p
    return curves


def plot_scaling(table, scatter, path):
    """Fig. 23 as the verdicts read it: Pmax on 1/Rmin and Epot(d_c) on Rmax/Rmin with the curvature test's
    quadratic and the power laws it must be told from; d_c with its relative spread against the 'weak' bound. Error
    bars: 1 seed sd of each run (the seed-scatter table)."""
    ok = table[table.status == "ok"].sort_values("rmax_over_rmin")
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    rmax = ok.rmax_m.unique()
    top_axis = len(rmax) == 1 and len(ok)  # Rmax fixed: 1/Rmin = (Rmax/Rmin) / Rmax, read on the top axis
    if top_axis:
        axes[0].secondary_xaxis("top", functions=(lambda u: u * rmax[0] * MM, lambda g: g / (rmax[0] * MM))) \
            .set_xlabel(f"Rmax / Rmin (Rmax {rmax[0] * MM:g} mm)", fontsize=8)
    panels = (("Pmax_N", 1.0 / ok.rmin_m.to_numpy(), "1/Rmin (1/mm)", 1e-3, "Pmax (kN)", 1e-3, "1/Rmin"),
              ("d_c_m", ok.rmax_over_rmin.to_numpy(), "Rmax / Rmin", 1.0, "d_c (mm)", MM, None),
              ("Epot_dc_J", ok.rmax_over_rmin.to_numpy(), "Rmax / Rmin", 1.0, "Epot at d_c (J)", 1.0, "Rmax/Rmin"))
    for ax, (column, x, xlabel, xscale, ylabel, yscale, x_name) in zip(axes, panels):
        y = ok[column].to_numpy(float)
        sigma = seed_sds(ok, column, scatter)
        ax.errorbar(x * xscale, y * yscale, yerr=None if sigma is None else sigma * yscale, fmt="o", color="k",
                    ms=5, capsize=3, zorder=3,
                    label="ours, error bars 1 seed sd" if sigma is not None else "ours (no seed scatter measured)")
        top = np.nanmax((y + (0 if sigma is None else sigma)) * yscale) if len(y) else 1.0
        if x_name is not None:
            xs = np.linspace(x.min(), x.max(), 100) if len(x) else x
            for (key, curve), style in zip(curvature_curves(x, y, sigma, xs).items(),
                                           (("C3", "-"), ("C0", "--"), ("C2", ":"))):
                name = ("y = a + b u + c u^2 (the test's fit)" if key == "quadratic"
                        else f"y = a + b ({x_name})^{key:g}")
                ax.plot(xs * xscale, curve * yscale, color=style[0], ls=style[1], lw=1.4, label=name)
                top = max(top, np.nanmax(curve * yscale))
            curv = curvature(x, y, sigma)
            verdict = (f"c/|b| {curv.c:+.3f} (95 %: {curv.lo:+.3f} to {curv.hi:+.3f}); c/|b| of "
                       + ", of ".join(f"x^{p:g}: {v:+.3f}" for p, v in curv.alternatives.items())
                       if np.isfinite(curv.c) else "curvature test: fewer than 4 runs")
            ax.set_title(f"{ylabel.split(' (')[0]} on {x_name}: curvature test\n{verdict}", fontsize=8,
                         pad=22 if ax is axes[0] and top_axis else 6)
        elif len(y):
            spread = brazilian.relative_spread(y)
            for v in (y.min(), y.max()):
                ax.axhline(v * yscale, color="0.5", ls=":", lw=0.8)
            ax.set_title(f"d_c on Rmax/Rmin: relative spread (max - min)/mean {spread:.3f}\n"
                         f"(weak if <= {brazilian_claims.WEAK_DC:g} and below Pmax's)", fontsize=8)
        else:
            ax.set_title("d_c on Rmax/Rmin: no stable run", fontsize=8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_ylim(0, 1.15 * top)  # from zero: the size of any trend shows
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle("Brazilian disc: Pmax, d_c and Epot(d_c) against the particle size (Fig. 23)", fontsize=11)
    fig.tight_layout()
    save_figure(fig, path)


def plot_discs(rows, path):
    """Facial view (x-y, the loading axis y vertical) of each broken disc, particles coloured by broken bonds."""
    n = len(rows)
    fig, axes = plt.subplots(1, max(n, 1), figsize=(3.3 * max(n, 1), 3.6), squeeze=False)
    vmax = max((int(np.max(r["broken_per_particle"])) for r in rows if r["broken_per_particle"] is not None
                and len(r["broken_per_particle"])), default=1)
    collection = None
    for ax, r in zip(axes[0], rows):
        pos, radii, count = r["final_positions"], r["radii"], r["broken_per_particle"]
        order = np.argsort(count, kind="stable")  # particles with broken bonds drawn on top
        cmap = plt.get_cmap("inferno_r").copy()
        cmap.set_under("#d9d9d9")  # particles without a broken bond: light grey
        collection = EllipseCollection(2 * radii[order] * MM, 2 * radii[order] * MM, 0, units="xy",
                                       offsets=pos[order][:, :2] * MM, offset_transform=ax.transData,
                                       cmap=cmap, edgecolors="none")
        collection.set_array(count[order].astype(float))
        collection.set_clim(0.5, max(vmax, 1))
        ax.add_collection(collection)
        half = r["disc_diameter_m"] / 2 * MM * 1.1
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        breaks = r["breaks"]
        if len(breaks):
            first = breaks[breaks[:, 0] <= np.sort(breaks[:, 0])[max(1, int(np.ceil(0.01 * len(breaks)))) - 1]]
            ax.plot(first[:, 2] * MM, first[:, 3] * MM, "x", color="C0", ms=6, mew=1.5, label="first 1 % of breaks")
            ax.legend(fontsize=6, loc="lower right")
        ax.set_title(f"Rmax/Rmin {r['rmax_over_rmin']:.3g}: {r['bonds_broken_final']} broken", fontsize=8)
        ax.set_xlabel("x (mm)")
    axes[0][0].set_ylabel("y, loading axis (mm)")
    if collection is not None:
        fig.colorbar(collection, ax=list(axes[0]), shrink=0.8, label="broken bonds per particle")
    save_figure(fig, path)


def ladder_text(path):
    """What the ladder (error_vs_runtime.csv) says of the Brazilian Pmax_N and d_c_m: default rung against the
    finest, at the ladder's one disc. Not added to the bands: these claims compare discs, and whether the resolution
    error is common to them (it would cancel in a ratio or a relative curvature) is not measured. '' without it."""
    if not path or not os.path.exists(path):
        return ""
    f = pd.read_csv(path)
    f = f[f.scene == "brazilian"] if "scene" in f else f.iloc[0:0]
    parts = []
    for output in ("Pmax_N", "d_c_m"):
        g = f[f.output == output]
        base = g[g.role.astype(str).str.startswith("default")]
        ref = g[g.role.astype(str).str.startswith("reference")]
        if len(base) and len(ref) and float(ref.value.iloc[0]):
            rel = abs(float(base.value.iloc[0]) / float(ref.value.iloc[0]) - 1)
            parts.append(f"{output} {100 * rel:.0f} % ({base.rung.iloc[0]} vs {ref.rung.iloc[0]})")
    if not parts:
        return ""
    model = f.engine_model.iloc[0] if "engine_model" in f and len(f) else "yade"  # before the column: YADE's model
    return (f"resolution error (ladder, engine_model {model}, default rung vs finest, one disc): " + ", ".join(parts)
            + "; not added to the bands (these claims compare discs; whether the error is common to them is not "
              "measured)")


def main():
    parser = table_parser(__doc__, reference=False)
    parser.add_argument("--scatter", default=None,
                        help="seed-scatter table (analysis/uncertainty.py); absent or missing: none measured")
    parser.add_argument("--ladder", default=None,
                        help="error_vs_runtime.csv (analysis/error_vs_runtime.py); absent or missing: none")
    a = parser.parse_args()
    made_with = provenance(a)
    scatter = SeedScatter.from_csv(a.scatter)
    rows = sorted((brazilian.analyse(p) for p in a.records), key=lambda r: r["rmax_over_rmin"])
    table = pd.DataFrame([{k: r[k] for k in SCALING_COLUMNS} for r in rows])
    write_table(table, os.path.join(a.tables, "brazilian_scaling.csv"), os.path.join(a.tables, "brazilian_scaling.md"),
                provenance=made_with)
    figures = {k: os.path.join(a.figures, v) for k, v in FIGURES.items()}
    claims = brazilian_claims.claims(rows, {k: os.path.basename(v) for k, v in figures.items()}, scatter=scatter)
    resolution = ladder_text(a.ladder)
    if resolution:  # said at the end of every claim's note (it is not in the bands)
        claims = [dataclasses.replace(c, note=f"{c.note}; {resolution}") for c in claims]
    claims_table = record.write(claims, os.path.join(a.tables, "brazilian_claims.csv"), TITLE, tiers=tiers(a.tier),
                                provenance=made_with)
    ok = [r for r in rows if r["status"] == "ok"]
    plot_series(ok, "load", "load P on the upper plate (kN)", figures["load"], 1e-3, "load vs displacement (Fig. 19)")
    plot_series(ok, "bonds_broken", "broken bonds", figures["bonds"], 1.0, "broken bonds vs displacement (Fig. 20)")
    plot_energies(ok, figures["energies"])
    plot_series(ok, "Gamma", "Gamma = W - (Ekin + Epot) (J)", figures["gamma"], 1.0,
                "work of the load not stored as kinetic or potential energy (Fig. 22)")
    plot_scaling(table, scatter, figures["scaling"])
    plot_discs(ok, figures["disc"])
    for r in rows:
        print(f"{r['run_id']}: {r['particles']} particles, Pmax {r['Pmax_N']:.4g} N, d_c {r['d_c_m']:.4g} m, "
              f"wall {r['wall_seconds']:.1f} s, {r['status']}")
    print(claims_table[["id", "verdict"]].to_string(index=False))


if __name__ == "__main__":
    main()
