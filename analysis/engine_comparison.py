"""The study's engine beside YADE: per case and quantity the study's value, ESyS-Particle's and YADE's.

    python -m analysis.engine_comparison --esys E1.h5 ... --yade Y1.h5 ... --cases JSON \
        --brazilian-esys B1.h5 ... --brazilian-yade ... --stretching-esys S1.h5 ... --stretching-yade ... \
        --calving-esys C1.h5 ... --calving-yade ... --young-fit '[0.3, 0.8]' --reference reference \
        --csv results/tables/engine_comparison.csv --md results/tables/engine_comparison.md \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

Compression: `--cases` is a JSON list [[packing, Rmax/Rmin, set_id], ...] in the order of the records. Both
engines' records are read by analysis/uniaxial.py (the same fit window and definitions); the study's values are
its Tables 2/4 (macro E, nu; micro E and cohesion read in MPa as the project does), Table 6 (the samples that
broke; its potential-energy shares) and Table 7 (kinetic-energy shares). The study tabulates no peak stress.
Brazilian (records paired in order, one disc each): analysis/brazilian.py's Pmax, d_c/D, Epot(d_c), the two
plates' load imbalance at d_c and the share of breaks on the loading diameter; the study prints d_c only
(0.10-0.12 mm on D = 10 mm: d_c/D 0.011 +- 0.001), no per-disc Pmax.
Calving (records paired in order, one scenario each): t_crack, t_detach, t_impact (s after release), the
main body's kept fraction, the largest fragment's share of the fallen ice and the peak |a| of the water and ice
receivers R1 (mass-weighted group means); no study values (the study prints no such numbers per scenario).
Stretching (records paired in order, one model and velocity each): analysis/stretching.py's macro E (slope between
young_fit of the peak, the calibration pull; E/normalK against Table 10) and the strength (peak stress; Table 11
at that velocity).

Quantities: macro E/micro E (gauge strain), macro nu, peak stress (MPa), broke (failure stop), and macro E/micro
E with the stress read as the ESyS tutorial computes it, (F_bottom - F_top)/A, the two platens' forces summed
over one area: ESyS's from its own series `stress_bottom_minus_top`, YADE's as twice its mean-platen fit
(the tutorial's sum is twice the mean) -- the hypothesis that the study's macro E is twice ours.

Parity (column `parity`, the YADE run's engine_model in `yade_model`): YADE against ESyS on the same packing,
YADE/ESyS within PARITY (5 %) on every number, energy shares within SHARE_POINTS (1.5 percentage points), the same
broken/unbroken outcome. `--scatter` (JSON {compression|brazilian|stretching: [[records of the other seeds], ...]},
one list per case in the cases' order) gives ESyS's values on GenGeo packings of other seeds: `esys_seed_min`,
`esys_seed_max` and `esys_scatter` (their range, the seed-1 run included); a YADE/ESyS difference no larger than
that range counts as agreement ("inside ESyS's seed scatter").

Verdicts against the study (AGREE: relative tolerance between two numbers):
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
from analysis.tables import add_provenance_argument, check_records, check_tables, write_table
from analysis.uniaxial_tables import SHARE_COLUMNS, study_tables, study_twin

AGREE = 0.15  # two values agree when they are within 15 % of each other
PARITY = 0.05        # YADE on the study's model against ESyS: within 5 % ...
SHARE_POINTS = 1.5   # ... energy shares within 1.5 percentage points
ESYS_MODEL_REMAINING = (
    "what still differs with engine_model esys (yade_scripts/dem/esys_model.py): unbonded contacts kn = pi E R1 R2/"
    "(R1+R2) against ESyS's pi E (R1+R2)/4 (equal for equal radii), one friction coefficient (ESyS: staticMu 0.6, "
    "dynamicMu 0.4), no Lin/RotDamping (0.002 1/s), YADE's incremental shear force and moments against ESyS's from "
    "the particles' total rotations (Wang's formulation, Model/ARotBondedInteraction.cpp), and ESyS's rule applied "
    "with moments up to one step old (MomentRule)")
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
           "yade_over_study", "esys_over_yade", "esys_seed_min", "esys_seed_max", "esys_scatter", "esys_seeds", "parity",
           "verdict", "yade_model", "esys_status", "yade_status", "esys_particles",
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


def seed_range(esys, seeds):
    """(min, max, max - min, how many) of ESyS's value over the seed-1 run and the other seeds' (finite ones)."""
    values = [v for v in [esys] + list(seeds) if isinstance(v, (int, float)) and np.isfinite(v)]
    if len(values) < 2:
        return float("nan"), float("nan"), float("nan"), len(values)
    return min(values), max(values), max(values) - min(values), len(values)


def parity_verdict(esys, yade, scatter, points=False, remaining=ESYS_MODEL_REMAINING):
    """YADE against ESyS: within PARITY (relative; `points`: SHARE_POINTS percentage points), or inside ESyS's
    seed scatter (the range over seeds), or not."""
    if not all(np.isfinite([esys, yade])):
        return "no value from " + " and ".join(n for n, v in (("ESyS", esys), ("YADE", yade)) if not np.isfinite(v))
    diff = yade - esys
    if points:
        if abs(diff) <= SHARE_POINTS:
            return f"agree: within {SHARE_POINTS} points ({diff:+.2f})"
    elif esys != 0 and abs(diff / esys) <= PARITY:
        return f"agree: within {PARITY:.0%} ({diff / esys:+.1%})"
    if np.isfinite(scatter) and abs(diff) <= scatter:
        return (f"agree: the difference ({diff:+.4g}) is inside ESyS's seed scatter ({scatter:.4g}), "
                f"beyond {SHARE_POINTS} points" if points else
                f"agree: the difference ({diff / esys:+.1%}) is inside ESyS's seed scatter ({scatter:.4g}), "
                f"beyond {PARITY:.0%}")
    how = f"{diff:+.2f} points" if points else f"{diff / esys:+.1%}" if esys != 0 else f"{diff:+.4g}"
    return f"differ: YADE - ESyS {how}, ESyS's seed scatter {scatter:.4g}; {remaining}"


def outcome_parity(esys, yade, seeds):
    if esys is None or yade is None:
        return "unstable run"
    others = [s for s in seeds if s is not None]
    if esys == yade:
        return "agree: same outcome" + (f" (ESyS's other seeds: {others})" if others else "")
    if yade in others:
        return f"agree: YADE's outcome is one ESyS gives on another seed ({others})"
    return f"differ: ESyS broke {esys}, YADE broke {yade}; {ESYS_MODEL_REMAINING}"


BRAZILIAN_LAWS = (
    "laws that differ: ESyS's plate contact k = pi R normalK with normalK = 10 E (Table 8; Model/EWallInteraction.hpp:33; "
    "YADE: plate Young 10 E, k = 1.82 E r: ESyS's plates are 17 x stiffer), its BrittleBeam breaking rule with the "
    "moments (Model/RotBondedInteraction.cpp:208-211) and bending moment 0.5 kb theta (Model/ARotBondedInteraction.cpp:408), "
    "its FrictionPrms contacts kn = pi E (R1+R2)/4 (Model/RotFricInteraction.cpp:77,133), Lin/RotDamping 0.002")
STRETCHING_LAWS = (
    "what differs: the clamps (ESyS: glued to walls by NRotBondedWallPrms springs k = pi R normalK in x, y, z, "
    "Model/BWallInteraction.hpp, damped by LinDamping like every particle; YADE: kinematic layers, undamped), the "
    "bond's rest length (ESyS: R1+R2, Model/BondedInteraction.cpp:64; YADE: the initial distance, GenGeo gaps < 1e-5 mm), "
    "contacts NRotFrictionPrms kn = normalK (R1+R2)/2 (Model/FrictionInteraction.cpp:66-70; YADE 2 E R1R2/(R1+R2)), "
    "the drag (ESyS: -viscosity m v, Model/Damping.hpp:120; YADE: LinearDragEngine in radius bins, a particle "
    "within 8 %); the bond spring and its break rule are the same")
STRETCHING_REMAINING = (
    "what still differs with engine_model esys: the bond's rest length (ESyS: R1+R2, Model/BondedInteraction.cpp:64; "
    "YADE: the initial distance, GenGeo gaps < 1e-5 mm), contacts NRotFrictionPrms kn = normalK (R1+R2)/2 against "
    "YADE's 2 normalK R1R2/(R1+R2) (equal for equal radii), the drag (YADE: LinearDragEngine in radius bins, a "
    "particle within 8 %), the clamp spring's shear part (YADE: a bond's incremental shear spring)")
STUDY_DC_OVER_D = 0.011  # the study's d_c 0.10-0.12 mm on D = 10 mm (Figs. 19, 23)
MIN_SHARE = 0.5          # energy shares (percent) below which ratios are not judged (Table 6's bending, twisting)


def tutorial_young(path, series_name=None):
    """Macro E with the tutorial's stress (F_bottom - F_top)/A: from `series_name` if the record has it."""
    s = read_record(path).series
    if len(s) < 3:
        return float("nan")
    stress = s[series_name].to_numpy() if series_name else 2.0 * s.stress_axial.to_numpy()
    e, _, _, _ = uniaxial.macro_elastic(s.strain_axial_gauge, s.strain_diametral, stress)
    return e


