"""Glacier calving: a bonded ice block on a ledge whose overhang breaks off and falls into water
(study Section 5.2-5.3, Table 13, Appendix B).

    yade -n -j1 -x yade_scripts/calving.py --ice ICE_PACKING.h5 --water SETTLED_WATER.h5 \
         --params RUN.json --out R.h5

Geometry (Appendix B, in metres, the study's frame): the water tank spans x = -40 ... -5 m with its
bottom at y = -20 m (left plane wall at x = -40, triangle-facet walls for the tank bottom and for the
cliff face x = -5 m); the glacier rests on a facet ledge y = y_ledge from x = -5 to the right plane
wall at x = 30 m. The ice is 10 m high; it reaches `overhang_m` (9, 10 or 11 m) beyond the cliff edge,
which is the part that falls (volume overhang x 10 m x 2 m). The ledge is `height_m` above the settled
water surface (the study's GenGeo script is the 10 m case: ledge at y = 10, water top at y = 0).

3-D blocks (default, Appendix B): GenGeo's 3-D packings (shape box) of the ice and the water, 2 m deep between the
front and back plane walls z = 0 and z = 2 m. Planar option (packings of shape slab): one layer of spheres in the
mid-plane z = 1 m, z translation and x, y rotations blocked, front and back walls left out (nothing touches them).

Sequence: water settled beforehand (calving_settle.py, cached); ice bonded with the beam law of the run's
`engine_model` (esys: ESyS's beam, moments and breaking rule; yade: Eq. 17-19 and YADE's force criterion;
dem.bonding.bonded_network), contacts and walls at that model's stiffness; preload: under gravity, with the overhang resting on a
temporary continuation of the ledge and local damping `preload.damping`, until everything is at rest;
release (time origin of the record): the support is removed and damping set to `damping` (0: the
study's viscous damping 0.002 1/s is negligible), so the overhang breaks off under its own weight
from a main body already in equilibrium.
Receivers (6 in the water, 4 in the main ice body: the particles within `receivers.radius_m` of each point,
see calving_receivers.py) are sampled every `sample_steps`; with them the intact-bond count, the falling block's centroid, and contact with water.
Stops `after_impact_s` after the block first touches the water, or if it has not broken off after
`detach_timeout_s`, or at `max_time_s`, or when the watchdog sees a numerical blow-up.
"""
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.bonding import bonded_network, is_bond  # noqa: E402
from dem.esys_model import contact_young, wall_k_per_radius, wall_young  # noqa: E402
from dem.cli import parse_args  # noqa: E402
from dem.engines import cohesive_engines  # noqa: E402
from dem.log import Progress, log  # noqa: E402
from dem.materials import cohesive_material, wall_material  # noqa: E402
from dem.packing_input import load_packing, packer_bond_pairs  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.run_loop import advance, install_signal_handlers, run_until  # noqa: E402
from dem.time_step import apply_network_bound, choose_time_step, describe_time_step  # noqa: E402
from calving_scene import cluster_roots, receiver_target, speed_cap, stop_reason  # noqa: E402
from calving_receivers import Receivers, nearest, within  # noqa: E402

args, p = parse_args(extra=["ice", "water"])
install_signal_handlers()
wall_start = time.time()
geo = p["geometry"]
ice_p, water_p = p["ice"], p["water"]
edge_x, right_x, left_x, bottom_y = geo["ledge_edge_x"], geo["right_wall_x"], geo["left_wall_x"], geo["tank_bottom_y"]
gravity = p["gravity"]

# --- particles ---------------------------------------------------------------------------------------
ice_c, ice_r, ice_pack = load_packing(args.ice)
water_c, water_r, water_attrs = load_packing(args.water)
if ice_pack.get("shape") not in ("box", "slab") or water_attrs.get("shape") != ice_pack.get("shape"):
    raise SystemExit(f"ice and water must both be 3-D blocks (shape box) or both planar (slab), got ice "
                     f"{ice_pack.get('shape')} and water {water_attrs.get('shape')}")
