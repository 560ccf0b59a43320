"""Uniaxial compression tables, claims and figures beside the study's Tables 2, 4, 6 and 7.

    python -m analysis.uniaxial_tables --records results/runs/uniaxial_compression/*.h5 \
        --reference reference --tables results/tables --figures results/figures \
        [--scatter results/tables/seed_scatter.csv] [--tier NAME=CSV ...]

Writes uniaxial_micro_macro.{csv,md}, uniaxial_energy_shares.{csv,md}, uniaxial_claims.{csv,md} (the claims of
analysis/claims/uniaxial.py, imported in main() only: that module imports this one) and the
figures uniaxial_stress_strain_{940,2260}.png, uniaxial_energy_shares.png,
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
from analysis.tables import save_figure, table_parser, tiers, write_table  # noqa: E402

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


def plot_stress_strain(records, density, path):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for rec in records:
        if rec.params.get("density") == density and rec.stable and rec.attrs["stop_reason"].startswith("failure"):
            ax.plot(100 * rec.series.strain_axial, rec.series.stress_axial / MPA, label=rec.params["set_id"])
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel("axial stress [MPa]")
    ax.set_title(f"Broken samples, density {density:g} kg/m3 (study Table {3 if density == 940 else 5})")
    if ax.lines:
        ax.legend(fontsize=7, ncol=2)
    else:
        ax.text(0.5, 0.5, f"no sample of density {density:g} kg/m3 broke", transform=ax.transAxes, ha="center")
    save_figure(fig, path)


def plot_energy(energy, path):
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    data = energy.reset_index(drop=True)
    x = np.arange(len(data))
    for ax, kinds, title in ((axes[0], ("normal", "shear", "bending", "twisting"), "potential (study Fig. 13)"),
                             (axes[1], ("kinetic_linear", "kinetic_rotational"), "kinetic (study Fig. 14)")):
        width = 0.8 / (2 * len(kinds))
        for k, kind in enumerate(kinds):
            ax.bar(x + (2 * k) * width, data[f"{kind}_pct"], width, label=f"{kind} (YADE)")
            ax.bar(x + (2 * k + 1) * width, data[f"study_{kind}_pct"], width, label=f"{kind} (study)", alpha=0.5)
        ax.set_ylabel("share [%]")
        ax.set_title(f"Energy shares in the breaking range: {title}")
        ax.legend(fontsize=7, ncol=4)
    axes[1].set_xticks(x + 0.4)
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
    scatter = SeedScatter.from_csv(args.scatter)

    macro_ref, potential_ref, kinetic_ref = study_tables(args.reference)
    results = [uniaxial.analyse(p) for p in args.records]
    micro_macro = micro_macro_table(results, macro_ref, set(potential_ref.index))
    energy = energy_table(results, potential_ref, kinetic_ref,
                          [r["set_id"] for r in results if study_twin(r, macro_ref) is not None])
    write_table(micro_macro, f"{args.tables}/uniaxial_micro_macro.csv", f"{args.tables}/uniaxial_micro_macro.md")
    write_table(energy, f"{args.tables}/uniaxial_energy_shares.csv", f"{args.tables}/uniaxial_energy_shares.md")
    from analysis.claims import uniaxial as uniaxial_claims   # here, not at the top: it imports this module

    record.write(uniaxial_claims.claims(micro_macro, energy, scatter=scatter), f"{args.tables}/uniaxial_claims.csv",
                 "Uniaxial compression: the study's claims (Section 4.2.4)", tiers=tiers(args.tier))

    records = [read_record(p) for p in args.records]
    for density in (940, 2260):
        plot_stress_strain(records, density, f"{args.figures}/uniaxial_stress_strain_{density}.png")
    plot_energy(energy, f"{args.figures}/uniaxial_energy_shares.png")
    plot_young(micro_macro, f"{args.figures}/uniaxial_micro_vs_macro_young.png")
    print(micro_macro[["set_id", "macro_young_GPa", "study_macro_young_GPa", "macro_poisson", "broke",
                       "study_broke", "status"]].to_string())


if __name__ == "__main__":
    main()
