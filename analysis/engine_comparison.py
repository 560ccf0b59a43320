"""The study's engine beside YADE: per compression case and quantity the study's value, ESyS-Particle's and YADE's.

    python -m analysis.engine_comparison --esys E1.h5 ... --yade Y1.h5 ... --cases JSON --reference reference \
        --csv results/tables/engine_comparison.csv --md results/tables/engine_comparison.md

`--cases` is a JSON list [[packing, Rmax/Rmin, set_id], ...] in the order of the records. Both engines' records
are read by analysis/uniaxial.py (the same fit window and definitions); the study's values are its Tables 2/4
(macro E, nu; micro E and cohesion read in MPa as the project does) and Table 6 (the samples that broke).
The study tabulates no peak stress: its column is empty there.

Quantities: macro E/micro E (gauge strain), macro nu, peak stress (MPa), broke (failure stop), and macro E/micro
E with the stress read as the ESyS tutorial computes it, (F_bottom - F_top)/A, the two platens' forces summed
over one area: ESyS's from its own series `stress_bottom_minus_top`, YADE's as twice its mean-platen fit
(the tutorial's sum is twice the mean) -- the hypothesis that the study's macro E is twice ours.

Verdicts (AGREE: relative tolerance between two numbers):
- ESyS and YADE agree and both differ from the study: "the study's number is not reproduced by its own engine
  either";
- both agree with the study: "reproduced by both engines"; one does and the other not: "borderline";
- ESyS and YADE differ: the laws in which the two codes' scenes differ are named (LAW_DIFFERENCES; read from
  ESyS-Particle 2.3.5's source and the YADE scene), with the ESyS/YADE ratio.
"""
import argparse
import json

import numpy as np

from analysis import uniaxial
from analysis.records import read_record
from analysis.tables import write_table
from analysis.uniaxial_tables import study_tables, study_twin

AGREE = 0.15  # two values agree when they are within 15 % of each other
MPA = 1.0e6
LAW_DIFFERENCES = (
    "laws that differ: ESyS's bond bending moment 0.5 kb theta (Model/ARotBondedInteraction.cpp:408; YADE's "
    "CohFrictPhys: kr theta), its platen contact k = pi R normalK with normalK = E (Model/EWallInteraction.hpp:33; "
    "YADE: FrictMat wall contact), its FrictionPrms contact kn = pi E (R1+R2)/4 between unbonded particles "
    "(Model/RotFricInteraction.cpp:77,133; YADE: 2 E R1 R2/(R1+R2)), its Lin/RotDamping viscosity (YADE: none)")


def breaking_laws(criterion):
    """What differs in when a bond breaks: ESyS's rule against the YADE run's `criterion`."""
    yade = {"yade": "YADE's force criterion (Eq. 18, no moments)", "eq17": "the study's Eq. 17 from Python",
            "esys": "ESyS's rule in YADE (forces per step, moments every esys_every steps)"}.get(criterion, criterion)
    return ("laws that differ: ESyS's BrittleBeam breaking rule Fn/Fn0 + Mb/Mb0 > 1 or Fs/Fs0 + Mt/Mt0 > "
            f"1 - Fn/Fn0 (Model/RotBondedInteraction.cpp:208-211) against {yade} (criterion {criterion!r}); "
            "and the moment law: ESyS's bending moment 0.5 kb theta (Model/ARotBondedInteraction.cpp:408)")
COLUMNS = ["packing", "radius_ratio", "set_id", "quantity", "study", "esys", "yade", "esys_over_study",
           "yade_over_study", "esys_over_yade", "verdict", "esys_status", "yade_status", "esys_particles",
           "yade_particles", "esys_steps", "yade_steps", "esys_wall_seconds", "yade_wall_seconds"]


def close(a, b, tolerance=AGREE):
    return all(np.isfinite([a, b])) and b != 0 and abs(a / b - 1.0) <= tolerance


def ratio(a, b):
    return a / b if all(np.isfinite([a, b])) and b != 0 else float("nan")


def numeric_verdict(study, esys, yade, laws=LAW_DIFFERENCES):
    if not all(np.isfinite([esys, yade])):
        return "no value from " + " and ".join(n for n, v in (("ESyS", esys), ("YADE", yade)) if not np.isfinite(v))
    if not close(esys, yade):
        return f"ESyS and YADE differ (ESyS/YADE = {esys / yade:.3g}); {laws}"
    if not np.isfinite(study):
        return "ESyS and YADE agree; no study value"
    if close(esys, study) and close(yade, study):
        return "reproduced by both engines"
    if not close(esys, study) and not close(yade, study):
        return "the study's number is not reproduced by its own engine either"
    return (f"ESyS and YADE agree; borderline against the study (ESyS/study = {esys / study:.3g}, "
            f"YADE/study = {yade / study:.3g}, tolerance {AGREE:.0%})")


