"""Audit of the study's own time steps: each scene's printed dt against its stability bound, in SI.

    python -m analysis.study_settings_audit --reference reference --tables results/tables \
        [--config config/config.yaml] --provenance '{"engine_model": "none", "tier": "laptop"}'

One row per scene and parameter set of the study (Klejment 2020): the 39 compression sets (Tables 1,
2, 4), the Brazilian discs (Table 8; each Rmin of Fig. 18, Rmax 0.2 mm; Table 8's dt and the text's),
the stretching models A-G (Tables 9, 10) and the calving materials (Table 13). For each: the
parameters in SI under the unit reading this project uses (config/config.yaml), dt as printed, the
bound, YADE's P-wave estimate, dt/bound and a verdict; then the same under the alternative reading
of the study's numbers, and which reading would make the printed dt stable. The study's anomalies
(Uniaxial Test 1 at 940 kg/m3 with 96 % rotational kinetic energy; Table 4 rows with macro nu 0.06
and -0.01; Table 4 rows with macro E far off their group) are flagged and compared with their neighbours.

Bounds (no YADE needed; the formulas are yade_scripts/bounds.py, the ones the runs use):
- Eq. 21: dt <= sqrt((4/3 pi rho Rmin^3) / (E Rmax))            (dem.time_step.eq21_bound)
- P-wave: dt <= Rmin sqrt(rho / E)                               (dem.time_step.pwave_bound, YADE's PWaveTimeStep)
- stretching (NRotBondPrms, a spring, not a modulus in a beam): two particles of the smallest mass
  m_min = 4/3 pi rho Rmin^3 joined by the stiffest bond spring k_max = normalK (Rmax + Rmax)/4
  (dem.nrot.nrot_bond_stiffness, ESyS scaling=True): omega^2 = 2 k/m, central differences stable for
  dt < 2/omega, so dt_crit = 2 sqrt(m_min / (2 k_max)). It is 2 x Eq. 21 with E = normalK (also listed).
Writes study_settings_audit.csv and study_settings_audit.md (summary per scene, anomalies, the table).
"""
import argparse
import json
import math
import os

import pandas as pd
import yaml

from analysis.tables import add_provenance_argument, with_provenance_line, write_table
from plan.audit import readings as readings_of
from yade_scripts.bounds import eq21_bound, nrot_bond_stiffness, pwave_bound  # the runs' own formulas

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The study's inputs that its settings file keeps only as prose:
# Section 4.3.2 text: "dt = 5e-6 (and was always smaller than time step calculated from ... Eq. (21))".
BRAZILIAN_TEXT_DT_S = 5.0e-6
# Fig. 18 pairs (Rmax fixed at 0.2 mm): Rmax/Rmin = 2, 2.5, 3.33, 5, 7.41, as this project reads the
# figure (config/config.yaml brazilian packings: the same ratios at 2.5 x the radii).
BRAZILIAN_RMIN_M = (1.0e-4, 8.0e-5, 6.0e-5, 4.0e-5, 2.7e-5)
# Calving (docs/calving.md): the study's scripts are in mm, g, s: youngsModulus 1e6 g/(mm s^2) = 1e6 Pa,
# density 940e-6 g/mm^3 = 940 kg/m^3, radii in mm (study_settings.yaml gives them in m already).
CALVING_YOUNG_TO_PA = 1.0
# Alternative readings (the other literal reading of each scene's numbers)
ALT_COMPRESSION_YOUNG_TO_PA = 1.0      # micro E literally in Pa
ALT_BRAZILIAN_YOUNG_TO_PA = 1.0        # youngsModulus literally in Pa
ALT_STRETCHING = {"modulus_to_Pa": 1.0, "density_kg_m3": 1.0}   # normalK in Pa, ESyS' unit density read as 1 kg/m^3
ALT_CALVING_YOUNG_TO_PA = 1.0e6        # youngsModulus in MPa, as the compression tables print it
# Anomaly flags, from the study's own tables
ROTATIONAL_SHARE_ANOMALY_PCT = 50.0    # Table 7: rotational kinetic energy above half
MACRO_NU_ANOMALY_BELOW = 0.1           # Table 4: macro nu 0.06, 0.06, -0.01 (the others 0.10-0.24)
MACRO_E_RATIO_ANOMALY_FACTOR = 2.0     # macro E / micro E more than 2 x off the study's median




