"""Uniaxial compression tables, claims and figures beside the study's Tables 2, 4, 6 and 7.

    python -m analysis.uniaxial_tables --records results/runs/uniaxial_compression/*.h5 \
        --reference reference --tables results/tables --figures results/figures \
        [--scatter results/tables/seed_scatter.csv] [--tier NAME=CSV ...] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

Writes uniaxial_micro_macro.{csv,md}, uniaxial_energy_shares.{csv,md}, uniaxial_claims.{csv,md} (the claims of
analysis/claims/uniaxial.py, imported in main() only: that module imports this one) and the
figures uniaxial_stress_strain_<density>.png (one per density of the runs), uniaxial_energy_shares.png,
uniaxial_micro_vs_macro_young.png. Unstable runs are listed but never enter a fit or a claim.

Any parameter sets tabulate, not only the study's (README "Your own material"): a set without a study twin
(its set_id is not one of Tables 2 and 4) gets empty study columns and the verdict "no study value"; the
energy shares are written for the sets that broke, with a line "no set broke" when none did; a claim that
needs data the runs do not have says "not applicable (why)".
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis import uniaxial  # noqa: E402
from analysis.claims import record  # noqa: E402
from analysis.records import read_record  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402
from analysis.tables import provenance, save_figure, table_parser, tiers, write_table  # noqa: E402

MPA, GPA = 1e6, 1e9
NO_STUDY = "no study value"
ENERGY_KINDS = ("bending", "normal", "shear", "twisting", "kinetic_linear", "kinetic_rotational")
ENERGY_COLUMNS = (["set_id", "broke", "study_broke", "cohesion_MPa"]
                  + [f"{p}{k}_pct" for k in ENERGY_KINDS for p in ("", "study_")] + ["verdict", "engine_model"])


def study_tables(reference):
    """The study's Tables 2+4 (micro/macro), 6 (potential shares) and 7 (kinetic shares), keyed by set_id."""
    macro = pd.concat([pd.read_csv(os.path.join(reference, f))
                       for f in ("table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv")])
    key = lambda d: "d" + d.density_kg_m3.astype(int).astype(str) + "_t" + d.test.astype(int).map("{:02d}".format)  # noqa: E731
    macro["set_id"] = key(macro)
    potential = pd.read_csv(os.path.join(reference, "table6_uniaxial_potential_energy_shares.csv"))
    potential["set_id"] = key(potential)
    kinetic = pd.read_csv(os.path.join(reference, "table7_uniaxial_kinetic_energy_shares.csv"))
    kinetic["set_id"] = key(kinetic)
    return macro.set_index("set_id"), potential.set_index("set_id"), kinetic.set_index("set_id")


def outcome_verdict(ours, study):
    """Per-set verdict of micro_macro: did the set break (or not) as in the study?"""
    if study is None:
        return NO_STUDY
    if ours == "unstable":
        return "unstable here"
    return "same outcome as the study" if bool(ours) == bool(study) else "outcome differs from the study"


def study_twin(r, macro_ref):
    """The study's row of Tables 2/4 for a run of the same set_id and the same micro parameters, else None.

    The study's values are read as the project does (micro E and cohesion in MPa, README): a row of one's
    own that reuses a study set_id with other parameters is no twin."""
    if r["set_id"] not in macro_ref.index:
        return None
    ref = macro_ref.loc[r["set_id"]]
    pairs = ((r["density"], ref.density_kg_m3), (r["micro_young_Pa"], ref.micro_young_MPa * MPA),
             (r["micro_poisson"], ref.micro_poisson), (r["cohesion_Pa"], ref.micro_cohesion * MPA),
             (r["tan_angle"], ref.micro_tan_friction))
    return ref if all(abs(a - b) <= 1e-9 * max(abs(b), 1e-300) for a, b in pairs) else None