def _common(packing, radius_ratio, set_id, esys, yade):
    """The columns of a row that name the case and what each engine's run cost."""
    return {"packing": packing, "radius_ratio": radius_ratio, "set_id": set_id,
            "yade_model": yade.get("engine_model", "yade"),
            "esys_status": esys["status"], "yade_status": yade["status"],
            "esys_particles": esys["particles"], "yade_particles": yade["particles"],
            "esys_steps": esys["steps"], "yade_steps": yade["steps"],
            "esys_wall_seconds": esys["wall_seconds"], "yade_wall_seconds": yade["wall_seconds"]}


def _row(common, quantity, study, esys, yade, verdict, seeds=(), points=False, remaining=ESYS_MODEL_REMAINING):
    lo, hi, spread, n = seed_range(esys, seeds)
    return {**common, "quantity": quantity, "study": study, "esys": esys, "yade": yade,
            "esys_over_study": ratio(esys, study), "yade_over_study": ratio(yade, study),
            "esys_over_yade": ratio(esys, yade), "esys_seed_min": lo, "esys_seed_max": hi, "esys_scatter": spread,
            "esys_seeds": n, "parity": parity_verdict(esys, yade, spread, points, remaining), "verdict": verdict}


# energy shares in the order of the table: (label, key of uniaxial_tables.SHARE_COLUMNS)
SHARE_ROWS = (("normal", "normal"), ("shear", "shear"), ("bending", "bending"), ("twisting", "twisting"),
              ("linear kinetic", "kinetic_linear"), ("rotational kinetic", "kinetic_rotational"))


