"""The ice cohesion from the study's three design goals (Section 5.2; docs/calving_cohesion.md).

    python -m analysis.calving_cohesion --records results/runs/calving_cohesion/*.h5 \
        --out results/tables/calving_cohesion.csv [--md results/tables/calving_cohesion.md] \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

One row per record (scenario x cohesion, rule calving_cohesion_run): the goals as the calving claims judge them
(analysis/claims/calving.py, whose thresholds are imported here), with band zero (one seed, no scatter):
  1. the overhang breaks off under its own weight: record attribute `detached`;
  2. the main body does not collapse: main_body_kept_fraction >= KEPT_FRACTION;
  3. the block breaks into pieces on hitting the water: at least two falling fragments of >= 3 particles, or the
     largest fragment below PIECE_SHARE of the fallen particles.
A run whose status is not 'ok' (watchdog) never meets all three (meets_all). Then one choice row: the cohesions that meet all three in
every searched scenario (admissible), and the chosen one: in the longest run of neighbouring admissible grid values
(its interval; ties to the run nearest the study's similar 1e6 Pa, then the larger), the value nearest in log to the
interval's centre, whose bounds lie halfway (in log) to the failing neighbours (ties to the study's side): the value
with most room on both sides, not the edge nearest the study's value, which a scenario of the default set or another
seed could push out. With none admissible the choice row says so and names no value.
"""
import argparse
import math
import os

import pandas as pd

from analysis.claims.calving import KEPT_FRACTION, MIN_PIECES, PIECE_SHARE, breaks_into_pieces
from analysis.records import read_record
from analysis.tables import add_provenance_argument, provenance, write_table

# The study's 1e3 Pa (Table 13, in its g/1000 units) under the similarity of docs/calving.md (C x 1000).
STUDY_COHESION_PA = 1.0e6
FLOAT_FORMAT = "%.6g"  # the cohesions as their %g labels (plan/calving_cohesion.py), so the choice reads back exactly

RUN_COLUMNS = ["row", "scenario", "cohesion_Pa", "detached", "main_body_kept_fraction", "main_body_kept",
               "falling_fragments", "falling_fragments_ge3", "largest_fragment_share", "breaks_into_pieces",
               "meets_all", "status", "stop_reason", "wall_seconds"]
CHOICE_COLUMNS = ["admissible_Pa", "interval_low_Pa", "interval_high_Pa", "failing_below_Pa", "failing_above_Pa",
                  "note"]
NONE_ADMISSIBLE = "no searched cohesion meets all three goals in every searched scenario"


def goals_row(attrs):
    """One row of the table from a record's attributes (analysis.records.read_record(...).attrs)."""
    params = attrs["params"]
    ok = attrs["status"] == "ok"
    detached = bool(attrs["detached"])
    kept = float(attrs["main_body_kept_fraction"])
    share = float(attrs["largest_fragment_share"])
    pieces = breaks_into_pieces(int(attrs["falling_fragments_ge3"]), share)
    main_kept = kept >= KEPT_FRACTION
    return {
        "row": "run", "scenario": params["scenario"], "cohesion_Pa": float(params["ice"]["cohesion_Pa"]),
        "detached": detached, "main_body_kept_fraction": kept, "main_body_kept": main_kept,
        "falling_fragments": int(attrs["falling_fragments"]), "falling_fragments_ge3": int(attrs["falling_fragments_ge3"]),
        "largest_fragment_share": share, "breaks_into_pieces": pieces is True,
        "meets_all": ok and detached and main_kept and pieces is True,
        "status": attrs["status"], "stop_reason": attrs["stop_reason"], "wall_seconds": float(attrs["wall_seconds"]),
    }


def log_distance(cohesion, reference):
    return abs(math.log(cohesion / reference))


