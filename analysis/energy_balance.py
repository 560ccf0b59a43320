"""Energy balance of run records: external work against everything it can have gone into.

    python -m analysis.energy_balance results/runs/uniaxial_compression/*.h5 [--csv out.csv]

Balance per record row: W_external = kinetic (linear + rotational) + elastic (intact bonds, particle
contacts, wall/plate contacts) + dissipated (YADE's local damping `nonviscDamp`, frictional sliding
`shearDissip`) + released by broken bonds (+ E_gravity, YADE's gravWork = minus the work of gravity,
where a compression run switches gravity on). YADE tracks the kinetic and the dissipated terms; the wall
work, the wall-contact energy and the released energy are computed in the scene (yade_scripts/dem/:
WallWork, wall_contact_energy, BondBook). The relative imbalance at a row is
(W - sum of terms) / scale, scale = the run's largest |W| or sum of terms (yade_scripts/energy_imbalance.py,
which dem.energies.energy_balance uses to store it with the record). Negative: energy from nothing (a blow-up).

Which terms a scene records:
- uniaxial_compression (and the stability sweep, which runs it): every term.
- brazilian: E_bond (the four bond modes summed), E_contact, E_plate, kinetic; from this version on
  also E_damping, E_friction, E_released. Older records lack them: the terms missing are listed.
- E_bending (and E_bond) is the bending energy as the run's engine model reports it: with engine_model esys
  ESyS's e_pot_bend, 0.5 Mb^2/kb, half of what the bending spring stores under ESyS's moment 0.5 kb theta;
  E_bending_unreported is the other half (0 with engine_model yade; absent from ESyS's own records).
- stretching and calving: not balanced here. Stretching's viscous drag (LinearDragEngine) and the
  clamps' work are not recorded; calving is loaded by gravity (YADE's gravWork) and its water is
  unbonded: neither record has the columns.
"""
import argparse
import sys

import numpy as np
import pandas as pd

from analysis.records import read_record
from yade_scripts.energy_imbalance import relative_imbalance  # the formula the records store

TERMS = {
    "uniaxial_compression": ["Ek_linear", "Ek_rotational", "E_normal", "E_shear", "E_bending", "E_bending_unreported",
                             "E_twisting", "E_contacts", "E_walls", "E_damping", "E_friction", "E_released",
                             "E_gravity"],
    "brazilian": ["Ek_linear", "Ek_rotational", "E_bond", "E_bending_unreported", "E_contact", "E_plate", "E_damping",
                  "E_friction", "E_released"],
}


def balance(series, terms, work="W_external"):
    """Imbalance of a series (DataFrame or dict of arrays): dict with final, max |.|, scale and the series."""
    stored = sum((np.asarray(series[t], dtype=float) for t in terms), np.zeros(len(series[work])))
    result, imbalance = relative_imbalance(series[work], stored)
    result["imbalance"] = imbalance
    return result


def record_balance(record):
    """Balance of one analysis.records.Record; 'missing' lists the scene's terms the record lacks."""
    scene = record.attrs.get("scene")
    terms = TERMS.get(scene)
    if terms is None or "W_external" not in record.series:
        return {"scene": scene, "energy_imbalance": np.nan, "energy_imbalance_max": np.nan, "energy_scale": np.nan,
                "missing": "not balanced for this scene (see analysis/energy_balance.py)"}
    present = [t for t in terms if t in record.series]
    result = balance(record.series, present)
    result.pop("imbalance")
    result.update({"scene": scene, "missing": " ".join(t for t in terms if t not in present)})
    return result


def balance_table(paths):
    rows = []
    for path in paths:
        record = read_record(path)
        row = {"record": path, "status": record.attrs.get("status"), "steps": record.attrs.get("steps")}
        row.update(record_balance(record))
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("records", nargs="+")
    parser.add_argument("--csv", help="write the table here as CSV")
    args = parser.parse_args(argv)
    table = balance_table(args.records)
    if args.csv:
        from analysis.tables import write_table
        write_table(table, args.csv)
    with pd.option_context("display.width", 200, "display.max_columns", 20, "display.max_colwidth", 60):
        print(table.to_string(index=False))


if __name__ == "__main__":
    sys.exit(main())