planar = ice_pack["shape"] == "slab"
lx, ly, lz = ice_pack["dims"]
if lx < right_x - edge_x + p["overhang_m"]:
    raise SystemExit(f"ice packing {lx} m long is shorter than main body {right_x - edge_x} m + overhang {p['overhang_m']} m")
surface_y = water_attrs["surface_y"]
ledge_y = surface_y + p["height_m"]
tip_x = edge_x - p["overhang_m"]
ice_c = ice_c + np.array([right_x - lx, ledge_y, 0.0])  # right face on the right wall, bottom on the ledge
keep = ice_c[:, 0] >= tip_x
ice_rows = np.flatnonzero(keep)  # packing rows of the ice kept in this scenario
ice_c, ice_r = ice_c[keep], ice_r[keep]

E_ice, nu = ice_p["young_Pa"], ice_p["poisson"]
# engine_model esys: contacts and wall contacts as ESyS's (dem.esys_model; walls' normalK = wall_young_Pa)
model = p["engine_model"]
ice_mat = O.materials.append(cohesive_material(contact_young(E_ice, model), nu, ice_p["density"], ice_p["friction"],
                                               label="ice"))
water_mat = O.materials.append(FrictMat(young=contact_young(water_p["young_Pa"], model), poisson=water_p["ks_over_kn"],
                                        density=water_p["density"], frictionAngle=math.atan(water_p["friction"]),
                                        label="water"))
wall_young_, walls_exact = wall_young(p["wall_young_Pa"], contact_young(min(E_ice, water_p["young_Pa"]), model), model,
                                      fallback=p["wall_young_Pa"])
wall_mat = O.materials.append(wall_material(wall_young_))


def add_sphere(c, r, mat):
    b = utils.sphere(tuple(c), float(r), material=mat)
    if planar:
        b.state.blockedDOFs = "zXY"
    return O.bodies.append(b)


ice_ids = [add_sphere(c, r, ice_mat) for c, r in zip(ice_c, ice_r)]
ice_body_of_row = [None] * len(keep)
for row, body in zip(ice_rows, ice_ids):
    ice_body_of_row[row] = body
water_ids = [add_sphere(c, r, water_mat) for c, r in zip(water_c, water_r)]
water_set = set(water_ids)
overhang_ids = [i for i, c in zip(ice_ids, ice_c) if c[0] < edge_x]
main_ids = [i for i, c in zip(ice_ids, ice_c) if c[0] >= edge_x]
# The crack is rough, a particle or two either side of the cliff edge: the design goals are read outside a fracture
# zone of main_body_margin_m either side of it (broken off: the overhang beyond it; kept: the main body behind it).
margin = p["main_body_margin_m"]

# --- walls: planes at x = -40, x = 30 (and z = 0, z = lz in 3-D), facets for ledge, cliff face and tank bottom
# (Appendix B's mesh files)
z0, z1 = 0.0, lz
O.bodies.append(utils.wall((left_x, 0, 0), axis=0, sense=1, material=wall_mat))
O.bodies.append(utils.wall((right_x, 0, 0), axis=0, sense=-1, material=wall_mat))
if not planar:
    O.bodies.append(utils.wall((0, 0, z0), axis=2, sense=1, material=wall_mat))
    O.bodies.append(utils.wall((0, 0, z1), axis=2, sense=-1, material=wall_mat))


def quad(a, b, c, d):
    """Two triangles a-b-c, a-c-d (as the study's mesh files), one-sided walls, frictionless."""
    return [utils.facet((a, b, c), material=wall_mat), utils.facet((a, c, d), material=wall_mat)]


facets = (quad((edge_x, ledge_y, z0), (right_x, ledge_y, z0), (right_x, ledge_y, z1), (edge_x, ledge_y, z1))
          + quad((edge_x, bottom_y, z0), (edge_x, bottom_y, z1), (left_x, bottom_y, z1), (left_x, bottom_y, z0))
          + quad((edge_x, ledge_y, z0), (edge_x, ledge_y, z1), (edge_x, bottom_y, z1), (edge_x, bottom_y, z0)))
