"""Every claim's verdict through the project's stages: on our grown packings, on the study's GenGeo packings with
YADE's own conventions (engine_model yade), and now (the config's engine_model, the study's engine's model: esys).

    python -m analysis.claims_change --stage "grown packer=results/tables/grown_packer" \
        --stage "YADE model=results/tables/yade_model" --after results/tables --after-label "ESyS model" \
        --tables results/tables --provenance '{"engine_model": "esys", "tier": "laptop"}'

Each `--stage` folder holds the claims tables of a finished study as they were committed then (grown_packer/: the
last run on the grown packings; yade_model/: the last run with engine_model yade; esys_model/: the
last run on the study's model with the R^2- and count-based tests, before the seed scatter; planar_calving/: the last with the
planar calving scene; docs/history.md tells each stage); `--after` the current ones. Rows
are matched by scene and claim text; a claim present on one side only is listed with an empty other side. `changed`
compares the last stage with now (which way, see ORDER); `why` names, for a claim that moved, its cause: WHY[stage]
for a change of the model between the last stage and now, else the claim's own test and the uncertainty that
decided it (the `test` and `uncertainty` columns of today's table); the numbers that decided are the `ours_*` columns.
"""
import argparse
import os

import pandas as pd

from analysis.tables import add_provenance_argument, check_tables, write_table

SCENES = ("uniaxial", "brazilian", "stretching", "calving")
ORDER = {"not reproduced": 0, "not testable here": 0, "partly reproduced": 1, "reproduced": 2}
# What the model change (engine_model yade -> esys, yade_scripts/dem/esys_model.py) changed in each scene: the cause
# of a change when the last stage is the YADE model's
MODEL_WHY = {
    "uniaxial": "ESyS's breaking rule with the moments (Fn/Fn0 + Mb/Mb0 + |Fs|/Fs0 + Mt/Mt0 > 1: the peak stress of "
                "d2260_t07 0.54 x the force-only rule's), its bending moment 0.5 kb theta (the bending share of the "
                "bond energy falls to ESyS's), its contacts (pi E (R1+R2)/4) and platen contact (pi R E)",
    "brazilian": "ESyS's plate contact k = pi R normalK (17 x YADE's stiffness from materials: d_c falls to ESyS's), its "
                 "breaking rule with the moments and bending 0.5 kb theta (Pmax 0.33 x at g200), its contacts; Epot and "
                 "Gamma from ESyS's energies, whose e_pot_bend is half the stored bending energy (Gamma holds the other "
                 "half, a few % of W before the first break)",
    "stretching": "the clamps glued to their walls by ESyS's springs k = pi R normalK and damped like every particle "
                  "(YADE's were kinematic layers): the weak models' early dynamic peaks",
    "calving": "the ice bonds with ESyS's beam, bending moment and breaking rule with the moments (weaker: the "
               "overhang breaks off at release, its break-off delay ~0), the contacts and walls at ESyS's stiffness, "
               "the water settled with those contacts",
}


# What the 3-D calving scene changed (the other scenes' tables are the same runs)
CALVING_3D_WHY = {
    "calving": "3-D GenGeo blocks 2 m deep (Appendix B) instead of one planar layer (coarser than the study's), the ice "
               "cohesion from the three design goals (tables/calving_cohesion.csv), receivers averaging the particles "
               "within a stated radius (the deep ones 2 m above the tank bottom), ice onsets a fraction of each "
               "receiver's peak after the first bond break",
}
WHY = {"YADE model": MODEL_WHY, "planar calving": CALVING_3D_WHY}
CAUSE = ("test", "uncertainty")  # today's columns that name the cause of a change when the model did not change


def scene_claims(folder, scene, extra=()):
    path = os.path.join(folder, f"{scene}_claims.csv")
    columns = ["claim", "ours", "verdict"]
    if not os.path.exists(path):
        return pd.DataFrame(columns=columns + list(extra))
    frame = pd.read_csv(path, keep_default_na=False)
    for column in extra:
        if column not in frame:
            frame[column] = ""
    return frame[columns + list(extra)]


def direction(before, after):
    if before == after:
        return ""
    if not before or not after:
        return "only " + ("after" if after else "before")
    b, a = ORDER.get(before.split(" (")[0]), ORDER.get(after.split(" (")[0])
    if after.startswith("undecided") and not before.startswith("undecided"):
        return "now undecided"  # the test could not tell the claim from its alternative
    if b is None or a is None or a == b:
        return "changed"
    return "closer to the study" if a > b else "further from the study"


def column(label):
    return label.lower().replace(" ", "_")


def compare(stages, after_dir, after_label="now"):
    """stages: [(label, folder), ...] oldest first; one row per scene and claim."""
    labels = [label for label, _ in stages] + [after_label]
    folders = [folder for _, folder in stages] + [after_dir]
    rows = []
    for scene in SCENES:
        merged = None
        for label, folder in zip(labels, folders):
            extra = CAUSE if folder == after_dir else ()
            frame = scene_claims(folder, scene, extra).rename(columns={"ours": f"ours_{column(label)}",
                                                                       "verdict": f"verdict_{column(label)}"})
            merged = frame if merged is None else merged.merge(frame, on="claim", how="outer", sort=False)
        merged = merged.fillna("")
        last, now = column(labels[-2]), column(labels[-1])
        model_why = WHY.get(labels[-2], {})
        for _, r in merged.iterrows():
            row = {"scene": scene, "claim": r["claim"]}
            row.update({f"verdict_{column(label)}": r[f"verdict_{column(label)}"] for label in labels})
            row["changed"] = direction(r[f"verdict_{last}"], r[f"verdict_{now}"])
            cause = model_why.get(scene) or "; ".join(f"{c}: {r[c]}" for c in CAUSE if r.get(c))
            row["why"] = cause if row["changed"] else ""
            row.update({f"ours_{column(label)}": r[f"ours_{column(label)}"] for label in labels[-2:]})
            rows.append(row)
    return pd.DataFrame(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--stage", action="append", default=[], help="LABEL=FOLDER of an earlier study's claims "
                        "tables, oldest first")
    parser.add_argument("--before", help="one earlier folder (label 'before'), for --stage")
    parser.add_argument("--after", required=True)
    parser.add_argument("--after-label", default="now")
    parser.add_argument("--tables", required=True)
    add_provenance_argument(parser)
    args = parser.parse_args(argv)
    # today's claims tables must be today's model's; the kept stages' are of the models their folders name
    check_tables([os.path.join(args.after, f"{scene}_claims.csv") for scene in SCENES
                  if os.path.exists(os.path.join(args.after, f"{scene}_claims.csv"))], args.provenance)
    stages = [tuple(s.split("=", 1)) for s in args.stage] + ([("before", args.before)] if args.before else [])
    frame = compare(stages, args.after, args.after_label)
    write_table(frame, os.path.join(args.tables, "claims_before_after.csv"),
                os.path.join(args.tables, "claims_before_after.md"), provenance=args.provenance)
    counts = frame["changed"].value_counts().to_dict()
    print(f"{len(frame)} claims; changed ({stages[-1][0]} -> {args.after_label}): {counts}")


if __name__ == "__main__":
    main()