def micro_macro_table(results, macro_ref, broke_ref):
    """One row per set; the study's columns stay empty for a set that is not one of its Tables 2 and 4."""
    rows = []
    for r in results:
        ref = study_twin(r, macro_ref)
        broke = r["broke"] if r["status"] == "ok" else "unstable"
        study_broke = (r["set_id"] in broke_ref) if ref is not None else None
        stable = r["status"] == "ok"
        ours_e = r.get("macro_young_Pa", np.nan) / GPA if stable else np.nan
        ours_nu = r.get("macro_poisson", np.nan) if stable else np.nan
        micro_e_gpa = r["micro_young_Pa"] / GPA
        rows.append({
            "set_id": r["set_id"],
            "density_kg_m3": r["density"],
            "micro_young_GPa": micro_e_gpa,
            "micro_poisson": r["micro_poisson"],
            "cohesion_MPa": r["cohesion_Pa"] / MPA,
            "tan_angle": r["tan_angle"],
            "macro_young_GPa": ours_e,
            "study_macro_young_GPa": ref.macro_young_GPa if ref is not None else np.nan,
            "macro_over_micro_young": ours_e / micro_e_gpa,
            "study_macro_over_micro_young": (ref.macro_young_GPa / micro_e_gpa) if ref is not None else np.nan,
            "macro_poisson": ours_nu,
            "study_macro_poisson": ref.macro_poisson if ref is not None else np.nan,
            "macro_young_platen_GPa": r.get("macro_young_platen_Pa", np.nan) / GPA if stable else np.nan,
            "fit_r2": r.get("macro_young_fit_r2", np.nan),
            "peak_stress_MPa": r.get("peak_stress_Pa", np.nan) / MPA if stable else np.nan,
            "strain_at_peak": r.get("strain_at_peak", np.nan) if stable else np.nan,
            "broke": broke,
            "study_broke": study_broke,
            "verdict": outcome_verdict(broke, study_broke),
            "status": r["status"],
            "stop_reason": r["stop_reason"],
            "engine_model": r.get("engine_model", "yade"),
            "breaking_rule": r["breaking_rule"],
            "particles": r["particles"],
            "steps": r["steps"],
            "dt_s": r["dt"],
            "dt_limited_by": r["dt_limited_by"],
            "dt_over_eq21": r["dt"] / r["dt_bound_eq21"],
            "velocity_over_c": r["velocity_over_c"],
            "wave_transits_to_peak": r["wave_transits_to_peak"],
            "wall_seconds": r["wall_seconds"],
        })
    return pd.DataFrame(rows)


def energy_verdict(row, in_study, ours):
    """Per-row verdict: the ranking of the four potential-energy shares, ours against the study's."""
    if not in_study:
        return NO_STUDY if row["study_broke"] is None else f"{NO_STUDY} (the study's set did not break)"
    if not ours:
        return "did not break here"
    kinds = ("normal", "shear", "bending", "twisting")
    if any(not np.isfinite(row[f"study_{k}_pct"]) for k in kinds):
        return NO_STUDY
    rank = lambda prefix: sorted(kinds, key=lambda k: -row[f"{prefix}{k}_pct"])  # noqa: E731
    return "same ranking as the study" if rank("") == rank("study_") else "ranking differs from the study"


# energy share: (the record's energy, its column in the study's Table 6 (potential) or Table 7 (kinetic))
SHARE_COLUMNS = {"bending": ("E_bending", "bending_pct"), "normal": ("E_normal", "normal_pct"),
                 "shear": ("E_shear", "shearing_pct"), "twisting": ("E_twisting", "twisting_pct"),
                 "kinetic_linear": ("Ek_linear", "linear_pct"), "kinetic_rotational": ("Ek_rotational", "rotational_pct")}