O.bodies.append(facets)
# Temporary support under the overhang (the ledge continued), removed at release.
support = O.bodies.append(quad((tip_x - 1.0, ledge_y, z0), (edge_x, ledge_y, z0), (edge_x, ledge_y, z1),
                               (tip_x - 1.0, ledge_y, z1)))

# --- engines, bonds, time step -----------------------------------------------------------------------
O.engines = cohesive_engines(p["bond_detection_factor"], p["damping"],
                                 extra_bound=[Bo1_Wall_Aabb(), Bo1_Facet_Aabb()],
                                 extra_geom=[Ig2_Wall_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()])
for e in O.engines:
    if isinstance(e, NewtonIntegrator):
        e.gravity = (0, -gravity, 0)
ts_ice = choose_time_step(ice_p["density"], E_ice, ice_r.min(), ice_r.max(), p["dt_fraction"],
                              p["allow_dt_above_bound"])
ts_water = choose_time_step(water_p["density"], water_p["young_Pa"], water_r.min(), water_r.max(),
                                p["dt_fraction"], p["allow_dt_above_bound"])
timestep = dict(ts_ice if ts_ice["dt"] <= ts_water["dt"] else ts_water)
timestep["dt_material"] = "ice" if ts_ice["dt"] <= ts_water["dt"] else "water"
timestep["dt_water"] = ts_water["dt"]
timestep["dt_ice"] = ts_ice["dt"]
O.dt = timestep["dt"]
bonds_initial, _, rule = bonded_network(dict(p, criterion="yade"), E_ice, nu, ice_p["cohesion_Pa"], ice_p["tan_angle"],
                                        ice_p["friction"], packer_bond_pairs(args.ice, ice_body_of_row))
timestep = apply_network_bound(timestep, p["allow_dt_above_bound"],
                               wall_k_per_radius=wall_k_per_radius(wall_young_, contact_young(E_ice, model),
                                                                   p["wall_young_Pa"], model))
bond_list = [i for i in O.interactions if is_bond(i)]
# Rattlers of the packing (ice particles without a single bond) are not part of the glacier: removed.
bonded_ids = {i.id1 for i in bond_list} | {i.id2 for i in bond_list}
rattlers = [i for i in ice_ids if i not in bonded_ids]
for i in rattlers:
    O.bodies.erase(i)
ice_c = np.array([c for i, c in zip(ice_ids, ice_c) if i in bonded_ids])
ice_ids = [i for i in ice_ids if i in bonded_ids]
overhang_ids = [i for i in overhang_ids if i in bonded_ids]
main_ids = [i for i in main_ids if i in bonded_ids]
overhang_far = [i for i, c in zip(ice_ids, ice_c) if c[0] <= edge_x - margin]
bonds = [i.phys for i in bond_list]  # the physics objects outlive an erased interaction (cohesionBroken stays)
bond_pairs = [(i.id1, i.id2) for i in bond_list]

# --- receivers -----------------------------------------------------------------------------------------
sample_steps = max(1, int(round(1.0 / (p["sample_rate_hz"] * O.dt))))
interval = sample_steps * O.dt
receiver_radius = p["receivers"]["radius_m"]
names, defs = [], []
for medium, candidates in (("water", water_ids), ("ice", main_ids)):
    for rec in p["receivers"][medium]:
        try:
            target = receiver_target(rec, medium, surface_y, bottom_y, ledge_y, 0.5 * lz)
        except ValueError as refusal:
            raise SystemExit(str(refusal))
        names.append(f"{medium}_{rec['name']}")
        defs.append({"name": rec["name"], "medium": medium, "candidates": candidates, "target": target})

# --- preload: everything at rest under gravity, the overhang on its temporary support, damped -------------
newton = [e for e in O.engines if isinstance(e, NewtonIntegrator)][0]
newton.damping = p["preload"]["damping"]
ek_scale = sum(O.bodies[i].state.mass for i in ice_ids + water_ids) * gravity * ly
while True:
    advance(sample_steps)
    ek = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ice_ids + water_ids)
    if not math.isfinite(ek):
        raise SystemExit("unstable during preload")
    if O.time >= p["preload"]["min_time_s"] and ek / ek_scale < p["preload"]["kinetic_tolerance"]:
        preload_reason = f"at rest: Ek/(m g h_ice) = {ek / ek_scale:.2e}"
        break
    if O.time >= p["preload"]["max_time_s"]:
        preload_reason = f"preload time cap {p['preload']['max_time_s']} s (Ek/(m g h_ice) = {ek / ek_scale:.2e})"
        break