def spring_bound(density, normal_k_pa, rmin, rmax):
    """dt_crit = 2 sqrt(m_min / (2 k_max)): two smallest particles on the stiffest NRot bond spring."""
    m_min = 4.0 / 3.0 * math.pi * density * rmin ** 3
    k_max = nrot_bond_stiffness(normal_k_pa, rmax, rmax)
    return 2.0 * math.sqrt(m_min / (2.0 * k_max)), k_max


def verdict(ratio):
    if not math.isfinite(ratio):
        return "no bound"
    if ratio <= 1.0:
        return f"stable as printed (dt = {ratio:.3g} x bound)"
    return f"unstable as printed (dt = {ratio:.3g} x bound)"


def stable_reading(ratio, alt_ratio):
    a, b = ratio <= 1.0, alt_ratio <= 1.0
    return {(True, True): "both", (True, False): "project reading", (False, True): "alternative reading",
            (False, False): "neither"}[(a, b)]


def row(scene, set_id, table, dt_source, dt, reading, E, rho, rmin, rmax, alt_reading, alt_E, alt_rho,
        spring=False, note=""):
    """One audit row: bounds and verdicts under the project's reading and the alternative one."""
    out = {"scene": scene, "set": set_id, "study_table": table, "dt_source": dt_source, "unit_reading": reading,
           "E_Pa": E, "rho_kg_m3": rho, "rmin_m": rmin, "rmax_m": rmax, "dt_s": dt}
    eq21, pwave = eq21_bound(rho, E, rmin, rmax), pwave_bound(rho, E, rmin)
    if spring:
        bound, k_max = spring_bound(rho, E, rmin, rmax)
        alt_bound, _ = spring_bound(alt_rho, alt_E, rmin, rmax)
        formula = "spring: 2 sqrt(m_min/(2 k_max)), k_max = normalK Rmax/2"
    else:
        bound, k_max = eq21, float("nan")
        alt_bound = eq21_bound(alt_rho, alt_E, rmin, rmax)
        formula = "Eq. 21"
    out.update({"k_max_N_m": k_max, "bound_formula": formula, "bound_eq21_s": eq21, "bound_pwave_s": pwave,
                "bound_s": bound, "dt_over_bound": dt / bound, "dt_over_eq21": dt / eq21,
                "dt_over_pwave": dt / pwave})
    out["verdict"] = verdict(out["dt_over_bound"])
    out.update({"alt_unit_reading": alt_reading, "alt_E_Pa": alt_E, "alt_rho_kg_m3": alt_rho,
                "alt_bound_s": alt_bound, "alt_dt_over_bound": dt / alt_bound})
    out["alt_verdict"] = verdict(out["alt_dt_over_bound"])
    out["stable_under"] = stable_reading(out["dt_over_bound"], out["alt_dt_over_bound"])
    out["anomaly"] = ""
    out["note"] = note
    return out


def study_compression(reference):
    macro = pd.concat([pd.read_csv(os.path.join(reference, f))
                       for f in ("table2_uniaxial_micro_macro_940.csv", "table4_uniaxial_micro_macro_2260.csv")])
    macro["set_id"] = ("d" + macro.density_kg_m3.astype(int).astype(str) + "_t"
                       + macro.test.astype(int).map("{:02d}".format))
    kinetic = pd.read_csv(os.path.join(reference, "table7_uniaxial_kinetic_energy_shares.csv"))
    kinetic["set_id"] = ("d" + kinetic.density_kg_m3.astype(int).astype(str) + "_t"
                         + kinetic.test.astype(int).map("{:02d}".format))
    return macro.set_index("set_id"), kinetic.set_index("set_id")


def anomalies(macro, kinetic):
    """set_id -> description of the study's anomalies, found in its own Tables 2, 4 and 7."""
    flags = {}
    rot = kinetic[kinetic.rotational_pct > ROTATIONAL_SHARE_ANOMALY_PCT]
    for set_id, r in rot.iterrows():
        flags.setdefault(set_id, []).append(f"rotational kinetic energy {r.rotational_pct:g} % (Table 7)")
    for set_id, r in macro[macro.macro_poisson < MACRO_NU_ANOMALY_BELOW].iterrows():
        flags.setdefault(set_id, []).append(f"macro nu {r.macro_poisson:g}")
    ratio = macro.macro_young_GPa * 1e3 / macro.micro_young_MPa
    median = ratio.median()
    off = ratio[(ratio > MACRO_E_RATIO_ANOMALY_FACTOR * median) | (ratio < median / MACRO_E_RATIO_ANOMALY_FACTOR)]
    for set_id, value in off.items():
        flags.setdefault(set_id, []).append(f"macro E / micro E {value:.3g} (study median {median:.3g})")
    return {k: "; ".join(v) for k, v in flags.items()}


