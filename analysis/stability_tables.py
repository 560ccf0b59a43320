"""The stability sweep's table (rules/stability.smk, docs/stability.md).

    python -m analysis.stability_tables --records results/runs/stability/*.h5 \
        --csv results/tables/stability.csv --md results/tables/stability.md [--tolerance 0.01] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

One row per run: case, dt factor, dt, the study's bound (Eq. 21), YADE's P-wave estimate, the bonded
network's (Gershgorin) bound, dt over each, the energy imbalance (final and largest over the run),
planned steps, steps to detection against 1 % of the planned steps, verdict and stop reason.
Verdicts: 'stable' (status ok, |imbalance| within the tolerance at every record); 'stable, energy
unaccounted above tolerance' (status ok, the balance open on the side of energy lost, never of energy
created: with bonds broken, the released energy is a lower bound between records); 'suspect: energy
from nothing' (status ok but at some record more energy than the work: a blow-up the watchdog
missed); 'unstable, stopped within 1 %' and 'unstable, stopped late' (status unstable: the
watchdog's reason is in `stop_reason`). energy_imbalance_min is the most negative imbalance of the run.
"""
import argparse
import sys

import numpy as np
import pandas as pd

from analysis.energy_balance import TERMS, balance
from analysis.records import read_record
from analysis.tables import add_provenance_argument, provenance, write_table

COLUMNS = ["case", "dt_factor", "dt_s", "bound_eq21_s", "yade_pwave_s", "network_bound_s", "dt_over_eq21",
           "dt_over_pwave", "dt_over_network", "energy_imbalance", "energy_imbalance_max", "energy_imbalance_min",
           "steps_planned",
           "steps_run", "steps_to_detection", "detection_limit_steps", "bonds_broken", "verdict", "stop_reason"]


def verdict(status, steps_to_detection, limit, imbalance_max, imbalance_min, tolerance):
    if status == "unstable":
        if 0 <= steps_to_detection <= limit:
            return "unstable, stopped within 1 %"
        return "unstable, stopped late"
    if status != "ok":
        return f"status {status!r}"
    if not (np.isfinite(imbalance_max) and np.isfinite(imbalance_min)) or imbalance_min < -tolerance:
        return "suspect: energy from nothing"
    if imbalance_max > tolerance:
        return "stable, energy unaccounted above tolerance"
    return "stable"


def row_of(path, tolerance):
    record = read_record(path)
    a, p = record.attrs, record.params
    planned = int(a.get("steps_planned", p.get("max_steps", -1)))
    detection = int(a.get("steps_to_detection", -1))
    limit = 0.01 * planned
    energy = balance(record.series, [t for t in TERMS["uniaxial_compression"] if t in record.series])
    lowest = float(np.min(energy["imbalance"])) if len(energy["imbalance"]) else np.nan
    bonds = record.series.get("bonds_intact")
    broken = int(a["bonds_initial"] - bonds.iloc[-1]) if bonds is not None and len(bonds) else -1
    return {
        "case": p.get("stability_case", p.get("set_id")),
        "dt_factor": a["dt_fraction"],
        "dt_s": a["dt"],
        "bound_eq21_s": a["dt_bound_eq21"],
        "yade_pwave_s": a["dt_bound_pwave"],
        "network_bound_s": a.get("dt_bound_network", np.nan),
        "dt_over_eq21": a["dt"] / a["dt_bound_eq21"],
        "dt_over_pwave": a["dt"] / a["dt_bound_pwave"],
        "dt_over_network": a["dt"] / a["dt_bound_network"] if "dt_bound_network" in a else np.nan,
        "energy_imbalance": energy["energy_imbalance"],
        "energy_imbalance_max": energy["energy_imbalance_max"],
        "energy_imbalance_min": lowest,
        "steps_planned": planned,
        "steps_run": int(a["steps"]) - int(a.get("start_step", 0)),
        "steps_to_detection": detection if detection >= 0 else np.nan,
        "detection_limit_steps": limit,
        "bonds_broken": broken,
        "verdict": verdict(a.get("status"), detection, limit, energy["energy_imbalance_max"], lowest, tolerance),
        "stop_reason": a.get("stop_reason", ""),
    }


def stability_table(paths, tolerance):
    frame = pd.DataFrame([row_of(path, tolerance) for path in paths], columns=COLUMNS)
    order = {case: k for k, case in enumerate(dict.fromkeys(frame.case))}
    return frame.sort_values(["case", "dt_factor"], key=lambda s: s.map(order) if s.name == "case" else s,
                             kind="stable").reset_index(drop=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--records", nargs="+", required=True)
    parser.add_argument("--csv", required=True)
    parser.add_argument("--md")
    parser.add_argument("--tolerance", type=float, default=0.01,
                        help="|energy imbalance| above which a stable run is flagged (config stability.imbalance_tolerance)")
    add_provenance_argument(parser)
    args = parser.parse_args(argv)
    made_with = provenance(args)
    table = stability_table(args.records, args.tolerance)
    write_table(table, args.csv, args.md, provenance=made_with)
    for verdict_, group in table.groupby("verdict", sort=False):
        print(f"{verdict_}: {len(group)} runs: " + ", ".join(f"{c} x{f:g}" for c, f in zip(group.case, group.dt_factor)))
    unstable = table[table.verdict.str.startswith("unstable")]
    if len(unstable):
        print("steps to detection (1 % limit): " + ", ".join(
            f"{c} x{f:g}: {int(s)} ({lim:g})" for c, f, s, lim in zip(unstable.case, unstable.dt_factor,
                                                                   unstable.steps_to_detection,
                                                                   unstable.detection_limit_steps)))
    stable = table[table.verdict.str.startswith("stable")]
    if len(stable):
        print(f"energy imbalance of stable runs: final {stable.energy_imbalance.abs().max():.3e} at most, "
              f"largest over a run {stable.energy_imbalance_max.max():.3e}")


if __name__ == "__main__":
    sys.exit(main())