preload_time, preload_steps = O.time, O.iter
bonds_broken_preload = sum(1 for b in bonds if b.cohesionBroken)
log(f"preload: {preload_reason} after {preload_time:.3f} s ({preload_steps} steps), "
        f"{bonds_broken_preload} bonds broken")
for b in support:
    O.bodies.erase(b)
newton.damping = p["damping"]
t_release = O.time
# the receivers' groups are taken at release, the ice and water at rest in their places
groups = [within(d["candidates"], d["target"], receiver_radius) for d in defs]
singles = [nearest(d.pop("candidates"), d["target"]) for d in defs]
receivers = Receivers(names, groups, interval, singles)
for k, (d, members) in enumerate(zip(defs, groups)):
    x0, y0, z0_ = receivers.centre(k)
    d.update({"members": len(members), "mass_kg": receivers.mass[k], "radius_m": receiver_radius,
              "ids": members, "single_id": singles[k], "x0": x0, "y0": y0, "z0": z0_,
              "distance_to_target": math.dist((x0, y0, z0_), d["target"])})

# --- falling block: connectivity, centroid, first contact with the water ---------------------------------
overhang_set = set(overhang_ids)
mass = {i: O.bodies[i].state.mass for i in ice_ids}
overhang_mass = sum(mass[i] for i in overhang_ids)


def components():
    """The ice's clusters over the intact bonds: a dict body id -> root id."""
    intact = (pair for phys_owner, pair in zip(bonds, bond_pairs) if not phys_owner.cohesionBroken)
    return dict(zip(ice_ids, cluster_roots(ice_ids, intact)))


main_margin = [i for i, c in zip(ice_ids, ice_c) if c[0] >= edge_x + margin]


def main_body_root(comp):
    """The main body: the bonded cluster holding most of the ice more than main_body_margin_m behind the edge."""
    counts = {}
    for i in main_margin:
        counts[comp[i]] = counts.get(comp[i], 0) + 1
    return max(counts, key=counts.get)


# The main body at release: GenGeo's bond network leaves a few small clusters (2-8 spheres, about 2 % of the main
# body) bonded to each other but not to the block; they were never part of it, so "kept" counts the block's own.
comp_release = components()
root_release = main_body_root(comp_release)
main_block = [i for i in main_margin if comp_release[i] == root_release]
# ... and they are no part of what falls either: the falling ice is what leaves the main body
loose = {i for i in main_ids if comp_release[i] != root_release}


def centroid(ids_):
    m = sum(mass[i] for i in ids_)
    x = sum(mass[i] * O.bodies[i].state.pos[0] for i in ids_) / m
    y = sum(mass[i] * O.bodies[i].state.pos[1] for i in ids_) / m
    vx = sum(mass[i] * O.bodies[i].state.vel[0] for i in ids_) / m
    vy = sum(mass[i] * O.bodies[i].state.vel[1] for i in ids_) / m
    return x, y, vx, vy


def touches_water(ids_):
    """Position (x, y) of the first ice particle of `ids_` found touching a water particle, else None."""
    for i in ids_:
        for inter in O.bodies[i].intrs():
            other = inter.id2 if inter.id1 == i else inter.id1
            if other in water_set and inter.isReal:
                return tuple(O.bodies[i].state.pos)[:2]
    return None


def snapshot():
    """x, y, radius and medium (0 ice, 1 water) of every particle."""
    rows = [(O.bodies[i].state.pos[0], O.bodies[i].state.pos[1], O.bodies[i].shape.radius, 0.0) for i in ice_ids]
    rows += [(O.bodies[i].state.pos[0], O.bodies[i].state.pos[1], O.bodies[i].shape.radius, 1.0) for i in water_ids]
    return np.array(rows)


