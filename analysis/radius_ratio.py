"""The radius-ratio question for compression: macro/micro E and macro nu against Rmax/Rmin on GenGeo cylinders.

    python -m analysis.radius_ratio --records R1.h5 ... --reference reference --tables results/tables \
        --figures results/figures \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

The study reports macro E / micro E of about 4.9 for every parameter set (Tables 2 and 4; radii 0.3-3.0 mm,
ratio 10). Our default cylinders have ratio 3. Each record here is one parameter set compressed on a
GenGeo cylinder of one radius ratio (rules/radius_ratio.smk); the table gives, per ratio, the particles,
bonds per particle, macro E / micro E and macro nu of every set, their mean, and the study's values
beside them, with a verdict per ratio. The column `macro_over_micro_young_two_walls` is the same ratio
with the stress read as (F_bottom + F_top) / A, the sum of both platens' forces over one area (how
ESyS-Particle's tutorial post-processes a wall test): twice the stress, one candidate for the study's factor.
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis.records import read_record  # noqa: E402
from analysis.tables import provenance, save_figure, table_parser, write_table  # noqa: E402
from analysis.uniaxial import analyse  # noqa: E402
from analysis.uniaxial_tables import study_tables  # noqa: E402

# a ratio agrees with the study when its mean macro/micro E is within this of the study's median
AGREEMENT = 0.15


def runs_table(paths, macro_ref):
    rows = []
    for path in paths:
        result = analyse(path)
        params = read_record(path).params
        set_id = result["set_id"]
        ref = macro_ref.loc[set_id] if set_id in macro_ref.index else None
        stable = result["status"] == "ok"
        ratio = result.get("macro_young_Pa", np.nan) / result["micro_young_Pa"] if stable else np.nan
        rows.append({
            "radius_ratio": params["radius_ratio"], "packing": params["packing"], "set_id": set_id,
            "particles": result["particles"], "bonds": result["bonds_initial"],
            "bonds_per_particle": result["bonds_initial"] / result["particles"],
            "micro_young_GPa": result["micro_young_Pa"] / 1e9, "micro_poisson": result["micro_poisson"],
            "tan_angle": result["tan_angle"], "status": result["status"],
            "macro_over_micro_young": ratio, "macro_over_micro_young_two_walls": 2.0 * ratio,
            "study_macro_over_micro_young": (ref.macro_young_GPa * 1e9 / result["micro_young_Pa"]
                                             if ref is not None else np.nan),
            "macro_poisson": result.get("macro_poisson", np.nan) if stable else np.nan,
            "study_macro_poisson": ref.macro_poisson if ref is not None else np.nan,
            "broke": result["broke"], "wall_seconds": result["wall_seconds"],
        })
    return pd.DataFrame(rows).sort_values(["radius_ratio", "set_id"]).reset_index(drop=True)


def summary_table(runs, study_median):
    rows = []
    for (ratio, packing), group in runs.groupby(["radius_ratio", "packing"]):
        mean = group.macro_over_micro_young.mean()
        doubled = group.macro_over_micro_young_two_walls.mean()
        if abs(mean / study_median - 1.0) <= AGREEMENT:
            verdict = "reproduced"
        elif abs(doubled / study_median - 1.0) <= AGREEMENT:
            verdict = "reproduced only with the stress read as the sum of both platens' forces over one area"
        else:
            verdict = "not reproduced"
        rows.append({
            "radius_ratio": ratio, "packing": packing, "sets": len(group), "particles": int(group.particles.iloc[0]),
            "bonds_per_particle": group.bonds_per_particle.iloc[0],
            "macro_over_micro_young_mean": mean,
            "macro_over_micro_young_spread": group.macro_over_micro_young.max() - group.macro_over_micro_young.min(),
            "macro_over_micro_young_two_walls_mean": doubled,
            "macro_poisson_mean": group.macro_poisson.mean(),
            "study_macro_over_micro_young_median": study_median,
            "study_radius_ratio": 10.0,
            "verdict": verdict,
            "note": f"verdict: mean within {AGREEMENT:.0%} of the study's median over its 39 sets (ratio 10)",
        })
    return pd.DataFrame(rows)


def plot(runs, study_median, path):
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for set_id, group in runs.groupby("set_id"):
        ax.plot(group.radius_ratio, group.macro_over_micro_young, "o-", label=set_id)
    ax.axhline(study_median, color="k", ls="--", label=f"study (ratio 10): {study_median:.2f}")
    ax.set_xlabel("Rmax / Rmin (GenGeo cylinder)")
    ax.set_ylabel("macro E / micro E")
    ax.legend(fontsize=8)
    save_figure(fig, path)


def main(argv=None):
    args = table_parser(__doc__).parse_args(argv)
    made_with = provenance(args)
    macro_ref, _, _ = study_tables(args.reference)
    study_median = float((macro_ref.macro_young_GPa * 1e3 / macro_ref.micro_young_MPa).median())
    runs = runs_table(args.records, macro_ref)
    summary = summary_table(runs, study_median)
    write_table(runs, os.path.join(args.tables, "uniaxial_radius_ratio_runs.csv"),
                os.path.join(args.tables, "uniaxial_radius_ratio_runs.md"), provenance=made_with)
    write_table(summary, os.path.join(args.tables, "uniaxial_radius_ratio.csv"),
                os.path.join(args.tables, "uniaxial_radius_ratio.md"), provenance=made_with)
    plot(runs, study_median, os.path.join(args.figures, "uniaxial_radius_ratio.png"))
    print(summary.to_string())


if __name__ == "__main__":
    main()