def audit(reference, readings):
    with open(os.path.join(reference, "study_settings.yaml")) as f:
        study = yaml.safe_load(f)
    rows = []

    # --- uniaxial compression: Tables 1, 2, 4 ------------------------------------------------------
    uc = study["uniaxial_compression"]
    rmin, rmax = (float(v) for v in uc["radius_m"])
    dt = float(uc["time_step_s"])
    macro, kinetic = study_compression(reference)
    flags = anomalies(macro, kinetic)
    to_pa = readings["compression_young_to_Pa"]
    for set_id, r in macro.iterrows():
        table = "Table 2" if int(r.density_kg_m3) == 940 else "Table 4"
        rows.append(row("uniaxial_compression", set_id, f"Tables 1, {table[-1]}", "Table 1", dt,
                        f"micro E in MPa (x {to_pa:g}; config uniaxial_compression.units.young_to_Pa)",
                        float(r.micro_young_MPa) * to_pa, float(r.density_kg_m3), rmin, rmax,
                        f"micro E literally in Pa (x {ALT_COMPRESSION_YOUNG_TO_PA:g}; what the mm-g-s units of the "
                        "study's Appendix B scripts give: g/(mm s2) = Pa)",
                        float(r.micro_young_MPa) * ALT_COMPRESSION_YOUNG_TO_PA, float(r.density_kg_m3),
                        note=f"study Uniaxial Test {int(r.test)}, {int(r.density_kg_m3)} kg/m3, micro E "
                             f"{r.micro_young_MPa:g} MPa, cohesion {r.micro_cohesion:g}, macro E "
                             f"{r.macro_young_GPa:g} GPa, macro nu {r.macro_poisson:g}"))
        rows[-1]["anomaly"] = flags.get(set_id, "")

    # --- Brazilian: Table 8 and the text -------------------------------------------------------------
    bz = study["brazilian_test"]
    rmax_b = float(bz["radius_max_m"])
    lo, hi = (float(v) for v in bz["radius_min_m"])
    if not (math.isclose(min(BRAZILIAN_RMIN_M), lo) and math.isclose(max(BRAZILIAN_RMIN_M), hi)):
        raise SystemExit(f"Fig. 18 Rmin {BRAZILIAN_RMIN_M} do not span the study's range {lo}-{hi} m")
    e_study = float(bz["bond"]["youngsModulus"])
    to_pa, rho_b = readings["brazilian_young_to_Pa"], readings["brazilian_density"]
    for rmin_b in BRAZILIAN_RMIN_M:
        for source, dt_b in (("Table 8", float(bz["time_step_s"])), ("text (Section 4.3.2)", BRAZILIAN_TEXT_DT_S)):
            rows.append(row("brazilian", f"Rmax/Rmin {rmax_b / rmin_b:.3g}", "Table 8, Fig. 18", source, dt_b,
                            f"youngsModulus in MPa (x {to_pa:g}; config brazilian.units); density "
                            f"{rho_b:g} kg/m3 (config brazilian.density; Table 8 sets none)",
                            e_study * to_pa, rho_b, rmin_b, rmax_b,
                            f"youngsModulus literally in Pa (x {ALT_BRAZILIAN_YOUNG_TO_PA:g}), density {rho_b:g} kg/m3",
                            e_study * ALT_BRAZILIAN_YOUNG_TO_PA, rho_b,
                            note=f"Rmin {1e3 * rmin_b:g} mm, Rmax {1e3 * rmax_b:g} mm"))

    # --- stretching: Tables 9, 10 --------------------------------------------------------------------
    st = study["uniaxial_stretching"]
    rmin_s, rmax_s = (float(v) for v in st["radius_m"])
    dt_s = float(st["time_step_s"])
    models = pd.read_csv(os.path.join(reference, "table10_stretching_k_to_young.csv"))
    to_pa, rho_s = readings["stretching_modulus_to_Pa"], readings["stretching_density"]
    for _, r in models.iterrows():
        k = float(r.k_normalK)
        rows.append(row("stretching", f"model {r.model}", "Tables 9, 10", "Table 9", dt_s,
                        f"mm-N-s units: normalK in N/mm2 (x {to_pa:g}), unit density 1 t/mm3 = {rho_s:g} kg/m3 "
                        "(config stretching.units, stretching.density_kg_m3; Table 9 sets no density)",
                        k * to_pa, rho_s, rmin_s, rmax_s,
                        f"literal SI: normalK in Pa (x {ALT_STRETCHING['modulus_to_Pa']:g}), unit density read "
                        f"as {ALT_STRETCHING['density_kg_m3']:g} kg/m3",
                        k * ALT_STRETCHING["modulus_to_Pa"], ALT_STRETCHING["density_kg_m3"], spring=True,
                        note=f"normalK {k:g}; NRotBondPrms scaling=True, bond spring k = normalK (R1+R2)/4"))

    # --- calving: Table 13 ---------------------------------------------------------------------------
    cv = study["glacier_calving"]
    dt_c = float(cv["time_step_s"])
    for material, radii, young in (("ice", cv["radius_ice_m"], float(cv["bond"]["youngsModulus"])),
                                   ("water", cv["radius_water_m"], float(cv["friction"]["youngsModulus"]))):
        rmin_c, rmax_c = (float(v) for v in radii)
        rho_c = float(cv["density_kg_m3"][material])
        rows.append(row("calving", material, "Table 13", "Table 13", dt_c,
                        f"mm-g-s units (Appendix B scripts): youngsModulus in g/(mm s2) = Pa (x {CALVING_YOUNG_TO_PA:g})",
                        young * CALVING_YOUNG_TO_PA, rho_c, rmin_c, rmax_c,
                        f"youngsModulus in MPa (x {ALT_CALVING_YOUNG_TO_PA:g}), as the compression tables",
                        young * ALT_CALVING_YOUNG_TO_PA, rho_c,
                        note=("bonded ice, BrittleBeamPrms" if material == "ice" else
                              "unbonded water, FrictionPrms youngsModulus")))
    frame = pd.DataFrame(rows)
    return frame, macro