events = {"impact_x": float("nan"), "impact_y": float("nan"), "t_crack": float("nan"), "t_detach": float("nan"), "t_impact": float("nan"), "falling_ids": list(overhang_ids),
          "detached_fraction": 0.0}
snapshots = {"snapshot_release": snapshot()}
columns = (["step", "time", "bonds_intact", "bonds_broken", "block_x", "block_y", "block_vx", "block_vy",
            "block_ay", "touching_water", "vmax"] + receivers.columns())
record = Record(columns)
previous_vy = [0.0]
friction_after_break = ice_p["friction"]


def sample():
    now = O.time - t_release
    row = {"step": O.iter, "time": now}
    row.update(receivers.sample())
    intact = 0
    for b in bonds:
        if not b.cohesionBroken:
            intact += 1
        elif b.tangensOfFrictionAngle != friction_after_break:
            # YADE keeps the bond's tan(phi) of Eq. 18 on a broken bond; the contact left behind gets the
            # study's dynamic friction (as BondBook does), once per sample
            b.tangensOfFrictionAngle = friction_after_break
    row["bonds_intact"], row["bonds_broken"] = intact, bonds_initial - intact
    if math.isnan(events["t_crack"]) and bonds_initial - intact > bonds_broken_preload:
        events["t_crack"] = now
    if math.isnan(events["t_detach"]):
        comp = components()
        root = main_body_root(comp)
        still = [i for i in overhang_far if comp[i] == root]
        events["detached_fraction"] = 1.0 - len(still) / len(overhang_far)
        if events["detached_fraction"] >= p["detach_fraction"]:
            events["t_detach"] = now
            events["falling_ids"] = [i for i in ice_ids if comp[i] != root and i not in loose]
    falling = events["falling_ids"]
    x, y, vx, vy = centroid(falling)
    row.update({"block_x": x, "block_y": y, "block_vx": vx, "block_vy": vy,
                "block_ay": (vy - previous_vy[0]) / interval})
    previous_vy[0] = vy
    touching = touches_water(falling)
    row["touching_water"] = 0.0 if touching is None else 1.0
    if touching is not None and math.isnan(events["t_impact"]):
        events["t_impact"] = now
        events["impact_x"], events["impact_y"] = touching
        snapshots["snapshot_impact"] = snapshot()
    row["vmax"] = max(O.bodies[i].state.vel.norm() for i in ice_ids + water_ids)
    record.add(**row)
    return {"time": now, "bonds_intact": float(intact), "vmax": row["vmax"], "block_y": y,
            "detached": events["detached_fraction"]}


v_cap = speed_cap(p, gravity, ly)


def stop_check(s):
    return stop_reason(s, s.keys(), events, p, v_cap)


log(f"calving h={p['height_m']} m overhang={p['overhang_m']} m: {len(ice_ids)} ice + {len(water_ids)} water "
        f"particles, {bonds_initial} bonds, " + describe_time_step(timestep)
        + f", receivers every {sample_steps} steps ({interval:.3e} s); release at {t_release:.3f} s")


def planned_end(s):
    """The simulated time the run heads for: once the block hit the water, the tail after impact; before, the cap."""
    if not math.isnan(events["t_impact"]) and events["t_impact"] + p["after_impact_s"] < p["max_time_s"]:
        return s["time"], events["t_impact"] + p["after_impact_s"], f"end {p['after_impact_s']} s after impact"
    return s["time"], p["max_time_s"], f"time cap {p['max_time_s']} s"


progress = Progress(shown=["detached", "block_y", "vmax", ("bonds_intact", lambda s: int(s["bonds_intact"]))],
                    ends=[planned_end])
reason, steps = run_until(sample_steps, sample, [stop_check], p["max_steps"], progress_every=100, progress=progress)
snapshots["snapshot_end"] = snapshot()
status = "unstable" if reason.startswith("unstable") else "ok"

