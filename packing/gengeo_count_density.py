"""GenGeo's particle count per volume against its settings (the study's ~100,000 particles).

    /usr/bin/python3 packing/gengeo_count_density.py --dims 0.025 0.1 --radius-range 7.5e-4 7.5e-3 --seed 1 \
        --insert-fails 10 30 100 300 1000 --old-seeding 0 1 --study-dims 0.05 0.2 --study-radius-range 3e-4 3e-3 \
        --csv results/tables/gengeo_count_density.csv --md results/tables/gengeo_count_density.md \
        --provenance '{"engine_model": "none", "tier": "laptop"}'

The study states about 100,000 particles for its cylinder (diameter 10 cm, height 20 cm, radii 0.3-3 mm); GenGeo at
Appendix B's settings (insertFails 1000, maxIter 1000, tolerance 1e-6) gives several times that at that size. This
script packs one sub-volume (a cylinder of --dims, radii --radius-range) with the packer of packing/gengeo_packing.py
(same volume, neighbour table, srand(seed + 1), the model unit mm) at every insert_fails and every seeding of the
boundary (GenGeo's setOldSeeding: 0 the new seeding, the workflow's pinned choice; 1 the old one), counts the
particles and scales the count to the study's cylinder by volume and by the cube of the radius scale:

    N_study = N x (V_study / V) x (rmax / rmax_study)^3

i.e. at equal count density in units of Rmax^3. The sub-volume's own surface layer (less dense near the wall) is not
scaled away: a sub-volume of radius / Rmax 3.3 has more surface per volume than the study's 16.7, so N_study is a
lower estimate of what GenGeo would give there (rows of other --dims show by how much). Only counts: no bonds, no
files besides the table (the workflow's packing rule makes the packing a run needs). --study-insert-fails packs the
study's own cylinder too (rows `packed` = study cylinder, counts as they are, scale 1): GenGeo stops after
insert_fails consecutive failures, and a larger volume has more tries in which such a run can occur, so the count
density at a fixed insert_fails is not the same at every volume (it falls with the volume).
"""
import argparse
import ctypes
import json
import math
import os
import sys
import time

import numpy as np
from gengeo import InsertGenerator3D

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gengeo_packing import volume_and_table  # noqa: E402


def parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--dims", type=float, nargs=2, required=True, help="cylinder radius, height (m)")
    p.add_argument("--radius-range", type=float, nargs=2, required=True, help="m")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--insert-fails", type=int, nargs="+", required=True)
    p.add_argument("--old-seeding", type=int, nargs="+", default=[0], choices=[0, 1])
    p.add_argument("--max-iter", type=int, default=1000)
    p.add_argument("--tolerance", type=float, default=1e-6, help="length units")
    p.add_argument("--length-unit", type=float, default=1e-3, help="m per GenGeo model unit")
    p.add_argument("--study-dims", type=float, nargs=2, default=[0.05, 0.2], help="the study's cylinder (m)")
    p.add_argument("--study-radius-range", type=float, nargs=2, default=[3e-4, 3e-3], help="m")
    p.add_argument("--study-count", type=float, default=1e5, help="the study's stated count")
    p.add_argument("--study-insert-fails", type=int, nargs="*", default=[],
                   help="also pack the study's own cylinder at these insert_fails (new seeding): counts unscaled")
    p.add_argument("--csv", required=True)
    p.add_argument("--md", required=True)
    p.add_argument("--provenance", required=True, type=json.loads, metavar="JSON",
                   help="what made the table, {engine_model, tier}: its first columns (analysis/tables.py)")
    return p.parse_args(argv)


def pack(dims, rmin, rmax, insert_fails, max_iter, tolerance, seed, old_seeding):
    """(radii in model units, seconds) of one GenGeo cylinder, as packing/gengeo_packing.py packs it."""
    t0 = time.time()
    ctypes.CDLL("libc.so.6").srand(seed + 1)
    volume, table = volume_and_table("cylinder", dims, rmax)
    generator = InsertGenerator3D(rmin, rmax, insert_fails, max_iter, tolerance, False)
    generator.setOldSeeding(bool(old_seeding))
    generator.generatePacking(volume=volume, ntable=table, groupID=0, tag=0)
    radii = np.array([p.Radius() for p in table.getSphereListFromGroup(0)])
    return radii, time.time() - t0


def main(argv=None):
    a = parse(argv)
    unit = a.length_unit
    study_volume = math.pi * a.study_dims[0] ** 2 * a.study_dims[1]
    sub = (a.dims, a.radius_range, study_volume / (math.pi * a.dims[0] ** 2 * a.dims[1])
           * (a.radius_range[1] / a.study_radius_range[1]) ** 3)
    study = (a.study_dims, a.study_radius_range, 1.0)
    runs = [("sub-volume", old, fails) for old in a.old_seeding for fails in a.insert_fails]
    runs += [("study cylinder", 0, fails) for fails in a.study_insert_fails]
    rows = []
    for packed, old, fails in runs:
        dims_m, radii_m, scale = study if packed == "study cylinder" else sub
        volume = math.pi * dims_m[0] ** 2 * dims_m[1]
        radii, seconds = pack([d / unit for d in dims_m], radii_m[0] / unit, radii_m[1] / unit, fails, a.max_iter,
                              a.tolerance, a.seed, old)
        solid = float(np.sum(4.0 / 3.0 * math.pi * (radii * unit) ** 3) / volume)
        n_study = len(radii) * scale
        rows.append({"packed": packed, "insert_fails": fails, "old_seeding": old, "max_iter": a.max_iter,
                     "tolerance_mm": a.tolerance, "seed": a.seed, "radius_over_rmax": dims_m[0] / radii_m[1],
                     "particles": len(radii), "solid_fraction": solid, "mean_radius_mm": float(radii.mean()),
                     "particles_per_rmax3": len(radii) / (volume / radii_m[1] ** 3),
                     "scaled_to_study": round(n_study), "over_study_count": n_study / a.study_count,
                     "seconds": seconds})
        print(rows[-1], flush=True)
    write(rows, a)


def write(rows, a):
    rows = [{**a.provenance, **r} for r in rows]  # the stamp first, as analysis/tables.py write_table puts it
    cols = list(rows[0])
    os.makedirs(os.path.dirname(os.path.abspath(a.csv)), exist_ok=True)
    fmt = {float: lambda v: f"{v:.4g}"}
    with open(a.csv + ".tmp", "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(fmt.get(type(r[c]), str)(r[c]) for c in cols) + "\n")
    os.replace(a.csv + ".tmp", a.csv)
    with open(a.md + ".tmp", "w") as f:
        f.write(f"GenGeo counts of a cylinder {a.dims[0]:g} x {a.dims[1]:g} m at radii {a.radius_range[0]:g}-"
                f"{a.radius_range[1]:g} m (seed {a.seed}), scaled to the study's cylinder {a.study_dims[0]:g} x "
                f"{a.study_dims[1]:g} m at radii {a.study_radius_range[0]:g}-{a.study_radius_range[1]:g} m "
                f"(x {(math.pi * a.study_dims[0] ** 2 * a.study_dims[1]) / (math.pi * a.dims[0] ** 2 * a.dims[1]):g}"
                f" in volume, x {(a.radius_range[1] / a.study_radius_range[1]) ** 3:g} in count per volume); the study "
                f"states about {a.study_count:,.0f}.\n\n")
        f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt.get(type(r[c]), str)(r[c]) for c in cols) + " |\n")
    os.replace(a.md + ".tmp", a.md)


if __name__ == "__main__":
    main()