def calving_similarity_note(frame, readings):
    """The project's calving model (E scaled for g = 9.81 m/s2, times x 1/sqrt(1000)) keeps dt/bound."""
    ice = frame[(frame.scene == "calving") & (frame.set == "ice")].iloc[0]
    young = readings["calving_project_ice_young_Pa"]
    scale = math.sqrt(young / ice.E_Pa)
    ours = eq21_bound(ice.rho_kg_m3, young, ice.rmin_m, ice.rmax_m)
    return (f"the project's calving ice (E {young:g} Pa under 9.81 m/s2) has the "
            f"Eq. 21 bound {ours:.3g} s at the study's radii; the study's dt maps to {ice.dt_s / scale:.3g} s there: "
            f"the same ratio {ice.dt_s / scale / ours:.3g}")


def relation_to_anomalies(frame):
    """For each flagged set: its dt/bound against the non-flagged sets with the same E and density."""
    comp = frame[frame.scene == "uniaxial_compression"]
    lines = []
    for _, r in comp[comp.anomaly != ""].iterrows():
        same = comp[(comp.E_Pa == r.E_Pa) & (comp.rho_kg_m3 == r.rho_kg_m3) & (comp.set != r.set)]
        plain = same[same.anomaly == ""]
        rank = int((comp.dt_over_bound > r.dt_over_bound + 1e-12 * r.dt_over_bound).sum())
        lines.append({
            "set": r.set, "anomaly": r.anomaly, "dt_over_bound": r.dt_over_bound,
            "same_E_rho_sets": len(same), "same_E_rho_unflagged": len(plain),
            "unflagged_dt_over_bound": (f"{plain.dt_over_bound.min():.4g}-{plain.dt_over_bound.max():.4g}"
                                        if len(plain) else "none"),
            "sets_with_higher_ratio": rank,
            "stands_out": bool(len(plain) == 0 or not math.isclose(plain.dt_over_bound.min(), r.dt_over_bound)),
        })
    return pd.DataFrame(lines)


def summary(frame):
    rows = []
    for (scene, source), g in frame.groupby(["scene", "dt_source"], sort=False):
        unstable = g[g.dt_over_bound > 1.0]
        alt_unstable = g[g.alt_dt_over_bound > 1.0]
        rows.append({
            "scene": scene, "dt_source": source, "dt_s": g.dt_s.iloc[0], "sets": len(g),
            "unstable_as_printed": len(unstable),
            "factor_min": g.dt_over_bound.min(), "factor_max": g.dt_over_bound.max(),
            "unstable_alt_reading": len(alt_unstable),
            "alt_factor_min": g.alt_dt_over_bound.min(), "alt_factor_max": g.alt_dt_over_bound.max(),
            "stable_under": ", ".join(sorted(set(g.stable_under))),
        })
    return pd.DataFrame(rows)


