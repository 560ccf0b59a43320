"""Water of the calving scene settled under gravity in its tank (study Appendix B), cached like a packing.

    yade -n -j1 -x yade_scripts/calving_settle.py --packing WATER_PACKING.h5 --params P.json --out SETTLED.h5

The water packing (GenGeo's 3-D block `woda` of Appendix B, shape box 35 m x 20 m x 2 m; or shape slab, one
planar layer of discs at z = lz/2, the cheap planar option) is placed in the tank of Appendix B (x from -40 to
-5 m, bottom at y = -20 m, front and back walls at z = 0 and lz), given the water material (density 1000 kg/m3, frictional contacts as the study's
FrictionPrms) and let fall under gravity until it is at rest: kinetic energy below `kinetic_tolerance`
x m g H (H the tank depth) after at least `min_time_s`. Local damping is used here only, to reach rest
quickly; the scene itself runs undamped. Written: centres, radii and the free-surface level (mean
top of the highest particle in each 1 m wide column).
"""
import json
import math
import os
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.cli import parse_args  # noqa: E402
from dem.log import Progress, log  # noqa: E402
from dem.esys_model import contact_young, wall_young  # noqa: E402
from dem.materials import wall_material  # noqa: E402
from dem.packing_input import load_packing  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.run_loop import install_signal_handlers, run_until  # noqa: E402
from dem.time_step import choose_time_step, describe_time_step  # noqa: E402


def free_surface(centres, radii, x0, x1, width=1.0):
    """Mean over columns `width` wide of the highest particle top (m)."""
    tops = []
    edges = np.arange(x0, x1 + 1e-9, width)
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (centres[:, 0] >= a) & (centres[:, 0] < b)
        if inside.any():
            tops.append(float(np.max(centres[inside, 1] + radii[inside])))
    return float(np.mean(tops)), float(np.min(tops)), float(np.max(tops))


def main():
    args, p = parse_args(extra=["packing"])
    install_signal_handlers()
    wall_start = time.time()
    centres, radii, packing = load_packing(args.packing)
    planar = packing.get("shape") == "slab"
    if packing.get("shape") not in ("slab", "box"):
        raise SystemExit(f"calving water needs a box (3-D) or slab (planar) packing, got {packing.get('shape')}")
    g = p["tank"]
    lx, ly, lz = packing["dims"]
    shift = np.array([g["left_wall_x"], g["tank_bottom_y"], 0.0])
    # the contacts of the calving scene's model (dem.esys_model), so that the water settles as it will be loaded
    model = p.get("engine_model", "yade")
    young = contact_young(p["young_Pa"], model)
    water = O.materials.append(FrictMat(young=young, poisson=p["ks_over_kn"], density=p["density"],
                                        frictionAngle=math.atan(p["friction"]), label="water"))
    walls = O.materials.append(wall_material(wall_young(p["wall_young_Pa"], young, model, p["wall_young_Pa"])[0]))
    ids = []
    for c, r in zip(centres, radii):
        b = utils.sphere(tuple(c + shift), float(r), material=water)
        if planar:
            b.state.blockedDOFs = "zXY"  # motion in the x-y plane only
        ids.append(O.bodies.append(b))
    O.bodies.append(utils.wall((g["left_wall_x"], 0, 0), axis=0, sense=1, material=walls))
    O.bodies.append(utils.wall((g["ledge_edge_x"], 0, 0), axis=0, sense=-1, material=walls))
    O.bodies.append(utils.wall((0, g["tank_bottom_y"], 0), axis=1, sense=1, material=walls))
    if not planar:  # the study's front and back walls (Appendix B: z = 0 and z = 2000 mm)
        O.bodies.append(utils.wall((0, 0, 0), axis=2, sense=1, material=walls))
        O.bodies.append(utils.wall((0, 0, lz), axis=2, sense=-1, material=walls))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=p["damping"], gravity=(0, -p["gravity"], 0), label="newton"),
    ]
    timestep = choose_time_step(p["density"], p["young_Pa"], radii.min(), radii.max(), p["dt_fraction"])
    O.dt = timestep["dt"]
    mass = sum(O.bodies[i].state.mass for i in ids)
    depth = ly
    scale = mass * p["gravity"] * depth
    record = Record(["time", "Ek_over_mgH", "surface_y"])

    def sample():
        ek = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ids)
        pos = np.array([O.bodies[i].state.pos for i in ids])
        row = {"time": O.time, "Ek_over_mgH": ek / scale,
               "surface_y": free_surface(pos, radii, g["left_wall_x"], g["ledge_edge_x"])[0]}
        record.add(**row)
        return row

    stops = [
        lambda s: "unstable: NaN" if not math.isfinite(s["Ek_over_mgH"]) else None,
        lambda s: (f"at rest: Ek/(m g H) = {s['Ek_over_mgH']:.2e} < {p['kinetic_tolerance']}"
                   if s["time"] >= p["min_time_s"] and s["Ek_over_mgH"] < p["kinetic_tolerance"] else None),
        lambda s: f"time cap {p['max_time_s']} s" if s["time"] >= p["max_time_s"] else None,
    ]
    every = max(1, int(round(p["check_interval_s"] / O.dt)))
    log(f"calving water settling: {len(ids)} particles ({'planar' if planar else '3-D'}), " + describe_time_step(timestep))
    # the at-rest criterion usually ends it before the time cap: the time left is an upper bound
    progress = Progress(shown=["Ek_over_mgH", "surface_y"],
                        ends=[lambda s: (s["time"], p["max_time_s"], f"time cap {p['max_time_s']} s")])
    reason, steps = run_until(every, sample, stops, 10 ** 9, progress=progress)
    settled = np.array([O.bodies[i].state.pos for i in ids])
    surface, lowest, highest = free_surface(settled, radii, g["left_wall_x"], g["ledge_edge_x"])
    status = "ok" if reason.startswith("at rest") else ("unstable" if reason.startswith("unstable") else "not settled")
    tmp = args.out + ".tmp"
    with h5py.File(tmp, "w") as f:
        f.create_dataset("centres", data=settled)
        f.create_dataset("radii", data=radii)
        series = f.create_group("series")
        for c in record.columns:
            series.create_dataset(c, data=record.column(c))
        attrs = provenance(p, timestep, {
            "scene": "calving_settle", "status": status, "stop_reason": reason, "steps": steps,
            "settle_time_s": O.time, "wall_seconds": time.time() - wall_start, "particles": len(ids),
            "packing_file": os.path.abspath(args.packing), "packing": packing, "shape": packing["shape"],
            "dims": [g["ledge_edge_x"] - g["left_wall_x"], ly, lz],
            "surface_y": surface, "surface_y_min": lowest, "surface_y_max": highest,
            "rmin": float(radii.min()), "rmax": float(radii.max()),
            "mass_kg": mass, "kinetic_over_mgH_final": record.last("Ek_over_mgH"),
        })
        for k, v in attrs.items():
            f.attrs[k] = v if isinstance(v, (int, float, str, np.number)) else json.dumps(v)
    os.replace(tmp, args.out)
    log(f"done: {reason}; surface at y = {surface:.3f} m (columns {lowest:.3f} to {highest:.3f}); {args.out}")
    if status != "ok":
        raise SystemExit(f"water did not settle: {reason}")


main()