def compression_values(path, analysed=None):
    """quantity -> value of one compression record (either engine), the energy shares in percent, 'broke' a bool."""
    r = analysed or uniaxial.analyse(path)
    ok = r.get("status") == "ok"
    get = lambda k: float(r.get(k, float("nan"))) if ok else float("nan")  # noqa: E731
    tutorial = "stress_bottom_minus_top" if read_record(path).attrs.get("engine") == "esys-particle" else None
    values = {
        "macro E / micro E": get("macro_young_Pa") / r["micro_young_Pa"],
        "macro E / micro E, stress (F_bottom - F_top)/A (ESyS tutorial)": tutorial_young(path, tutorial)
        / r["micro_young_Pa"],
        "macro nu": get("macro_poisson"),
        "peak stress (MPa)": get("peak_stress_Pa") / MPA,
    }
    for label, name in SHARE_ROWS:
        values[f"{label} energy share (%, breaking range)"] = float(r.get(f"share_{SHARE_COLUMNS[name][0]}", float("nan")))
    values["broke"] = bool(r["broke"]) if ok else None
    return values


def case_rows(packing, radius_ratio, esys_path, yade_path, macro_ref, potential_ref, kinetic_ref, seed_paths=()):
    esys, yade = uniaxial.analyse(esys_path), uniaxial.analyse(yade_path)
    ev, yv = compression_values(esys_path, esys), compression_values(yade_path, yade)
    seeds = [compression_values(p) for p in seed_paths]
    twin = study_twin(esys, macro_ref)
    study = {"macro E / micro E": twin.macro_young_GPa * 1e9 / (twin.micro_young_MPa * MPA) if twin is not None
             else float("nan"), "macro nu": float(twin.macro_poisson) if twin is not None else float("nan")}
    study["macro E / micro E, stress (F_bottom - F_top)/A (ESyS tutorial)"] = study["macro E / micro E"]
    study_broke = (esys["set_id"] in potential_ref.index) if twin is not None else None  # Table 6: the broken ones
    common = _common(packing, radius_ratio, esys["set_id"], esys, yade)
    on_esys_model = common["yade_model"] == "esys"
    break_laws = ESYS_MODEL_REMAINING if on_esys_model else breaking_laws(yade["breaking_rule"])
    rows = []
    for quantity in list(ev)[:4]:
        st = study.get(quantity, float("nan"))
        laws = break_laws if quantity.startswith("peak") or on_esys_model else LAW_DIFFERENCES
        rows.append(_row(common, quantity, st, ev[quantity], yv[quantity],
                         numeric_verdict(st, ev[quantity], yv[quantity], laws), [v[quantity] for v in seeds],
                         remaining=laws))
    for label, name in SHARE_ROWS:
        quantity = f"{label} energy share (%, breaking range)"
        study_key = SHARE_COLUMNS[name][1]
        ref = potential_ref if study_key in potential_ref.columns else kinetic_ref
        st = float(ref.loc[esys["set_id"], study_key]) if twin is not None and esys["set_id"] in ref.index \
            else float("nan")
        e, y = ev[quantity], yv[quantity]
        if not np.isfinite(e) and not np.isfinite(y):
            continue
        verdict = (numeric_verdict(st, e, y, break_laws)
                   if max(abs(e), abs(y)) >= MIN_SHARE else f"shares below {MIN_SHARE} %: not judged")
        rows.append(_row(common, quantity, st, e, y, verdict, [v[quantity] for v in seeds], points=True,
                         remaining=break_laws))
    rows.append({**common, "quantity": "broke", "study": str(study_broke), "esys": str(ev["broke"]),
                 "yade": str(yv["broke"]), "esys_over_study": float("nan"), "yade_over_study": float("nan"),
                 "esys_over_yade": float("nan"), "esys_seeds": 1 + len(seeds),
                 "parity": outcome_parity(ev["broke"], yv["broke"], [v["broke"] for v in seeds]),
                 "verdict": outcome_verdict(study_broke, ev["broke"], yv["broke"], break_laws)})
    return rows