def outcome_verdict(study, esys, yade, laws):
    if esys is None or yade is None:
        return "unstable run"
    if esys != yade:
        return f"ESyS and YADE differ (ESyS broke: {esys}, YADE broke: {yade}); {laws}"
    if study is None:
        return "ESyS and YADE agree; no study value"
    return ("reproduced by both engines" if esys == study else
            "the study's outcome is not reproduced by its own engine either")


def tutorial_young(path, series_name=None):
    """Macro E with the tutorial's stress (F_bottom - F_top)/A: from `series_name` if the record has it."""
    s = read_record(path).series
    if len(s) < 3:
        return float("nan")
    stress = s[series_name].to_numpy() if series_name else 2.0 * s.stress_axial.to_numpy()
    e, _, _, _ = uniaxial.macro_elastic(s.strain_axial_gauge, s.strain_diametral, stress)
    return e


def case_rows(packing, radius_ratio, esys_path, yade_path, macro_ref, broke_ref):
    esys, yade = uniaxial.analyse(esys_path), uniaxial.analyse(yade_path)
    twin = study_twin(esys, macro_ref)
    study_e = twin.macro_young_GPa * 1e9 / (twin.micro_young_MPa * MPA) if twin is not None else float("nan")
    study_nu = float(twin.macro_poisson) if twin is not None else float("nan")
    study_broke = (esys["set_id"] in broke_ref) if twin is not None else None
    common = {"packing": packing, "radius_ratio": radius_ratio, "set_id": esys["set_id"],
              "esys_status": esys["status"], "yade_status": yade["status"],
              "esys_particles": esys["particles"], "yade_particles": yade["particles"],
              "esys_steps": esys["steps"], "yade_steps": yade["steps"],
              "esys_wall_seconds": esys["wall_seconds"], "yade_wall_seconds": yade["wall_seconds"]}
    get = lambda r, k: float(r.get(k, float("nan"))) if r.get("status") == "ok" else float("nan")  # noqa: E731
    values = {
        "macro E / micro E": (study_e, get(esys, "macro_young_Pa") / esys["micro_young_Pa"],
                              get(yade, "macro_young_Pa") / yade["micro_young_Pa"]),
        "macro E / micro E, stress (F_bottom - F_top)/A (ESyS tutorial)": (
            study_e, tutorial_young(esys_path, "stress_bottom_minus_top") / esys["micro_young_Pa"],
            tutorial_young(yade_path) / yade["micro_young_Pa"]),
        "macro nu": (study_nu, get(esys, "macro_poisson"), get(yade, "macro_poisson")),
        "peak stress (MPa)": (float("nan"), get(esys, "peak_stress_Pa") / MPA, get(yade, "peak_stress_Pa") / MPA),
    }
    break_laws = breaking_laws(yade["breaking_rule"])
    rows = []
    for quantity, (s, e, y) in values.items():
        laws = break_laws if quantity.startswith("peak") else LAW_DIFFERENCES
        rows.append({**common, "quantity": quantity, "study": s, "esys": e, "yade": y,
                     "esys_over_study": ratio(e, s), "yade_over_study": ratio(y, s), "esys_over_yade": ratio(e, y),
                     "verdict": numeric_verdict(s, e, y, laws)})
    broke = lambda r: bool(r["broke"]) if r["status"] == "ok" else None  # noqa: E731
    rows.append({**common, "quantity": "broke", "study": str(study_broke), "esys": str(broke(esys)),
                 "yade": str(broke(yade)), "esys_over_study": float("nan"), "yade_over_study": float("nan"),
                 "esys_over_yade": float("nan"),
                 "verdict": outcome_verdict(study_broke, broke(esys), broke(yade), break_laws)})
    return rows


def comparison(cases, esys_paths, yade_paths, reference):
    import pandas as pd

    if not len(cases) == len(esys_paths) == len(yade_paths):
        raise SystemExit(f"{len(cases)} cases, {len(esys_paths)} ESyS and {len(yade_paths)} YADE records")
    macro_ref, potential_ref, _ = study_tables(reference)
    rows = []
    for (packing, radius_ratio, set_id), e, y in zip(cases, esys_paths, yade_paths):
        for path in (e, y):
            got = read_record(path).params.get("set_id")
            if got != set_id:
                raise SystemExit(f"{path}: set {got}, expected {set_id}")
        rows.extend(case_rows(packing, radius_ratio, e, y, macro_ref, set(potential_ref.index)))
    return pd.DataFrame(rows, columns=COLUMNS)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--esys", nargs="+", required=True)
    parser.add_argument("--yade", nargs="+", required=True)
    parser.add_argument("--cases", required=True, help="JSON [[packing, radius ratio, set_id], ...]")
    parser.add_argument("--reference", required=True)
    parser.add_argument("--csv", required=True)
    parser.add_argument("--md", required=True)
    a = parser.parse_args()
    table = comparison(json.loads(a.cases), a.esys, a.yade, a.reference)
    write_table(table, a.csv, a.md)
    with_ratio = table[["packing", "set_id", "quantity", "study", "esys", "yade", "verdict"]]
    print(with_ratio.to_string(max_colwidth=70))


if __name__ == "__main__":
    main()
