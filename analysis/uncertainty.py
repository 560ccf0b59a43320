"""The seed scatter behind every verdict (`snakemake uncertainty`, rules/uncertainty.smk): the quantities the claims
rest on, measured on GenGeo packings of other seeds than the config's own, beside the default run.

    python -m analysis.uncertainty --runs '[["brazilian", "brazilian_g200", 1, "results/runs/brazilian/brazilian_g200.h5"],
        ["brazilian", "brazilian_g200", 2, "results/runs/uncertainty/brazilian/brazilian_g200_s2.h5"], ...]' \
        --table results/tables/seed_scatter.csv --provenance '{"engine_model": "esys", "tier": "laptop"}'
        (rule seed_scatter writes the list from plan/uncertainty.py)

One row per scene, case and quantity (the per-run keys of the scene's own analysis: analysis.uniaxial.analyse,
analysis.brazilian.analyse, analysis.stretching.summary, analysis.calving.scenario_summary and receiver_metrics as
`<medium>_<receiver>_<key>`), with the values per seed, their mean, sample standard deviation and its ratio to
|mean|. SeedScatter reads the table for the claims.
"""
import argparse
import math
import os

import numpy as np
import pandas as pd

from analysis.claim_stats import SEED_SD_FACTOR
from analysis.tables import add_provenance_argument, check_records, write_table

COLUMNS = ["scene", "case", "quantity", "seeds", "values", "n", "mean", "sd", "rel_sd"]
RUN_COST = {"wall_seconds", "cpu_seconds", "cpu_s", "loop_seconds", "packing_seconds"}  # the machine's, not the seed's


class SeedScatter:
    """The seed-scatter table, looked up by scene, quantity and (optionally) case."""

    def __init__(self, frame=None):
        self.frame = frame if frame is not None else pd.DataFrame(columns=COLUMNS)

    @classmethod
    def from_csv(cls, path):
        if not path or not os.path.exists(path):
            return cls()
        return cls(pd.read_csv(path, dtype={"case": str, "seeds": str, "values": str}))

    @classmethod
    def from_rows(cls, rows):
        return cls(pd.DataFrame(rows, columns=COLUMNS))

    def _rows(self, scene, quantity, case=None):
        f = self.frame
        f = f[(f.scene == scene) & (f.quantity == quantity) & (f.n >= 2)]
        return f if case is None else f[f["case"] == case]

    def rel_sd(self, scene, quantity, case=None):
        """sd / |mean| of one case, or with case None (or a case without seeds of its own) the scene's pooled one:
        the root mean square over the cases measured, each sd estimate from 3 seeds being rough on its own. NaN when
        nothing was measured."""
        f = self._rows(scene, quantity, case)
        if not len(f) and case is not None:
            f = self._rows(scene, quantity)
        if not len(f):
            return math.nan
        return float(f.rel_sd.iloc[0]) if len(f) == 1 else float(np.sqrt(np.mean(np.square(f.rel_sd))))

    def sd(self, scene, quantity, case=None, value=None):
        """Absolute sd of a case (its own, or |value| x the pooled relative sd when the case has no seeds)."""
        f = self._rows(scene, quantity, case)
        if case is not None and len(f):
            return float(f.sd.iloc[0])
        rel = self.rel_sd(scene, quantity)
        return abs(value) * rel if value is not None and math.isfinite(rel) else math.nan

    def band(self, scene, quantity, case=None, value=None):
        """The uncertainty added to a tolerance: SEED_SD_FACTOR x sd."""
        return SEED_SD_FACTOR * self.sd(scene, quantity, case, value)

    def text(self, scene, quantity, case=None):
        own = self._rows(scene, quantity, case) if case is not None else self._rows(scene, quantity).iloc[:0]
        if len(own):
            r = own.iloc[0]
            return f"seed sd {100 * r.rel_sd:.1f} % ({int(r.n)} seeds, {r['case']})"
        f = self._rows(scene, quantity)
        if not len(f):
            return "no seed scatter measured (snakemake uncertainty)"
        cases = ", ".join(f"{c} {100 * v:.1f} %" for c, v in zip(f["case"], f.rel_sd))
        return f"seed sd {100 * self.rel_sd(scene, quantity):.1f} % (pooled over {cases}; {int(f.n.max())} seeds each)"

    def band_note(self, scene, quantity, what, without="no band: decided on the values alone"):
        """A claim's `uncertainty` text: the seed scatter of `quantity` and `what` the verdict did with it, or
        `without` when nothing was measured."""
        text = self.text(scene, quantity)
        if not len(self) or text.startswith("no seed scatter"):
            return f"{quantity}: no seed scatter measured (snakemake uncertainty); {without}"
        return f"{quantity}: {text}; band = {SEED_SD_FACTOR:g} sd; {what}"

    def __len__(self):
        return len(self.frame)