def energy_table(results, potential_ref, kinetic_ref, twins=None):
    """Shares for the samples that broke here or in the study, ours beside the study's.

    A set without a study twin appears only if it broke here (empty study columns, verdict 'no study
    value'); when none of the sets broke, a last line says so (set_id 'none', verdict 'no set broke')."""
    twins = set(potential_ref.index) if twins is None else set(twins)
    rows = []
    for r in results:
        in_study = r["set_id"] in potential_ref.index and r["set_id"] in twins
        ours = r["status"] == "ok" and r["broke"]
        if not (ours or in_study):
            continue
        row = {"set_id": r["set_id"], "broke": r["broke"] if r["status"] == "ok" else "unstable",
               "study_broke": in_study if r["set_id"] in twins else None, "cohesion_MPa": r["cohesion_Pa"] / MPA}
        for name, (ours_key, study_key) in SHARE_COLUMNS.items():
            row[f"{name}_pct"] = r.get(f"share_{ours_key}", np.nan) if ours else np.nan
            ref = potential_ref if study_key in potential_ref.columns else kinetic_ref
            row[f"study_{name}_pct"] = ref.loc[r["set_id"], study_key] if r["set_id"] in ref.index else np.nan
        row["verdict"] = energy_verdict(row, in_study, ours)
        row["engine_model"] = r.get("engine_model", "yade")  # the bending share is ESyS's e_pot_bend with esys
        rows.append(row)
    if not any(r["status"] == "ok" and r["broke"] for r in results):
        rows.append({"set_id": "none", "broke": False, "study_broke": None, "cohesion_MPa": np.nan,
                     "verdict": f"no set broke (of {len(results)} runs): no breaking range, no energy shares"})
    return pd.DataFrame(rows, columns=ENERGY_COLUMNS)


def density_records(records, density):
    """The stable records of one density, split into (broken, not broken), in the parameter file's order."""
    mine = [r for r in records if r.params.get("density") == density and r.stable]
    failed = [r.attrs["stop_reason"].startswith("failure") for r in mine]
    return [r for r, f in zip(mine, failed) if f], [r for r, f in zip(mine, failed) if not f]


def set_label(params):
    """A set's id and its micro parameters, as the colour bar names the curves."""
    return (f"{params['set_id']}: E {params['young_Pa'] / GPA:.3g} GPa, nu {params['poisson']:g}, "
            f"C {params['cohesion_Pa'] / MPA:.3g} MPa, tan {params['tan_angle']:g}")


def study_table_name(micro_macro, density):
    """The study's table of this density's sets ('Table 2', 'Table 4'), '' when none of them is the study's."""
    rows = micro_macro[micro_macro.density_kg_m3 == density]
    if not rows.study_macro_young_GPa.notna().any():
        return ""
    return {940: "Table 2", 2260: "Table 4"}.get(int(round(density)), "Tables 2 and 4")


def stress_strain_name(density):
    """The stress-strain figure of one density, as plan.uniaxial_compression.stress_strain_figures names it."""
    return f"uniaxial_stress_strain_{density:g}.png"


LINE_STYLES = ("-", "--", "-.", ":")   # with the colour: neighbours on the colour map differ in style too