def comparison(cases, esys_paths, yade_paths, reference, scatter=None):
    if not len(cases) == len(esys_paths) == len(yade_paths):
        raise SystemExit(f"{len(cases)} cases, {len(esys_paths)} ESyS and {len(yade_paths)} YADE records")
    macro_ref, potential_ref, kinetic_ref = study_tables(reference)
    scatter = scatter or [[] for _ in cases]
    rows = []
    for (packing, radius_ratio, set_id), e, y, seeds in zip(cases, esys_paths, yade_paths, scatter):
        for path in [e, y] + list(seeds):
            got = read_record(path).params.get("set_id")
            if got != set_id:
                raise SystemExit(f"{path}: set {got}, expected {set_id}")
        rows.extend(case_rows(packing, radius_ratio, e, y, macro_ref, potential_ref, kinetic_ref, seeds))
    return rows


BRAZILIAN_QUANTITIES = (("Pmax (N)", "Pmax_N", float("nan")), ("d_c / D", "d_c_over_D", STUDY_DC_OVER_D),
                        ("Epot at d_c (J)", "Epot_dc_J", float("nan")),
                        ("plate load imbalance at d_c", "load_imbalance_at_dc", float("nan")),
                        ("share of breaks within R/4 of the loading diameter", "breaks_in_band", float("nan")))


