"""Every claim's verdict before (grown packer, YADE's force criterion) and after (the study's GenGeo packings).

    python -m analysis.claims_change --before results/tables/grown_packer --after results/tables \
        --tables results/tables

`--before` holds the claims tables of the last study run on our own grown packings (kept as they were
committed, results/tables/grown_packer/); `--after` the current ones. Rows are matched by scene and
claim text; a claim present on one side only is listed with an empty other side. A verdict that
changed is a finding: `changed` says which way.
"""
import argparse
import os

import pandas as pd

from analysis.tables import write_table

SCENES = ("uniaxial", "brazilian", "stretching", "calving")
ORDER = {"not reproduced": 0, "not testable here": 0, "partly reproduced": 1, "reproduced": 2}


def scene_claims(folder, scene):
    path = os.path.join(folder, f"{scene}_claims.csv")
    if not os.path.exists(path):
        return pd.DataFrame(columns=["claim", "ours", "verdict"])
    return pd.read_csv(path, keep_default_na=False)[["claim", "ours", "verdict"]]


def direction(before, after):
    if before == after:
        return ""
    if not before or not after:
        return "only " + ("after" if after else "before")
    b, a = ORDER.get(before), ORDER.get(after)
    if b is None or a is None or a == b:
        return "changed"
    return "closer to the study" if a > b else "further from the study"


def compare(before_dir, after_dir):
    rows = []
    for scene in SCENES:
        before, after = scene_claims(before_dir, scene), scene_claims(after_dir, scene)
        merged = before.merge(after, on="claim", how="outer", suffixes=("_grown", "_gengeo"), sort=False).fillna("")
        for _, r in merged.iterrows():
            rows.append({"scene": scene, "claim": r["claim"],
                         "verdict_grown": r["verdict_grown"], "verdict_gengeo": r["verdict_gengeo"],
                         "changed": direction(r["verdict_grown"], r["verdict_gengeo"]),
                         "ours_grown": r["ours_grown"], "ours_gengeo": r["ours_gengeo"]})
    return pd.DataFrame(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--before", required=True)
    parser.add_argument("--after", required=True)
    parser.add_argument("--tables", required=True)
    args = parser.parse_args(argv)
    frame = compare(args.before, args.after)
    write_table(frame, os.path.join(args.tables, "claims_before_after.csv"),
                os.path.join(args.tables, "claims_before_after.md"))
    counts = frame["changed"].value_counts().to_dict()
    print(f"{len(frame)} claims; changed: {counts}")


if __name__ == "__main__":
    main()