def plot_stress_strain(records, micro_macro, density, path):
    """(a) the stress-strain curves of the samples of one density that broke, one colour a set (colour bar: the
    set and its micro parameters), on a log stress axis when the peaks span more than a factor of 20 (micro E
    spans decades); the samples that did not break, in grey, only when none broke. (b) macro Young's modulus of
    every stable set of the density, ours against the study's (Tables 2 and 4) where the set is the study's."""
    broken, intact = density_records(records, density)
    curves = broken or intact
    fig, (ax, ax_e) = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw={"width_ratios": [1.6, 1]},
                                   layout="constrained")
    palette = plt.get_cmap("turbo")(np.linspace(0.05, 0.95, len(broken)))
    colour = {r.params["set_id"]: tuple(c) for r, c in zip(broken, palette)}
    for k, rec in enumerate(curves):
        strain, stress = 100 * rec.series.strain_axial.to_numpy(), rec.series.stress_axial.to_numpy() / MPA
        if broken:
            ax.plot(strain, stress, LINE_STYLES[k % len(LINE_STYLES)], color=colour[rec.params["set_id"]], lw=1.3)
        else:
            ax.plot(strain, stress, color="0.5", lw=1.0, label=rec.params["set_id"])
    peaks = [np.nanmax(r.series.stress_axial) / MPA for r in curves]
    if peaks and max(peaks) > 20 * max(min(peaks), 1e-300):
        ax.set_yscale("log")
        ax.set_ylim(0.02 * min(peaks), 2 * max(peaks))
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)" + (", log scale" if ax.get_yscale() == "log" else ""))
    ax.grid(alpha=0.3, which="both" if ax.get_yscale() == "log" else "major")
    if broken:
        ax.set_title(f"(a) the {len(broken)} samples that broke (of {len(broken) + len(intact)} stable runs)",
                     fontsize=9)
        sets = matplotlib.cm.ScalarMappable(matplotlib.colors.BoundaryNorm(np.arange(len(broken) + 1), len(broken)),
                                            matplotlib.colors.ListedColormap(palette))
        bar = fig.colorbar(sets, ax=[ax, ax_e], pad=0.01, fraction=0.04, aspect=40)
        bar.set_ticks(np.arange(len(broken)) + 0.5)
        bar.set_ticklabels([set_label(r.params) for r in broken], fontsize=6)
        bar.ax.invert_yaxis()
        bar.set_label("parameter set that broke (micro E, nu, cohesion C, tan of the friction angle)", fontsize=8)
    elif intact:
        ax.set_title(f"(a) no sample broke: the {len(intact)} stable runs, up to the strain cap", fontsize=9)
        ax.legend(fontsize=7, ncol=2)
    else:
        ax.set_title(f"(a) every run of density {density:g} kg/m3 was unstable: no curve", fontsize=9)

    rows = micro_macro[(micro_macro.density_kg_m3 == density) & (micro_macro.status == "ok")].reset_index(drop=True)
    x = np.arange(len(rows))
    grey = (0.55, 0.55, 0.55, 1.0)
    colours = [colour.get(s, grey) for s in rows.set_id]
    ax_e.scatter(x, rows.macro_young_GPa, c=colours, marker="o", s=30, label="ours", zorder=3)
    study_table = study_table_name(micro_macro, density)
    if study_table:
        ax_e.scatter(x, rows.study_macro_young_GPa, facecolors="none", edgecolors=colours, marker="s", s=60,
                     linewidths=1.3, label=f"study ({study_table})", zorder=2)
    if len(rows):
        ax_e.set_yscale("log")
    ax_e.set_xticks(x)
    ax_e.set_xticklabels(rows.set_id, rotation=90, fontsize=7)
    ax_e.set_ylabel("macro Young's modulus (GPa)")
    ax_e.grid(alpha=0.3, which="both")
    ax_e.legend(fontsize=8, title="grey: did not break here" if len(intact) and broken else None, title_fontsize=7)
    ax_e.set_title("(b) macro Young's modulus per set" + (f", beside the study's {study_table}" if study_table
                                                          else " (no set of the study's)"), fontsize=9)
    fig.suptitle(f"Uniaxial compression, density {density:g} kg/m3", fontsize=11)
    save_figure(fig, path)