# --- design goals: main body intact, falling block broken up --------------------------------------------
comp = components()
root = main_body_root(comp)
initial = {i: c for i, c in zip(ice_ids, ice_c)}
main_kept = sum(1 for i in main_block if comp[i] == root) / len(main_block)
main_drop = max(initial[i][1] - O.bodies[i].state.pos[1] for i in main_block)
falling = [i for i in ice_ids if comp[i] != root and i not in loose]
fragment_sizes = {}
for i in falling:
    fragment_sizes[comp[i]] = fragment_sizes.get(comp[i], 0) + 1
largest_fragment = max(fragment_sizes.values()) / len(falling) if falling else float("nan")
falling_set = set(falling)
falling_bonds = [b for b, (a, c) in zip(bonds, bond_pairs) if a in falling_set and c in falling_set]
falling_bonds_broken = sum(1 for b in falling_bonds if b.cohesionBroken)
t_free = math.sqrt(2 * p["height_m"] / gravity)
receiver_table = [{k: (list(v) if isinstance(v, tuple) else v) for k, v in d.items()} for d in defs]
record.write(args.out, provenance(p, timestep, {
    "scene": "calving",
    "engine_model": model,
    "wall_contact_k_exact": int(walls_exact),
    **(rule.provenance() if rule else {}),
    "status": status,
    "stop_reason": reason,
    "steps": steps,
    "wall_seconds": time.time() - wall_start,
    "particles_ice": len(ice_ids),
    "particles_water": len(water_ids),
    "particles": len(ice_ids) + len(water_ids),
    "particles_overhang": len(overhang_ids),
    "ice_rattlers_removed": len(rattlers),
    "bonds_initial": bonds_initial,
    "bonds_broken_final": bonds_initial - sum(1 for b in bonds if not b.cohesionBroken),
    "height_m": p["height_m"],
    "overhang_m": p["overhang_m"],
    "volume_m3": p["overhang_m"] * ly * lz,
    "surface_y": surface_y,
    "ledge_y": ledge_y,
    "tip_x": tip_x,
    "overhang_mass_kg": overhang_mass,
    "sample_steps": sample_steps,
    "sample_interval_s": interval,
    "receivers": receiver_table,
    "t_crack": events["t_crack"],
    "t_detach": events["t_detach"],
    "release_time_abs": t_release,
    "preload_reason": preload_reason,
    "preload_time_s": preload_time,
    "preload_steps": preload_steps,
    "bonds_broken_preload": bonds_broken_preload,
    "time_origin": "release (temporary support under the overhang removed)",
    "t_impact": events["t_impact"],
    "impact_x": events["impact_x"],
    "impact_y": events["impact_y"],
    "t_free_fall": t_free,
    "detached": not math.isnan(events["t_detach"]),
    "detached_fraction": events["detached_fraction"],
    "main_body_kept_fraction": main_kept,
    "main_body_bonded_at_release": len(main_block) / len(main_margin),
    "main_body_max_drop_m": main_drop,
    "falling_particles": len(falling),
    "falling_fragments": len(fragment_sizes),
    "falling_fragments_ge3": sum(1 for n in fragment_sizes.values() if n >= 3),
    "largest_fragment_share": largest_fragment,
    "falling_bonds": len(falling_bonds),
    "falling_bonds_broken": falling_bonds_broken,
    "ice_packing_file": os.path.abspath(args.ice),
    "water_file": os.path.abspath(args.water),
    "ice_packing": ice_pack,
    "planar": ("z translation and x, y rotations blocked; spheres in the mid-plane z = lz/2" if planar
               else "no: 3-D blocks between the walls z = 0 and z = lz"),
    "receiver_radius_m": receiver_radius,
}), extra_datasets=snapshots)
log(f"done: {reason}; detach {events['t_detach']:.3f} s, impact {events['t_impact']:.3f} s "
        f"(free fall {t_free:.3f} s); broken bonds {bonds_initial - sum(1 for b in bonds if not b.cohesionBroken)}"
        f"; fragments {len(fragment_sizes)} (largest {largest_fragment:.2f}); main body kept {main_kept:.3f}, "
        f"max drop {main_drop:.3f} m; {steps} steps; record {args.out}")