def brazilian_rows(esys_paths, yade_paths, scatter=None):
    """Per disc: Pmax, d_c/D, Epot(d_c), load imbalance at d_c, breaks on the loading diameter (analysis/brazilian.py)."""
    from analysis import brazilian

    if len(esys_paths) != len(yade_paths):
        raise SystemExit(f"{len(esys_paths)} ESyS and {len(yade_paths)} YADE Brazilian records")
    scatter = scatter or [[] for _ in esys_paths]
    ok = lambda r, k: float(r[k]) if r["status"] == "ok" else float("nan")  # noqa: E731
    rows = []
    for e_path, y_path, seed_paths in zip(esys_paths, yade_paths, scatter):
        e, y = brazilian.analyse(e_path), brazilian.analyse(y_path)
        seeds = [brazilian.analyse(p) for p in seed_paths]
        if e["run_id"] != y["run_id"]:
            raise SystemExit(f"{e_path} is disc {e['run_id']}, {y_path} is {y['run_id']}")
        common = _common(e["run_id"], e["rmax_over_rmin"], "brazilian", e, y)
        laws = ESYS_MODEL_REMAINING if common["yade_model"] == "esys" else BRAZILIAN_LAWS
        for quantity, key, study in BRAZILIAN_QUANTITIES:
            ev, yv = ok(e, key), ok(y, key)
            rows.append(_row(common, quantity, study, ev, yv, numeric_verdict(study, ev, yv, laws),
                             [ok(r, key) for r in seeds], remaining=laws))
    return rows


def stretching_rows(esys_paths, yade_paths, reference, young_fit, scatter=None):
    """Per model: macro E / normalK of the calibration pull (Table 10), strength (MPa) at each other velocity
    (Table 11)."""
    from analysis import stretching
    from analysis.stretching_tables import is_study_twin, study_tables as stretching_study_tables, study_value

    if len(esys_paths) != len(yade_paths):
        raise SystemExit(f"{len(esys_paths)} ESyS and {len(yade_paths)} YADE stretching records")
    young_ref, strength_ref, _ = stretching_study_tables(reference)
    scatter = scatter or [[] for _ in esys_paths]
    rows = []
    for e_path, y_path, seed_paths in zip(esys_paths, yade_paths, scatter):
        er, yr = read_record(e_path), read_record(y_path)
        seed_records = [read_record(p) for p in seed_paths]
        e, y = stretching.summary(er), stretching.summary(yr)
        seeds = [stretching.summary(r) for r in seed_records]
        if (e["model"], e["velocity_mm_s"]) != (y["model"], y["velocity_mm_s"]):
            raise SystemExit(f"{e_path} is {e['model']} at {e['velocity_mm_s']} mm/s, {y_path} is "
                             f"{y['model']} at {y['velocity_mm_s']} mm/s")
        model, v = e["model"], e["velocity_mm_s"]
        twin = is_study_twin(model, e["normalK"], young_ref)
        common = _common("stretching_plate", float("nan"), f"{model} at {v:g} mm/s", e, y)
        laws = STRETCHING_REMAINING if common["yade_model"] == "esys" else STRETCHING_LAWS
        young = lambda r: stretching.macro_young(r.series.strain, r.series.stress, young_fit)[0] / r.params["normalK_Pa"]  # noqa: E731
        if er.params.get("calibration"):
            ee, ye = young(er), young(yr)
            st = float(young_ref.loc[model, "macro_young_GPa"]) * 1e9 / er.params["normalK_Pa"] if twin else float("nan")
            rows.append(_row(common, "macro E / normalK (calibration pull)", st, ee, ye,
                             numeric_verdict(st, ee, ye, laws), [young(r) for r in seed_records], remaining=laws))
        st = float(study_value(strength_ref, v, model)) if twin else float("nan")
        es, ys = e["strength_Pa"] / MPA, y["strength_Pa"] / MPA
        rows.append(_row(common, "strength (MPa)", st, es, ys, numeric_verdict(st, es, ys, laws),
                         [r["strength_Pa"] / MPA for r in seeds], remaining=laws))
        broken = lambda r: r["bonds_broken"] / r["bonds_initial"]  # noqa: E731
        rows.append(_row(common, "bonds broken / initial", float("nan"), broken(e), broken(y),
                         numeric_verdict(float("nan"), broken(e), broken(y), laws),
                         [broken(r) for r in seeds], remaining=laws))
    return rows