def plot_energy(energy, path):
    """Ours (solid) beside the study's (hatched, same colour) per set; the legend outside the axes, right."""
    fig, axes = plt.subplots(2, 1, figsize=(12, 7), sharex=True)
    data = energy.reset_index(drop=True)
    x = np.arange(len(data))
    for ax, kinds, title in ((axes[0], ("normal", "shear", "bending", "twisting"), "potential (study Fig. 13)"),
                             (axes[1], ("kinetic_linear", "kinetic_rotational"), "kinetic (study Fig. 14)")):
        width = 0.8 / (2 * len(kinds))
        offsets = (np.arange(2 * len(kinds)) - (2 * len(kinds) - 1) / 2) * width
        for k, kind in enumerate(kinds):
            colour = f"C{k}"
            ax.bar(x + offsets[2 * k], data[f"{kind}_pct"], width, color=colour, label=f"{kind}, ours")
            ax.bar(x + offsets[2 * k + 1], data[f"study_{kind}_pct"], width, color=colour, alpha=0.35,
                   hatch="///", edgecolor=colour, linewidth=0, label=f"{kind}, study")
        ax.set_ylabel("share (%)")
        ax.set_title(f"Energy shares in the breaking range: {title}", fontsize=10)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0)
        ax.grid(alpha=0.3, axis="y")
    axes[1].set_xticks(x)
    axes[1].set_xticklabels(data.set_id, rotation=90, fontsize=7)
    save_figure(fig, path)


def plot_young(micro_macro, path):
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    markers = dict(zip(sorted(micro_macro.density_kg_m3.unique()), "os^vD<>p*h"))
    for density, marker in markers.items():
        d = micro_macro[micro_macro.density_kg_m3 == density]
        ax.loglog(d.micro_young_GPa, d.macro_young_GPa, marker, label=f"YADE, {density} kg/m3")
        ax.loglog(d.micro_young_GPa, d.study_macro_young_GPa, marker, mfc="none", label=f"study, {density} kg/m3")
    e = np.array([micro_macro.micro_young_GPa.min(), micro_macro.micro_young_GPa.max()])
    ax.loglog(e, e, "k:", label="macro = micro")
    ax.set_xlabel("micro (bond) Young's modulus [GPa]")
    ax.set_ylabel("macro Young's modulus [GPa]")
    ax.legend(fontsize=7)
    save_figure(fig, path)


def main():
    parser = table_parser(__doc__)
    parser.add_argument("--scatter", default=None,
                        help="seed-scatter table (analysis/uncertainty.py); absent or missing: none measured")
    args = parser.parse_args()
    made_with = provenance(args)
    scatter = SeedScatter.from_csv(args.scatter)

    macro_ref, potential_ref, kinetic_ref = study_tables(args.reference)
    results = [uniaxial.analyse(p) for p in args.records]
    micro_macro = micro_macro_table(results, macro_ref, set(potential_ref.index))
    energy = energy_table(results, potential_ref, kinetic_ref,
                          [r["set_id"] for r in results if study_twin(r, macro_ref) is not None])
    write_table(micro_macro, f"{args.tables}/uniaxial_micro_macro.csv", f"{args.tables}/uniaxial_micro_macro.md",
                provenance=made_with)
    write_table(energy, f"{args.tables}/uniaxial_energy_shares.csv", f"{args.tables}/uniaxial_energy_shares.md",
                provenance=made_with)
    from analysis.claims import uniaxial as uniaxial_claims   # here, not at the top: it imports this module

    record.write(uniaxial_claims.claims(micro_macro, energy, scatter=scatter), f"{args.tables}/uniaxial_claims.csv",
                 "Uniaxial compression: the study's claims (Section 4.2.4)", tiers=tiers(args.tier), provenance=made_with)

    records = [read_record(p) for p in args.records]
    for density in sorted({r.params["density"] for r in records}):
        plot_stress_strain(records, micro_macro, density, os.path.join(args.figures, stress_strain_name(density)))
    plot_energy(energy, f"{args.figures}/uniaxial_energy_shares.png")
    plot_young(micro_macro, f"{args.figures}/uniaxial_micro_vs_macro_young.png")
    print(micro_macro[["set_id", "macro_young_GPa", "study_macro_young_GPa", "macro_poisson", "broke",
                       "study_broke", "status"]].to_string())


if __name__ == "__main__":
    main()
