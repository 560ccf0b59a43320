"""Every scene's verdicts in one table: where the reproduction stands.

    python -m analysis.claims.summary --claims results/tables/{uniaxial,brazilian,stretching,calving}_claims.csv \
        --table results/tables/claims_summary.csv --provenance '{"engine_model": "esys", "tier": "laptop"}'

One row per claim of every scene (scene, id, the claim, the study's value, ours with its band, the verdict, and one
verdict column per further tier the scenes' tables carry); the Markdown twin is headed by the verdict counts per
scene and in total.
"""
import argparse
import os

import numpy as np
import pandas as pd

from analysis.claims.record import VERDICT_KINDS, read, verdict_kind
from analysis.tables import add_provenance_argument, check_tables, write_table

SUMMARY_COLUMNS = ["scene", "id", "claim", "study", "ours", "verdict"]


def ours_text(row):
    """'<what decided> <value> +- <band>' from a claims row (the verdict's own number), else its `ours` text."""
    value, band = _number(row.get("value")), _number(row.get("band"))
    if not row.get("decided_by") or not np.isfinite(value):
        return row["ours"]
    return f"{row['decided_by']} {value:.3g}" + (f" +- {band:.2g}" if np.isfinite(band) and band > 0 else "")


def _number(text):
    """A number of a claims table read as text ('' and 'nan': NaN)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return np.nan


def summary(tables):
    """The summary of claims tables (read as text, record.read): SUMMARY_COLUMNS plus their verdict_<tier> columns."""
    rows, tier_columns = [], []
    for t in tables:
        tier_columns += [c for c in t.columns if c.startswith("verdict_") and c not in tier_columns]
    for t in tables:
        for _, r in t.iterrows():
            rows.append({"scene": r["scene"], "id": r["id"], "claim": r["claim"],
                         "study": r["study_value"] or r["study"], "ours": ours_text(r), "verdict": r["verdict"],
                         **{c: r.get(c, "") for c in tier_columns}})
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS + tier_columns)


def counts(table, column="verdict"):
    """Verdict counts per scene (rows) and kind (columns), with a total row."""
    kinds = table[column].map(lambda v: verdict_kind(v) if v else "none")
    grid = pd.crosstab(table.scene, kinds).reindex(columns=[k for k in VERDICT_KINDS if k in set(kinds)], fill_value=0)
    grid = grid.reindex(list(dict.fromkeys(table.scene)))
    grid.loc["all scenes"] = grid.sum()
    grid["claims"] = grid.sum(axis=1)
    return grid.reset_index().rename(columns={"index": "scene"})


def markdown(table):
    lines = ["# Where the reproduction stands: every claim's verdict", "",
             f"{len(table)} claims of the study, judged on our runs (each scene's claims table holds the test, the "
             "uncertainty and the range judged; claims_power.md says what would decide the undecided ones).", "",
             counts(table).to_markdown(index=False), ""]
    for column in (c for c in table.columns if c.startswith("verdict_")):
        lines += [f"Tier {column[len('verdict_'):]}:", "", counts(table, column).to_markdown(index=False), ""]
    lines += [table.to_markdown(index=False), ""]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--claims", nargs="+", required=True, help="the scenes' claims tables, in the study's order")
    parser.add_argument("--table", required=True)
    add_provenance_argument(parser)
    a = parser.parse_args(argv)
    check_tables(a.claims, a.provenance)
    table = summary([read(p) for p in a.claims])
    write_table(table, a.table, os.path.splitext(a.table)[0] + ".md", markdown=markdown(table), provenance=a.provenance)
    print(counts(table).to_string(index=False))


if __name__ == "__main__":
    main()
