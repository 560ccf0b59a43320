"""The packings table: every packing of the config, with the study's particle count where it gives one.

    python -m analysis.packings_table --packings results/packings/A.h5 results/packings/B.h5 \
        --names '[["stretching_plate", "stretching"], ["uniaxial_cylinder", "uniaxial_compression"]]' \
        --csv results/tables/packings.csv --md results/tables/packings.md \
        --provenance '{"engine_model": "none", "tier": "laptop"}'

One row per packing file: config name, packer, shape, dims, particles, bonds (GenGeo's generateBonds;
empty for grown packings, which the YADE scenes bond themselves), bonds per particle, solid fraction
(area fraction for a slab), radius quantiles, packing wall time, and the study's count for the scene.
"""
import argparse
import json

import h5py
import numpy as np
import pandas as pd

from analysis.tables import add_provenance_argument, write_table

QUANTILES = {"r_min_m": 0.0, "r_q10_m": 0.1, "r_q50_m": 0.5, "r_q90_m": 0.9, "r_max_m": 1.0}

# The study's particle counts per scene (its text), and what to read them against.
STUDY_COUNTS = {
    "stretching": ("3,576", "the study's plate and radii (10 x 10 x 1 mm, 0.1-0.3 mm, Section 4.4)"),
    "uniaxial_compression": ("about 1e5", "at the study's size (cylinder 0.2 m x 0.1 m, radii 0.3-3 mm), "
                                          "not this one"),
    "brazilian": ("from about 5e4 up to almost 2e6", "the study's discs over its Rmin range (Section 4.3), "
                                                      "at other radii than these"),
    "calving": ("", "no count given; Appendix B fills 3-D blocks 2 m deep, as here, at other radii "
                    "(config/paper.yaml has the study's; docs/calving.md)"),
}
COLUMNS = ["name", "packer", "shape", "dims_m", "particles", "bonds", "bonds_per_particle", "solid_fraction",
           *QUANTILES, "packing_seconds", "study_particles", "notes"]


def row_of(path, name, scene):
    with h5py.File(path, "r") as f:
        radii = f["radii"][()]
        bonds = len(f["bonds"]) if "bonds" in f else None
        a = dict(f.attrs)
    study, note = STUDY_COUNTS.get(scene, ("", ""))
    if scene == "calving" and a["shape"] == "slab":  # config/examples/calving_planar.yaml
        note = "no count given; Appendix B fills 3-D blocks 2 m deep, here one planar layer (solid fraction: an area fraction)"
    row = {"name": name, "packer": a.get("packer", "grown"), "shape": a["shape"],
           "dims_m": " x ".join(f"{d:g}" for d in json.loads(a["dims"])), "particles": len(radii),
           "bonds": bonds, "bonds_per_particle": bonds / len(radii) if bonds is not None else np.nan,
           "solid_fraction": float(a["solid_fraction"]), "packing_seconds": float(a["wall_seconds"]),
           "study_particles": study, "notes": note}
    row.update({column: float(np.quantile(radii, q)) for column, q in QUANTILES.items()})
    return row


def packings_table(paths, names):
    """`names`: [config name, scene] per path."""
    rows = [row_of(path, name, scene) for path, (name, scene) in zip(paths, names)]
    frame = pd.DataFrame(rows, columns=COLUMNS)
    frame["bonds"] = frame["bonds"].astype("Int64")  # no bonds in a grown packing: empty, not NaN
    return frame


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--packings", nargs="+", required=True, help="packing HDF5 files")
    p.add_argument("--names", required=True, help="JSON list of [config name, scene], one per packing")
    p.add_argument("--csv", required=True)
    p.add_argument("--md", required=True)
    add_provenance_argument(p)  # engine_model none: packings, no DEM model
    a = p.parse_args()
    names = json.loads(a.names)
    if len(names) != len(a.packings):
        p.error(f"{len(a.packings)} packings but {len(names)} names")
    frame = packings_table(a.packings, names)
    write_table(frame, a.csv, a.md, provenance=a.provenance)
    print(frame.to_string(index=False))


if __name__ == "__main__":
    main()
