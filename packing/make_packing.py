"""Dense, isotropic, polydisperse sphere packing generated inside the sample's own boundaries.

The `grown` packer (config `packer: grown`); the default is GenGeo's (packing/gengeo_packing.py).

    yade -n -j1 -x packing/make_packing.py --shape cylinder --dims 0.025 0.1 \
         --radius-range 1.2e-3 3.6e-3 --seed 1 --out results/packings/xyz.h5

Why inside the boundaries: a cylinder cropped from a larger pack has rough ends on which only a few
spheres touch each platen, and the platens then crush the ends instead of loading the sample.
Here the spheres are grown, frictionless, inside the final walls (flat platens, a faceted mantle or
box faces), so every face is flat and fully loaded.

Method: the count N is the number of spheres with radii uniform (by number) in [rmin, rmax] that fill
TARGET_SOLID_FRACTION of the container. A loose random cloud of N such spheres (scaled down to a solid
fraction of 0.25, seeded) is grown by a common factor while the pressure on the flat walls stays below
PRESSURE_TARGET (relative to the packing modulus, about the mean overlap over radius); a pack that
keeps its pressure through RELAX_STEPS steps without growth is jammed. All radii are then shrunk by
the common factor that removes every overlap (see overlap_free_factor), the spheres that touched a
flat wall are moved back onto it (snap_to_walls), and the pack is written. The final radii are the requested ones times a common factor close to 1 (the solid fraction
actually reached over the target, to the power 1/3). Deterministic for a seed on one machine (one thread).

Shapes: `cylinder` (dims = radius, height; axis z; a Brazilian disc is a short cylinder) and
`box` (dims = lx, ly, lz) and `slab` (dims = lx, ly, lz: one layer of spheres in the mid-plane
z = lz/2 filling an area lx x ly, motion in the x-y plane only, for planar scenes). Radii, count, solid fraction, coordination number and
cost are written in the file's attributes.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
from yade import *  # noqa: F401,F403
from yade import pack, utils, geom

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # packing/ (yade's __file__ is /usr/bin/yade)
from packing_io import geometry_attrs, write_packing  # noqa: E402

PRESSURE_TARGET = 1e-3     # wall pressure / packing modulus at which the pack carries load (~ overlap / radius)
GROWTH_PER_CHECK = 1.004   # radius factor per check while the pack is loose
CHECK_EVERY = 20           # steps between growth checks
RELAX_STEPS = 1000         # steps without growth that a jammed pack must keep its pressure through
TARGET_SOLID_FRACTION = 0.6  # sets the count; random close packing of frictionless polydisperse spheres
PLANAR_TARGET_FRACTION = 0.82  # the same for discs (shape slab): random close packing in 2D
PACK_YOUNG = 1e7           # packing-only material: frictionless, its stiffness only sets the overlap scale


def parse():
    p = argparse.ArgumentParser()
    p.add_argument("--shape", choices=["cylinder", "box", "slab"], required=True)
    p.add_argument("--dims", type=float, nargs="+", required=True)
    p.add_argument("--radius-range", type=float, nargs=2, required=True, metavar=("RMIN", "RMAX"))
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--max-steps", type=int, default=400000)
    return p.parse_args(sys.argv[1:])


def container(shape, dims):
    """Walls of the container.

    Returns (volume, bounding box min, max, inside-test for a centre, flat wall ids, their total area).
    """
    O.materials.append(FrictMat(young=PACK_YOUNG, poisson=0.5, frictionAngle=0.0, density=1000.0, label="pack"))
    if shape == "cylinder":
        radius, height = dims
        # The mantle is a 96-gon circumscribing the circle; the platens are infinite walls.
        mantle = geom.facetCylinder((0, 0, height / 2), radius / math.cos(math.pi / 96), height,
                                    segmentsNumber=96, wallMask=4, material="pack")
        O.bodies.append(mantle)
        walls = [O.bodies.append(utils.wall((0, 0, 0), axis=2, sense=1, material="pack")),
                 O.bodies.append(utils.wall((0, 0, height), axis=2, sense=-1, material="pack"))]
        wall_area = 2 * math.pi * radius ** 2
        volume = math.pi * radius ** 2 * height
        lo, hi = (-radius, -radius, 0.0), (radius, radius, height)
        inside = lambda c, r: math.hypot(c[0], c[1]) < radius - r and r < c[2] < height - r  # noqa: E731
    elif shape == "slab":
        # Planar (2D-like) scenes: one layer of spheres, centres in the mid-plane z = lz/2, grown with
        # z translation and x, y rotations blocked; walls in x and y only. `volume` is the area lx*ly.
        lx, ly, lz = dims
        walls = []
        for axis, extent in ((0, lx), (1, ly)):
            pos1 = [0.0, 0.0, 0.0]
            pos1[axis] = extent
            walls.append(O.bodies.append(utils.wall((0.0, 0.0, 0.0), axis=axis, sense=1, material="pack")))
            walls.append(O.bodies.append(utils.wall(tuple(pos1), axis=axis, sense=-1, material="pack")))
        wall_area = 2 * (lx + ly) * lz
        volume = lx * ly
        lo, hi = (0.0, 0.0, lz / 2), (lx, ly, lz / 2)
        inside = lambda c, r: r < c[0] < lx - r and r < c[1] < ly - r  # noqa: E731
    else:
        lx, ly, lz = dims
        walls = []
        for axis, extent in enumerate((lx, ly, lz)):
            pos0 = [0.0, 0.0, 0.0]
            pos1 = [0.0, 0.0, 0.0]
            pos1[axis] = extent
            walls.append(O.bodies.append(utils.wall(tuple(pos0), axis=axis, sense=1, material="pack")))
            walls.append(O.bodies.append(utils.wall(tuple(pos1), axis=axis, sense=-1, material="pack")))
        wall_area = 2 * (lx * ly + ly * lz + lx * lz)
        volume = lx * ly * lz
        lo, hi = (0.0, 0.0, 0.0), (lx, ly, lz)
        inside = lambda c, r: all(r < c[k] < (lx, ly, lz)[k] - r for k in range(3))  # noqa: E731
    return volume, lo, hi, inside, walls, wall_area


def target_count(volume, rmin, rmax, planar=False):
    """Spheres with radii uniform in [rmin, rmax] that fill TARGET_SOLID_FRACTION of `volume`."""
    if planar:  # slab: discs filling PLANAR_TARGET_FRACTION of the area `volume`
        mean_square = (rmax ** 3 - rmin ** 3) / (3.0 * (rmax - rmin)) if rmax > rmin else rmin ** 2
        return max(1, int(round(PLANAR_TARGET_FRACTION * volume / (math.pi * mean_square))))
    mean_cube = (rmax ** 4 - rmin ** 4) / (4.0 * (rmax - rmin)) if rmax > rmin else rmin ** 3
    return max(1, int(round(TARGET_SOLID_FRACTION * volume / (4.0 / 3.0 * math.pi * mean_cube))))


def loose_cloud(volume, lo, hi, inside, ratio, particles, seed, planar=False):
    """Seeded random cloud of exactly `particles` spheres, radii uniform in [rmax/ratio, rmax].

    makeCloud gives non-overlapping random centres; the radii are then drawn from our own seeded
    uniform distribution (makeCloud's own fuzz does not keep the requested ratio) and scaled to a
    solid fraction of 0.25, so the few overlaps left are small and the frictionless growth resolves them.
    """
    box_volume = np.prod(np.subtract(hi, lo)[:2] if planar else np.subtract(hi, lo))
    n_box = int(round(1.3 * particles * box_volume / volume))
    sp = pack.SpherePack()
    sp.makeCloud(lo, hi, rMean=-1, rRelFuzz=0.0, num=n_box, porosity=0.75, seed=seed)
    rng = np.random.default_rng(seed)
    unit = rng.uniform(1.0 / ratio, 1.0, size=particles)
    scale = (0.25 * volume / np.sum(4.0 / 3.0 * math.pi * unit ** 3)) ** (1.0 / 3.0)
    if planar:  # slab: area fraction 0.25, in-plane motion only
        scale = (0.25 * volume / np.sum(math.pi * unit ** 2)) ** 0.5
    radii = scale * unit
    kept = [c for c, _ in sp if inside(c, scale)][:particles]
    denser = 1.3
    while len(kept) < particles and denser < 20:
        # Thin containers (the 1 mm stretching plate of 0.1-0.3 mm spheres): too few cloud centres
        # lie a radius away from the walls, so draw a denser cloud. Packings whose first cloud
        # sufficed are unchanged.
        denser *= 1.5
        sp = pack.SpherePack()
        sp.makeCloud(lo, hi, rMean=-1, rRelFuzz=0.0, num=int(round(denser * particles * box_volume / volume)),
                     porosity=0.75, seed=seed)
        kept = [c for c, _ in sp if inside(c, scale)][:particles]
    if len(kept) < particles:
        raise SystemExit(f"the cloud placed only {len(kept)} of {particles} spheres in the container")
    for c, r in zip(kept, radii):
        body = O.bodies[O.bodies.append(utils.sphere(c, r, material="pack"))]
        if planar:
            body.state.blockedDOFs = "zXY"
    return len(kept)


def sphere_ids():
    return [b.id for b in O.bodies if isinstance(b.shape, Sphere)]


def wall_pressure(walls, wall_area):
    """Mean normal pressure on the flat walls divided by the packing modulus."""
    return sum(O.forces.f(w).norm() for w in walls) / wall_area / PACK_YOUNG


def contact_pairs(ids):
    """Index pairs (into `ids`) of the sphere-sphere interactions of the jammed pack."""
    index = {body: k for k, body in enumerate(ids)}
    return np.array([(index[i.id1], index[i.id2]) for i in O.interactions
                     if i.id1 in index and i.id2 in index], dtype=int).reshape(-1, 2)


def overlap_free_factor(centres, radii, pairs):
    """Common radius factor that removes every sphere-sphere overlap of the jammed pack.

    Bonds are later made stress-free at their initial distance; a pair that still overlapped would,
    after its bond breaks in tension, be pushed apart by a fresh frictional contact at the full
    overlap and inject energy the loading never supplied. After this shrink (about 1 %, the jammed
    overlaps) the former contacts are small gaps, bridged by the bonding's detection factor.
    """
    if len(pairs) == 0:
        return 1.0
    distance = np.linalg.norm(centres[pairs[:, 0]] - centres[pairs[:, 1]], axis=1)
    return float(min(1.0, np.min(distance / (radii[pairs[:, 0]] + radii[pairs[:, 1]])))) * (1.0 - 1e-9)


def snap_to_walls(centres, radii_before, radii_after, walls, tolerance=1e-3):
    """Move the spheres that touched a flat wall before the shrink back onto it.

    Without this the shrink would open gaps of about 1 % of a radius, different for each sphere,
    between a loaded face and its platen, and the platen would first seat on a few spheres.
    Returns the number of spheres moved.
    """
    moved = np.zeros(len(radii_after), dtype=bool)
    for w in walls:
        axis, sense = O.bodies[w].shape.axis, O.bodies[w].shape.sense
        plane = O.bodies[w].state.pos[axis]
        gap = sense * (centres[:, axis] - plane) - radii_before
        touching = gap < tolerance * radii_before
        centres[touching, axis] = plane + sense * radii_after[touching]
        moved |= touching
    return int(moved.sum())


def coordination(ids):
    """Mean number of touching sphere neighbours per sphere."""
    contacts = sum(1 for i in O.interactions
                   if isinstance(O.bodies[i.id1].shape, Sphere) and isinstance(O.bodies[i.id2].shape, Sphere)
                   and i.geom.penetrationDepth > 0)
    return 2.0 * contacts / len(ids)


def main():
    a = parse()
    rmin, rmax = a.radius_range
    if not 0 < rmin <= rmax:
        raise SystemExit(f"--radius-range must satisfy 0 < rmin <= rmax, got {rmin} {rmax}")
    t0 = time.time()
    volume, lo, hi, inside, walls, wall_area = container(a.shape, a.dims)
    planar = a.shape == "slab"
    particles = target_count(volume, rmin, rmax, planar)
    n = loose_cloud(volume, lo, hi, inside, rmax / rmin, particles, a.seed, planar)
    ids = sphere_ids()
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.7),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    jammed = False
    while O.iter < a.max_steps:
        O.run(CHECK_EVERY, True)
        pressure = wall_pressure(walls, wall_area)
        if pressure < PRESSURE_TARGET:
            # far from the target grow fast, close to it gently, so the pack never overshoots much
            growth = 1.0 + (GROWTH_PER_CHECK - 1.0) * min(1.0, max(0.1, 1.0 - pressure / PRESSURE_TARGET))
            utils.growParticles(growth, updateMass=True, dynamicOnly=True)
            O.dt = 0.5 * utils.PWaveTimeStep()
            continue
        O.run(RELAX_STEPS, True)  # a pack that only overshot relaxes; a jammed one keeps its pressure
        if wall_pressure(walls, wall_area) > 0.5 * PRESSURE_TARGET:
            jammed = True
            break
        if O.iter % 2000 < CHECK_EVERY:
            print(f"step {O.iter} pressure/E {pressure:.2e}", flush=True)
    if not jammed:
        raise SystemExit(f"packing did not jam within {a.max_steps} steps")

    centres = np.array([O.bodies[k].state.pos for k in ids])
    radii = np.array([O.bodies[k].shape.radius for k in ids])
    coordination_jammed = coordination(ids)
    pairs = contact_pairs(ids)
    shrink = overlap_free_factor(centres, radii, pairs)
    snapped = snap_to_walls(centres, radii.copy(), radii * shrink, walls)
    radii *= shrink
    reshrink = overlap_free_factor(centres, radii, pairs)  # snapping may close a gap by a hair
    radii *= reshrink
    attrs = {
        "packer": "grown",
        "shape": a.shape,
        "dims": a.dims,
        "radius_range_requested": [rmin, rmax],
        "particles_target": particles,
        "seed": a.seed,
    }
    attrs.update(geometry_attrs(a.shape, a.dims, radii))  # count, radii, solid fraction (area fraction for a slab)
    attrs.update({
        "coordination_number": coordination_jammed,
        "shrink_factor": shrink * reshrink,
        "snapped_to_walls": snapped,
        "final_wall_pressure_over_modulus": wall_pressure(walls, wall_area),
        "steps": O.iter,
        "wall_seconds": time.time() - t0,
        "method": "frictionless radius growth inside the final walls from a seeded makeCloud",
    })
    write_packing(a.out, centres, radii, attrs)
    print(json.dumps(attrs), flush=True)


main()