def choose(rows, reference=STUDY_COHESION_PA):
    """The choice from the run rows: a dict with admissible (sorted list), chosen (or None), the interval around the
    chosen value on the grid and its failing neighbours, and a note."""
    frame = pd.DataFrame(rows)
    scenarios = sorted(set(frame.scenario))
    grid = sorted(set(frame.cohesion_Pa))
    admissible = []
    for c in grid:
        at = frame[frame.cohesion_Pa == c]
        if set(at.scenario) == set(scenarios) and bool(at.meets_all.all()):
            admissible.append(c)
    out = {"scenarios": scenarios, "grid": grid, "admissible": admissible, "chosen": None, "interval": None,
           "failing_below": None, "failing_above": None}
    if not admissible:
        out["note"] = f"{NONE_ADMISSIBLE} ({', '.join(scenarios)} at {', '.join(f'{c:g}' for c in grid)} Pa)"
        return out
    # the admissible run of the grid (neighbouring values that all meet the goals) with the most values, ties to the
    # one nearest the reference; its bounds halfway (in log) to the failing neighbours, or its end values if open
    runs, run = [], []
    for c in grid:
        if c in admissible:
            run.append(c)
        elif run:
            runs.append(run)
            run = []
    if run:
        runs.append(run)
    best = max(runs, key=lambda r: (len(r), -round(min(log_distance(c, reference) for c in r), 12), r[-1]))
    lo, hi = grid.index(best[0]), grid.index(best[-1])
    below = grid[lo - 1] if lo > 0 else None
    above = grid[hi + 1] if hi < len(grid) - 1 else None
    low_bound = math.sqrt(below * best[0]) if below else best[0]
    high_bound = math.sqrt(best[-1] * above) if above else best[-1]
    centre = math.sqrt(low_bound * high_bound)
    # the value farthest from both failing sides: nearest the interval's centre, ties to the reference's side
    chosen = min(best, key=lambda c: (round(log_distance(c, centre), 12), log_distance(c, reference)))
    out.update(chosen=chosen, interval=(best[0], best[-1]), failing_below=below, failing_above=above)
    gaps = [c for c in admissible if c not in best]
    note = (f"{chosen:g} Pa: the admissible value nearest (in log) to the centre {centre:.3g} Pa of the admissible "
            f"interval, whose bounds lie halfway (in log) between "
            f"{'the grid' if below is None else format(below, 'g')} and {best[0]:g} Pa and between {best[-1]:g} and "
            f"{'the grid' if above is None else format(above, 'g')} Pa; the study's similar value is {reference:g} Pa"
            f" ({'admissible' if reference in admissible else 'not admissible'})")
    if below is None or above is None:
        note += " (an open end: the grid does not bracket that bound, the interval's end value stands for it)"
    if gaps:
        note += f"; also admissible, apart from that interval: {', '.join(f'{c:g}' for c in gaps)} Pa"
    out["note"] = note
    return out


def choice_row(choice):
    def num(x):
        return float("nan") if x is None else x

    return {"row": "choice", "scenario": "all of " + " ".join(choice["scenarios"]),
            "cohesion_Pa": num(choice["chosen"]), "meets_all": bool(choice["admissible"]),
            "admissible_Pa": " ".join(f"{c:g}" for c in choice["admissible"]) or "none",
            "interval_low_Pa": num(choice["interval"] and choice["interval"][0]),
            "interval_high_Pa": num(choice["interval"] and choice["interval"][1]),
            "failing_below_Pa": num(choice["failing_below"]), "failing_above_Pa": num(choice["failing_above"]),
            "note": choice["note"]}


def table(rows, reference=STUDY_COHESION_PA):
    """The run rows (scenario, then cohesion) and the choice row, with the columns of RUN_COLUMNS + CHOICE_COLUMNS."""
    runs = sorted(rows, key=lambda r: (r["scenario"], r["cohesion_Pa"]))
    choice = choose(runs, reference)
    frame = pd.DataFrame(runs + [choice_row(choice)])
    return frame.reindex(columns=RUN_COLUMNS + CHOICE_COLUMNS), choice


def chosen_cohesion(path):
    """The chosen cohesion of a written table (None when none was admissible)."""
    frame = pd.read_csv(path)
    value = frame.loc[frame.row == "choice", "cohesion_Pa"].iloc[0]
    return None if pd.isna(value) else float(value)


def markdown(frame, choice):
    runs = frame[frame.row == "run"][RUN_COLUMNS[1:]]
    lines = ["# Ice cohesion from the three design goals (Section 5.2)", "",
             f"Goals (analysis/claims/calving.py): 1 detached; 2 main body kept >= {KEPT_FRACTION:g}; 3 at least "
             f"{MIN_PIECES} falling fragments of >= 3 particles or the largest below {PIECE_SHARE:g} of the fallen "
             "particles. A run whose status is not 'ok' never meets all three.", "",
             runs.to_markdown(index=False, floatfmt=".4g"), "", "## Choice", ""]
    if choice["chosen"] is None:
        lines.append(f"**None admissible**: {choice['note']}. config calving.ice.cohesion_Pa is not set by this "
                     "search.")
    else:
        lines += [f"Admissible (all three goals in every scenario): {', '.join(f'{c:g}' for c in choice['admissible'])} Pa.",
                  "", f"**Chosen: {choice['chosen']:g} Pa**: {choice['note']}."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--records", nargs="+", required=True, help="HDF5 records of rule calving_cohesion_run")
    parser.add_argument("--out", required=True, help="the CSV table")
    parser.add_argument("--md", help="the Markdown table (default: --out with .md)")
    add_provenance_argument(parser)
    args = parser.parse_args(argv)
    made_with = provenance(args)
    rows = [goals_row(read_record(path).attrs) for path in args.records]
    frame, choice = table(rows)
    md = args.md or os.path.splitext(args.out)[0] + ".md"
    write_table(frame, args.out, md, float_format=FLOAT_FORMAT, markdown=markdown(frame, choice), provenance=made_with)
    print(choice["note"])


if __name__ == "__main__":
    main()