CALVING_LAWS = (
    "what differs: ESyS's BrittleBeam rule with the moments and bending moment "
    "0.5 kb theta against the YADE run's engine_model, contacts FrictionPrms kn = pi E (R1+R2)/4 with staticMu 0.6 / "
    "dynamicMu 0.4 (Model/RotFricInteraction.cpp), Lin/RotDamping 0.002 1/s all along (YADE: none after release), the "
    "preload's damping (ESyS: velocities zeroed every sample; YADE: local damping 0.3); docs/engine_comparison.md")
# (label, record attribute or (receiver column, None) for its peak |a|)
CALVING_QUANTITIES = (("t_crack (s)", "t_crack"), ("t_detach (s)", "t_detach"), ("t_impact (s)", "t_impact"),
                      ("main body kept fraction", "main_body_kept_fraction"),
                      ("largest fragment share", "largest_fragment_share"),
                      ("peak |a| water R1 (m/s2)", ("water_R1", None)), ("peak |a| ice R1 (m/s2)", ("ice_R1", None)))


def calving_values(path):
    """quantity -> value of one calving record (either engine); NaN for an unstable run or a missing series."""
    r = read_record(path)
    values = {}
    for label, key in CALVING_QUANTITIES:
        if r.attrs.get("status") != "ok":
            values[label] = float("nan")
        elif isinstance(key, tuple):
            columns = [f"{key[0]}_a{q}" for q in "xyz"]
            values[label] = (float(np.sqrt(sum(r.series[c].to_numpy() ** 2 for c in columns)).max())
                             if all(c in r.series for c in columns) and len(r.series) else float("nan"))
        else:
            values[label] = float(r.attrs.get(key, float("nan")))
    return r.attrs, values


def calving_rows(esys_paths, yade_paths):
    """Per scenario: event times, the design goals' fractions and the R1 receivers' peaks, ESyS beside YADE."""
    if len(esys_paths) != len(yade_paths):
        raise SystemExit(f"{len(esys_paths)} ESyS and {len(yade_paths)} YADE calving records")
    rows = []
    for e_path, y_path in zip(esys_paths, yade_paths):
        (ea, ev), (ya, yv) = calving_values(e_path), calving_values(y_path)
        scenario = ea.get("params", {}).get("scenario")
        if scenario != ya.get("params", {}).get("scenario"):
            raise SystemExit(f"{e_path} is scenario {scenario}, {y_path} is {ya.get('params', {}).get('scenario')}")
        common = _common("calving", float("nan"), scenario, ea, ya)
        for label, _ in CALVING_QUANTITIES:
            rows.append(_row(common, label, float("nan"), ev[label], yv[label],
                             numeric_verdict(float("nan"), ev[label], yv[label], CALVING_LAWS), remaining=CALVING_LAWS))
    return rows


LAW_MARKERS = ("; laws that differ: ", "; what differs: ", "; what still differs ")


