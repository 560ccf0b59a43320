"""Brazilian disc test: scaling table, claims and figures (study Section 4.3, Figs. 17, 19-23).

    python -m analysis.brazilian_tables --records results/runs/brazilian/*.h5 \
        --tables results/tables --figures results/figures [--scatter results/tables/seed_scatter.csv]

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
from analysis.uncertainty import SeedScatter  # noqa: E402
from analysis.tables import save_figure, table_parser, tiers, write_table  # noqa: E402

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


def plot_scaling(table, path):
    ok = table[table.status == "ok"].sort_values("rmax_over_rmin")
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    g = ok.rmax_over_rmin.values
    for ax, column, name, scale in zip(axes, ("Pmax_N", "d_c_m", "Epot_dc_J"),
                                       ("Pmax (kN)", "d_c (mm)", "Epot at d_c (J)"), (1e-3, MM, 1.0)):
        y = ok[column].values
        ax.plot(g, y * scale, "o", color="C0")
        # Rmax is fixed, so 1/Rmin = (Rmax/Rmin)/Rmax: a line in 1/Rmin is a line in Rmax/Rmin.
        slope, intercept, r2 = brazilian.linear_fit(g, y)
        if np.isfinite(slope):
            xs = np.linspace(g.min(), g.max(), 20)
            ax.plot(xs, (slope * xs + intercept) * scale, "-", color="C1", label=f"linear fit, R^2 = {r2:.3f}")
            ax.legend(fontsize=8)
        ax.set_xlabel("Rmax / Rmin")
        ax.set_ylabel(name)
        ax.set_ylim(0, 1.15 * np.max(y * scale) if len(y) else 1)  # from zero: the size of any trend shows
        ax.grid(alpha=0.3)
    axes[0].set_title("Pmax (linear in Rmax/Rmin = linear in 1/Rmin at fixed Rmax)", fontsize=8)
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
    scatter = SeedScatter.from_csv(a.scatter)
    rows = sorted((brazilian.analyse(p) for p in a.records), key=lambda r: r["rmax_over_rmin"])
    table = pd.DataFrame([{k: r[k] for k in SCALING_COLUMNS} for r in rows])
    write_table(table, os.path.join(a.tables, "brazilian_scaling.csv"), os.path.join(a.tables, "brazilian_scaling.md"))
    figures = {k: os.path.join(a.figures, v) for k, v in FIGURES.items()}
    claims = brazilian_claims.claims(rows, {k: os.path.basename(v) for k, v in figures.items()}, scatter=scatter)
    resolution = ladder_text(a.ladder)
    if resolution:  # said at the end of every claim's note (it is not in the bands)
        claims = [dataclasses.replace(c, note=f"{c.note}; {resolution}") for c in claims]
    claims_table = record.write(claims, os.path.join(a.tables, "brazilian_claims.csv"), TITLE, tiers=tiers(a.tier))
    ok = [r for r in rows if r["status"] == "ok"]
    plot_series(ok, "load", "load P on the upper plate (kN)", figures["load"], 1e-3, "load vs displacement (Fig. 19)")
    plot_series(ok, "bonds_broken", "broken bonds", figures["bonds"], 1.0, "broken bonds vs displacement (Fig. 20)")
    plot_energies(ok, figures["energies"])
    plot_series(ok, "Gamma", "Gamma = W - (Ekin + Epot) (J)", figures["gamma"], 1.0,
                "work of the load not stored as kinetic or potential energy (Fig. 22)")
    plot_scaling(table, figures["scaling"])
    plot_discs(ok, figures["disc"])
    for r in rows:
        print(f"{r['run_id']}: {r['particles']} particles, Pmax {r['Pmax_N']:.4g} N, d_c {r['d_c_m']:.4g} m, "
              f"wall {r['wall_seconds']:.1f} s, {r['status']}")
    print(claims_table[["id", "verdict"]].to_string(index=False))


if __name__ == "__main__":
    main()