def _numeric(row, prefix=""):
    out = {}
    for key, value in row.items():
        if key in RUN_COST:
            continue
        if isinstance(value, (bool, np.bool_)):
            out[prefix + key] = float(value)
        elif isinstance(value, (int, float, np.integer, np.floating)) and math.isfinite(float(value)):
            out[prefix + key] = float(value)
    return out


def quantities(scene, path, params=None):
    """{quantity: value} of one record, by the scene's own per-run analysis."""
    from analysis.records import read_record

    if scene == "uniaxial_compression":
        from analysis.uniaxial import analyse

        row = analyse(path)
        values = _numeric(row)
        if math.isfinite(values.get("macro_young_Pa", math.nan)):
            values["macro_over_micro_young"] = values["macro_young_Pa"] / row["micro_young_Pa"]
            values["macro_platen_over_micro_young"] = row["macro_young_platen_Pa"] / row["micro_young_Pa"]
        return values
    if scene == "brazilian":
        from analysis.brazilian import analyse

        return _numeric({k: v for k, v in analyse(path).items() if k not in ("series", "breaks")})
    if scene == "stretching":
        from analysis.stretching import summary

        return _numeric(summary(read_record(path)))
    if scene == "calving":
        from analysis.calving import receiver_metrics, scenario_summary

        record = read_record(path)
        p = params or {}
        out = _numeric(scenario_summary(record))
        for m in receiver_metrics(record, p.get("main_event_fraction", 0.25), p.get("onset_fraction", 0.1)):
            out.update(_numeric({k: v for k, v in m.items() if k not in ("medium", "receiver")},
                                f"{m['medium']}_{m['receiver']}_"))
        return out
    raise ValueError(f"unknown scene {scene!r}")


def scatter_rows(entries):
    """entries: [(scene, seed, case, {quantity: value}), ...] -> the table's rows."""
    grouped = {}
    for scene, seed, case, values in entries:
        for quantity, value in values.items():
            grouped.setdefault((scene, case, quantity), []).append((seed, value))
    rows = []
    for (scene, case, quantity), pairs in sorted(grouped.items()):
        pairs.sort()
        v = np.array([value for _, value in pairs])
        mean = float(v.mean())
        sd = float(v.std(ddof=1)) if len(v) > 1 else math.nan
        rows.append({"scene": scene, "case": case, "quantity": quantity,
                     "seeds": " ".join(str(s) for s, _ in pairs), "values": " ".join(f"{x:.6g}" for x in v),
                     "n": len(v), "mean": mean, "sd": sd,
                     "rel_sd": sd / abs(mean) if mean != 0 and math.isfinite(sd) else math.nan})
    return rows


def main(argv=None):
    import json

    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--runs", required=True, help="JSON: [[scene, case, seed, record path], ...]")
    parser.add_argument("--calving", default="{}", help="JSON: calving analysis settings")
    parser.add_argument("--table", required=True)
    add_provenance_argument(parser)
    args = parser.parse_args(argv)
    calving = json.loads(args.calving)
    check_records([path for _, _, _, path in json.loads(args.runs)], args.provenance)
    entries = []
    for scene, case, seed, path in json.loads(args.runs):
        values = quantities(scene, path, calving)
        entries.append((scene, int(seed), case, values))
        print(f"{scene} {case} seed {seed}: {len(values)} quantities from {path}")
    frame = pd.DataFrame(scatter_rows(entries), columns=COLUMNS)
    write_table(frame, args.table, os.path.splitext(args.table)[0] + ".md", float_format="%.6g",
                provenance=args.provenance)
    wide = frame[frame.n >= 2]
    print(f"{len(frame)} rows, {len(wide)} with two seeds or more")


if __name__ == "__main__":
    main()