def markdown(table):
    """The table for reading: one column per engine, the verdicts short, each list of differing laws once as a note."""
    notes, lines = [], []

    def short(verdict):
        for marker in LAW_MARKERS:
            if marker in verdict:
                head, laws = verdict.split(marker, 1)
                laws = marker.strip("; ") + " " + laws
                if laws not in notes:
                    notes.append(laws)
                return f"{head} [{notes.index(laws) + 1}]"
        return verdict

    seed_range = [f"{lo:.4g} - {hi:.4g} ({int(n)})" if np.isfinite(lo) else "" for lo, hi, n in
                  zip(table.esys_seed_min, table.esys_seed_max, table.esys_seeds.fillna(0))]
    frame = table.assign(case=table.packing + " " + table.set_id.astype(str), seed_range=seed_range,
                         parity=table.parity.astype(object).fillna("").map(short), verdict=table.verdict.map(short))
    frame = frame[["case", "quantity", "study", "esys", "seed_range", "yade", "esys_over_yade", "parity",
                   "verdict"]].rename(
        columns={"esys": "ESyS", "seed_range": "ESyS over seeds (n)", "yade": "YADE", "esys_over_yade": "ESyS/YADE",
                 "parity": "YADE against ESyS", "verdict": "against the study"})
    lines.append(frame.to_markdown(index=False, floatfmt=".4g"))
    lines.append("")
    lines += [f"[{k}] {note}" for k, note in enumerate(notes, 1)]
    lines.append("")
    models = sorted(set(table.yade_model.dropna()))
    lines.append(f"YADE's model: engine_model {', '.join(models)}. \"YADE against ESyS\": agree when YADE/ESyS is within "
                 f"{PARITY:.0%} (energy shares: {SHARE_POINTS} percentage points) or the difference is no larger than "
                 "ESyS's range over its GenGeo seeds (a difference inside the scatter counts as agreement).")
    lines.append("")
    lines.append("Full rows (ratios to the study, seed ranges, statuses, particles, steps, wall seconds): the CSV beside "
                 "this file.")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--esys", nargs="*", default=[], help="ESyS compression records")
    parser.add_argument("--yade", nargs="*", default=[], help="YADE compression records (same order)")
    parser.add_argument("--cases", default="[]", help="JSON [[packing, radius ratio, set_id], ...] of the compression")
    parser.add_argument("--brazilian-esys", nargs="*", default=[])
    parser.add_argument("--brazilian-yade", nargs="*", default=[])
    parser.add_argument("--stretching-esys", nargs="*", default=[])
    parser.add_argument("--stretching-yade", nargs="*", default=[])
    parser.add_argument("--calving-esys", nargs="*", default=[], help="ESyS calving records")
    parser.add_argument("--calving-yade", nargs="*", default=[], help="YADE calving records (same order)")
    parser.add_argument("--scatter", default="{}", help="JSON {compression|brazilian|stretching: [[the other seeds' "
                        "ESyS records of case 1], ...]} (ESyS's seed scatter)")
    parser.add_argument("--young-fit", default="[0.3, 0.8]", help="JSON: stretching macro E fit range (fractions of the peak)")
    parser.add_argument("--reference", required=True)
    parser.add_argument("--csv", required=True)
    parser.add_argument("--md", required=True)
    parser.add_argument("--keep-other-cases", metavar="CSV", help="a copy of a finished table: its rows of every case "
                        "(packing and set_id) not made by this call are kept (one scene rerun alone; Snakemake deletes "
                        "the rule's outputs before it runs, so this is a command of its own)")
    add_provenance_argument(parser)
    a = parser.parse_args()
    import pandas as pd

    # the YADE runs' model is the table's; ESyS-Particle's records are the esys columns
    check_records(a.yade + a.brazilian_yade + a.stretching_yade + a.calving_yade, a.provenance)

    scatter = json.loads(a.scatter)
    rows = comparison(json.loads(a.cases), a.esys, a.yade, a.reference, scatter.get("compression"))
    rows += brazilian_rows(a.brazilian_esys, a.brazilian_yade, scatter.get("brazilian"))
    rows += stretching_rows(a.stretching_esys, a.stretching_yade, a.reference, tuple(json.loads(a.young_fit)),
                            scatter.get("stretching"))
    rows += calving_rows(a.calving_esys, a.calving_yade)
    table = pd.DataFrame(rows, columns=COLUMNS)
    if a.keep_other_cases:
        check_tables([a.keep_other_cases], a.provenance)
        kept = pd.read_csv(a.keep_other_cases)
        made = set(zip(table.packing, table.set_id.astype(str)))
        kept = kept[[(p, str(s)) not in made for p, s in zip(kept.packing, kept.set_id)]]
        table = pd.concat([kept, table], ignore_index=True)[COLUMNS]
    write_table(table, a.csv, a.md, markdown=markdown(table), provenance=a.provenance)
    with_ratio = table[["packing", "set_id", "quantity", "study", "esys", "yade", "verdict"]]
    print(with_ratio.to_string(max_colwidth=70))


if __name__ == "__main__":
    main()