def write_markdown(path, frame, summ, relation, notes, provenance):
    cols = ["scene", "set", "dt_source", "E_Pa", "rho_kg_m3", "rmin_m", "rmax_m", "dt_s", "bound_s",
            "bound_pwave_s", "dt_over_bound", "alt_E_Pa", "alt_rho_kg_m3", "alt_bound_s", "alt_dt_over_bound",
            "stable_under", "anomaly"]
    text = ["# The study's time steps against its stability bound (SI)", "",
            "dt as printed (Tables 1, 8, 9, 13) over the bound: Eq. 21 (compression, Brazilian, calving) or the "
            "NRot spring bound 2 sqrt(m_min/(2 k_max)) (stretching), under this project's unit reading and the "
            "alternative literal one (columns in the CSV). A ratio above 1 is unstable as printed.", "",
            "## How many of each scene's sets are unstable as printed", "",
            summ.to_markdown(index=False, floatfmt=".4g"), "",
            "## The study's anomalies against their neighbours (same micro E and density)", "",
            relation.to_markdown(index=False, floatfmt=".4g") if len(relation) else "no anomalies flagged", ""]
    text += ["## Notes", ""] + [f"- {n}" for n in notes] + ["", "## All rows", "",
                                                             frame[cols].to_markdown(index=False, floatfmt=".4g"), ""]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(with_provenance_line("\n".join(text), provenance))
    os.replace(tmp, path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--reference", required=True, help="directory of the study's tables (reference/)")
    parser.add_argument("--tables", required=True, help="output directory (results/tables)")
    parser.add_argument("--config", default=os.path.join(ROOT, "config", "config.yaml"),
                        help="the project's config: unit readings of the study's numbers")
    parser.add_argument("--readings", help="JSON of plan.audit.readings(config) (the workflow passes it); "
                                           "overrides --config")
    add_provenance_argument(parser)  # engine_model none: the study's printed settings, no run
    args = parser.parse_args(argv)
    if args.readings:
        readings = json.loads(args.readings)
    else:
        with open(args.config) as f:
            readings = readings_of(yaml.safe_load(f))
    frame, _ = audit(args.reference, readings)
    summ = summary(frame)
    relation = relation_to_anomalies(frame)
    notes = [calving_similarity_note(frame, readings)]
    st = frame[frame.scene == "stretching"]
    same = (st.dt_over_bound <= 1.0) == (st.dt_over_eq21 <= 1.0)
    notes.append(f"stretching: Eq. 21 with E = normalK gives half the spring bound; the verdict is the same "
                 f"under both for {int(same.sum())} of {len(st)} models (project reading)")
    comp = frame[frame.scene == "uniaxial_compression"]
    top = comp[comp.dt_over_bound == comp.dt_over_bound.max()]
    flagged = comp[comp.anomaly.fillna("") != ""]
    notes.append(f"compression: {int((top.anomaly.fillna('') != '').sum())} of the {len(flagged)} flagged sets are in the "
                 f"group with the largest dt/bound ({top.dt_over_bound.iloc[0]:.4g}: {len(top)} of {len(comp)} sets, "
                 f"E {top.E_Pa.iloc[0]:g} Pa, {top.rho_kg_m3.iloc[0]:g} kg/m3); "
                 + (f"{int(relation.stands_out.sum())} flagged sets have a dt/bound no unflagged set of their E and "
                    "density shares" if relation.stands_out.any() else
                    "every flagged set has the same dt/bound as unflagged sets of its E and density, so the time "
                    "step alone does not single it out"))
    notes.append("walls (NRotElasticWallPrms normalK) and the bonded network's many bonds per particle "
                 "tighten every bound further; not counted here (the runs' own network bound is in each record)")
    csv = os.path.join(args.tables, "study_settings_audit.csv")
    write_table(frame, csv, provenance=args.provenance)
    write_markdown(os.path.join(args.tables, "study_settings_audit.md"), frame, summ, relation, notes, args.provenance)
    print(summ.to_string(index=False))
    print(relation.to_string(index=False))
    for n in notes:
        print("note:", n)


if __name__ == "__main__":
    main()
