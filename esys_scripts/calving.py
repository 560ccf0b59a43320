"""Glacier calving in ESyS-Particle 2.3.5: the YADE scene (yade_scripts/calving.py) in the study's own engine, written
as the study's Appendix B script (GenGeo blocks `lod` and `woda`, BrittleBeamPrms, FrictionPrms, plane walls and
triangle meshes, GravityPrms, Lin/RotDampingPrms), in SI-similar units (docs/calving.md).

    python3 esys_scripts/launch.py --workers W esys_scripts/calving.py \
        --packing ICE.h5 --water SETTLED_WATER.h5 --params RUN.json --out R.h5

What maps to what (Appendix B -> here; the study in mm, g, s with gravity 9.81 mm/s2 = g/1000, here E and C 1000 x
the study's under Earth's gravity, dynamically similar; the scene runs in the .geo's model units, mm, N, s):
- GenGeo `lod` (InsertGenerator3D 200-800, generateBonds tolerance 1e-5) -> the ice packing (GenGeo box, its .geo
  and bond list), shifted so that its right face lies on the right wall x = 30 m and its bottom on the ledge
  y = ledge_y = surface_y + height_m, cut at x >= tip_x = -5 - overhang_m; ice particles left without a bond
  (packing rattlers) removed, as the YADE scene does;
- GenGeo `woda` -> the settled water of rule calving_settle (settled under gravity once, in YADE; its centres are
  in the scene frame), unbonded; ice and water go into one .geo (tags 100 ice, 200 water, as Appendix B);
- setParticleDensity(tag 100, 940), (tag 200, 1000) -> ice.density, water.density (x L^4);
- BrittleBeamPrms(ym 1e6, pr 0.25, coh 1e3, tanAngle 1, tag 0) -> ice young_Pa, poisson, cohesion_Pa, tan_angle
  (x L^2);
- FrictionPrms(ym, pr, dynamicMu 0.4, staticMu 0.6) between every unbonded pair (water-water, ice-water, broken ice)
  -> youngsModulus = ice young_Pa (must equal water's: one group), dynamicMu = water friction, staticMu =
  esys_static_mu; its ks/kn = 1/(2 (1 + nu)) = 0.4 at nu 0.25 is the YADE water's ks_over_kn;
- createWall right (x = 30), left (x = -40), back (z = 0), front (z = lz) with NRotElasticWallPrms(normalK = ym)
  -> plane walls, normalK = wall_young_Pa (x L^2), contact k = pi R normalK (Model/EWallInteraction.hpp:33);
- readMesh meshBottom (the ledge, y = ledge_y, x = -5 ... 30), meshBottomBottom (the tank bottom y = -20),
  meshRight (the cliff face x = -5, y = -20 ... ledge_y) with NRotElasticTriMeshPrms(normalK = ym) -> the same
  two-triangle meshes (sim.createTriMesh), k = pi R normalK (Model/ETriangleInteraction.cpp:38-45, the normal turned
  towards the particle: two-sided);
- GravityPrms(acceleration (0, -9.81, 0) mm/s2) -> (0, -gravity, 0) m/s2;
- LinDampingPrms / RotDampingPrms(viscosity 0.002) -> esys_viscosity, on for the whole run (ESyS cannot remove a
  damping group: TSubLattice::removeIG searches only the pair and wall groups, Parallel/SubLattice.hpp:2017-2046);
  the YADE scene runs undamped after release (`damping` 0);
- dt 1e-4 s (the study's, under g/1000) -> dt_fraction x min(Eq. 21, P-wave of ice and water, the bonded network's
  bound with ESyS's BrittleBeam constants and the wall contacts' pi R normalK).
Not in Appendix B (the YADE scene's, docs/calving.md): the preload and the release. Preload: gravity on, the overhang
resting on a temporary support (the ledge continued from tip_x - 1 m to the edge: a mesh of its own) while every
particle's velocity is set to zero at every sample (kinetic damping by sim.setTaggedParticleVelocity: ESyS's local
damping could not be switched off at release), until Ek/(m g h_ice) < preload.kinetic_tolerance or
preload.max_time_s. Release (t = 0 of the record): the support's interaction group removed
(sim.removeInteractionGroup; a mesh group is a pair group, removable), the velocities left to evolve.

Receivers (as the YADE scene): for each receiver of params["receivers"] the particles (water, or main-body ice) whose
centres lie within receivers.radius_m of its point at release (the nearest one if none); every sample (every
round(1/(sample_rate_hz dt)) steps) the group's mean acceleration over the interval just ended, (P(t) - P(t-T))/(M T),
P the momentum from getParticleList's velocities and masses, and its mass centre. The receivers' points and the
stop rule are the YADE scene's own code (yade_scripts/calving_scene.py): a run stops
after_impact_s after the falling ice first touches water, no break-off by detach_timeout_s, max_time_s, or a
particle faster than speed_cap_factor x the free-fall speed (unstable).

Series (SI), the YADE record's: step, time, bonds_intact, bonds_broken (the bonds' RAW_WITH_ID save of `count` at every
sample, BondList), block_x, block_y, block_vx, block_vy, block_ay (mass centre of the falling ice: the overhang until
detach, then every ice particle not bonded to the main body), touching_water (a falling ice particle
overlapping a water particle, from positions), vmax, and the receivers' columns. Attributes as the YADE record's
(t_crack, t_detach, t_impact, impact_x, impact_y, t_free_fall, detached, detached_fraction, main_body_kept_fraction,
falling_fragments, falling_fragments_ge3, largest_fragment_share, particles_ice, particles_water, bonds_initial,
receivers, status, stop_reason, wall_seconds, dt, ...); `series_not_given` lists what ESyS cannot give (none of these).
"""
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import numpy as np  # noqa: E402

from esys_dem import (BondList, Record, beam_material, beam_network_time_step, brittle_beam_groups,  # noqa: E402
                      eq21_bound, gengeo_scene, log, provenance, pwave_bound, run_attributes, run_guarded,
                      scene_arguments, tightest_bound, write_geo)
from calving_scene import cluster_roots, receiver_target, speed_cap, stop_reason  # noqa: E402  (yade_scripts/, plain Python, on esys_dem's path)

ICE_TAG, WATER_TAG = 100, 200  # Appendix B's particle tags
SERIES = ["step", "time", "bonds_intact", "bonds_broken", "block_x", "block_y", "block_vx", "block_vy", "block_ay",
          "touching_water", "vmax"]
NOT_GIVEN = []  # every series of the YADE record has an ESyS source (module doc)


def components(nodes, pairs):
    """The root row of every ice row over the intact bonds `pairs` (row pairs; the YADE scene's union-find)."""
    return np.array(cluster_roots(range(nodes), pairs))


def quad(a, b, c, d):
    """A rectangle as the study's mesh files: nodes a, b, c, d, triangles a-b-c and a-c-d."""
    return [a, b, c, d], [(0, 1, 2), (0, 2, 3)]


def ice_and_water(args, p):
    """Ice (cut, shifted, rattlers removed) and water in model units, the ice bonds as rows, and the scene's levels."""
    from dem.packing_input import load_packing
    g = p["geometry"]
    packing, units, ice_geo, (pos, radii, _, bonds) = gengeo_scene(args.packing, shape="box")
    lx, ly, lz = packing["dims"]
    if lx < g["right_wall_x"] - g["ledge_edge_x"] + p["overhang_m"]:
        raise SystemExit(f"ice packing {lx} m long is shorter than main body + overhang {p['overhang_m']} m")
    L = units.length_m
    water_c, water_r, water = load_packing(args.water)
    if water.get("shape", "box") != "box":
        raise SystemExit(f"{args.water}: the ESyS scene is 3-D; the water is a {water.get('shape')} packing")
    surface_y = float(water["surface_y"])
    ledge_y = surface_y + p["height_m"]
    tip_x = g["ledge_edge_x"] - p["overhang_m"]
    pos = pos + np.array([g["right_wall_x"] - lx, ledge_y, 0.0]) / L  # right face on the right wall, bottom on ledge
    keep = pos[:, 0] >= tip_x / L
    row_of = -np.ones(len(radii), dtype=int)
    row_of[keep] = np.arange(keep.sum())
    bonds = row_of[bonds]
    bonds = bonds[(bonds >= 0).all(axis=1)]
    bonded = np.zeros(keep.sum(), dtype=bool)
    bonded[bonds.ravel()] = True  # ice without a bond (packing rattlers) is not part of the glacier
    rows = -np.ones(keep.sum(), dtype=int)
    rows[bonded] = np.arange(bonded.sum())
    ice = {"pos": pos[keep][bonded], "radii": radii[keep][bonded], "bonds": rows[bonds],
           "rattlers": int((~bonded).sum())}
    water_m = {"pos": water_c / L, "radii": water_r / L}
    levels = {"surface_y": surface_y, "ledge_y": ledge_y, "tip_x": tip_x, "lx": lx, "ly": ly, "lz": lz}
    return packing, units, ice_geo, ice, water_m, levels


def main(session):
    from esys.lsm import GravityPrms, NRotElasticTriMeshPrms, NRotElasticWallPrms
    from esys.lsm.util import BoundingBox, Vec3
    args, p = scene_arguments(__doc__.split("\n")[0], extra=["water"])
    wall_start = time.time()
    g, ice_p, water_p = p["geometry"], p["ice"], p["water"]
    edge_x, right_x, left_x, bottom_y = g["ledge_edge_x"], g["right_wall_x"], g["left_wall_x"], g["tank_bottom_y"]
    packing, units, ice_geo, ice, water, lv = ice_and_water(args, p)
    L = units.length_m
    ledge_y, surface_y, tip_x, ly, lz = lv["ledge_y"], lv["surface_y"], lv["tip_x"], lv["ly"], lv["lz"]
    if water_p["young_Pa"] != ice_p["young_Pa"]:
        raise SystemExit("ESyS's FrictionPrms takes one youngsModulus: ice.young_Pa and water.young_Pa must be equal")
    try:  # the receivers' points, refused before anything runs if one lies outside the water
        targets = {(medium, rec["name"]): receiver_target(rec, medium, surface_y, bottom_y, ledge_y, 0.5 * lz)
                   for medium in ("water", "ice") for rec in p["receivers"][medium]}
    except ValueError as refusal:
        raise SystemExit(str(refusal))
    n_ice, n_water = len(ice["radii"]), len(water["radii"])
    pos = np.vstack([ice["pos"], water["pos"]])
    radii = np.concatenate([ice["radii"], water["radii"]])
    n = len(radii)
    ids = np.arange(n)  # ice 0 .. n_ice-1, water n_ice .. n-1
    is_ice = ids < n_ice

    # --- materials (model units) and time step --------------------------------------------------------------
    E, C, rho_ice = beam_material({"young_Pa": ice_p["young_Pa"], "cohesion_Pa": ice_p["cohesion_Pa"],
                                   "density": ice_p["density"]}, L)
    rho_water = water_p["density"] * L ** 4
    wall_k_modulus = p["wall_young_Pa"] * L ** 2           # NRotElasticWall / TriMesh normalK
    gravity = p["gravity"] / L                             # model units (mm/s2)
    rho = np.where(is_ice, rho_ice, rho_water)
    masses = 4.0 / 3.0 * math.pi * rho * radii ** 3
    if p["dt_fraction"] > 1.0 and not p.get("allow_dt_above_bound", False):
        raise SystemExit(f"dt_fraction {p['dt_fraction']} > 1 without allow_dt_above_bound")
    ri, rw = ice["radii"] * L, water["radii"] * L
    timestep = {"dt_fraction": p["dt_fraction"],
                "dt_bound_eq21": min(eq21_bound(ice_p["density"], ice_p["young_Pa"], ri.min(), ri.max()),
                                     eq21_bound(water_p["density"], water_p["young_Pa"], rw.min(), rw.max())),
                "dt_bound_pwave": min(pwave_bound(ice_p["density"], ice_p["young_Pa"], ri.min()),
                                      pwave_bound(water_p["density"], water_p["young_Pa"], rw.min())),
                "dt_bound_network": beam_network_time_step(ice["pos"], ice["radii"], masses[is_ice], ice["bonds"], E,
                                                           ice_p["poisson"],
                                                           wall_k=math.pi * ice["radii"] * wall_k_modulus)}
    tightest, timestep["dt_limited_by"] = tightest_bound(timestep)
    dt = p["dt_fraction"] * tightest
    timestep.update({"dt": dt, "dt_rule": "dt = dt_fraction * min(Eq. 21 and P-wave of ice and water, Gershgorin bound "
                                          "of the ice's bonded network with ESyS's BrittleBeam constants and one wall "
                                          "contact pi R normalK per particle)"})
    sample_steps = max(1, int(round(1.0 / (p["sample_rate_hz"] * dt))))
    interval = sample_steps * dt
    preload_max = int(math.ceil(p["preload"]["max_time_s"] / dt)) + sample_steps
    max_steps = min(int(p["max_steps"]), int(math.ceil(p["max_time_s"] / dt)) + sample_steps)
    workers = int(p.get("esys_workers", 1))

    # --- one .geo of ice (tag 100, its bonds) and water (tag 200) --------------------------------------------
    scratch = args.out + ".fields"
    os.makedirs(scratch, exist_ok=True)
    rmax, rmin = float(radii.max()), float(radii.min())
    margin = 2.0 * rmax
    lo = np.array([left_x / L - margin, bottom_y / L - margin, -margin])
    hi = np.array([right_x / L + margin, (ledge_y + ly) / L + margin, lz / L + margin])
    geo = os.path.join(scratch, "calving.geo")
    write_geo(geo, pos, radii, ids, np.where(is_ice, ICE_TAG, WATER_TAG), ice["bonds"], lo, hi)

    sim = session.start(workers, [workers, 1, 1])  # two workers split the scene along x (tank | glacier)
    sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * rmax, verletDist=0.2 * rmin)
    sim.setNumTimeSteps(preload_max + max_steps)
    sim.setTimeStepSize(dt)
    sim.setSpatialDomain(BoundingBox(Vec3(*lo), Vec3(*hi)))
    sim.readGeometry(geo)
    if sim.getNumParticles() != n:
        raise RuntimeError(f"ESyS read {sim.getNumParticles()} particles from {geo}, the file has {n}")
    sim.setParticleDensity(ICE_TAG, -1, rho_ice)      # mask -1: exactly this tag (Appendix B)
    sim.setParticleDensity(WATER_TAG, -1, rho_water)

    # --- walls: planes x = left, right, z = 0, lz; meshes: ledge, tank bottom, cliff face, the temporary support ---
    z0, z1 = 0.0, lz / L
    for name, at, normal in (("left_wall", (left_x / L, 0, 0), (1, 0, 0)),
                             ("right_wall", (right_x / L, 0, 0), (-1, 0, 0)),
                             ("back_wall", (0, 0, z0), (0, 0, 1)), ("front_wall", (0, 0, z1), (0, 0, -1))):
        sim.createWall(name=name, posn=Vec3(*at), normal=Vec3(*normal))
        sim.createInteractionGroup(NRotElasticWallPrms(name=name + "_repel", wallName=name, normalK=wall_k_modulus))
    ex, rx, lx_, by, ly_ = edge_x / L, right_x / L, left_x / L, bottom_y / L, ledge_y / L
    meshes = {
        "meshBottom": quad((ex, ly_, z0), (rx, ly_, z0), (rx, ly_, z1), (ex, ly_, z1)),              # the ledge
        "meshBottomBottom": quad((ex, by, z0), (ex, by, z1), (lx_, by, z1), (lx_, by, z0)),          # tank bottom
        "meshRight": quad((ex, ly_, z0), (ex, ly_, z1), (ex, by, z1), (ex, by, z0)),                 # cliff face
        "support": quad(((tip_x - 1.0) / L, ly_, z0), (ex, ly_, z0), (ex, ly_, z1), ((tip_x - 1.0) / L, ly_, z1)),
    }
    for name, (nodes, faces) in meshes.items():
        sim.createTriMesh(meshName=name, nodeSequence=[(k, Vec3(*x), 0) for k, x in enumerate(nodes)],
                          faceSequence=[(k, f, 0) for k, f in enumerate(faces)])
        sim.createInteractionGroup(NRotElasticTriMeshPrms(name=name + "_repel", meshName=name, normalK=wall_k_modulus))

    # --- interactions: bonds, contacts, gravity, the study's viscous damping ----------------------------------
    brittle_beam_groups(sim, E, ice_p["poisson"], C, ice_p["tan_angle"], water_p["friction"], p["esys_static_mu"],
                        p["esys_viscosity"])
    sim.createInteractionGroup(GravityPrms(name="earth-gravity", acceleration=Vec3(0.0, -gravity, 0.0)))
    bond_list = BondList(sim, scratch, "pp_bonds", sample_steps, preload_max + max_steps)
    bonds_initial = len(ice["bonds"])

    state = {"step": 0}

    def particles():
        """(positions, velocities, angular velocities, masses) of every particle by id, model units."""
        x, v, w, m = (np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n))
        for q in sim.getParticleList():
            i = q.getId()
            x[i], v[i], w[i] = tuple(q.getPosn()), tuple(q.getVelocity()), tuple(q.getAngularVelocity())
            m[i] = q.getMass()
        return x, v, w, m

    def advance(steps):
        for _ in range(steps):
            sim.runTimeStep()
        state["step"] += steps

    # --- preload: at rest under gravity, the overhang on its support; kinetic damping ---------------------------
    x, v, w, m = particles()
    ek_scale = float(m.sum()) * gravity * (ly / L)
    preload_reason = None
    while preload_reason is None:
        advance(sample_steps)
        x, v, w, m = particles()
        ek = 0.5 * float((m * (v ** 2).sum(axis=1)).sum() + (0.4 * m * radii ** 2 * (w ** 2).sum(axis=1)).sum())
        if not math.isfinite(ek):
            raise SystemExit("unstable during preload")
        now = state["step"] * dt
        if now >= p["preload"]["min_time_s"] and ek / ek_scale < p["preload"]["kinetic_tolerance"]:
            preload_reason = f"at rest: Ek/(m g h_ice) = {ek / ek_scale:.2e}"
        elif state["step"] + sample_steps > preload_max:
            preload_reason = f"preload time cap {p['preload']['max_time_s']} s (Ek/(m g h_ice) = {ek / ek_scale:.2e})"
        else:
            for tag in (ICE_TAG, WATER_TAG):
                sim.setTaggedParticleVelocity(tag, Vec3(0.0, 0.0, 0.0))
    intact_preload = bond_list.take() or {}
    bonds_broken_preload = bonds_initial - len(intact_preload)
    preload_steps = state["step"]
    log(f"preload: {preload_reason} after {preload_steps * dt:.3f} s ({preload_steps} steps), "
        f"{bonds_broken_preload} bonds broken")
    sim.removeInteractionGroup("support_repel")  # release: t = 0 of the record

    # --- receivers: groups within radius_m of their points at release ----------------------------------------
    release_x = x.copy()
    main = is_ice & (release_x[:, 0] >= edge_x / L)
    overhang = is_ice & (release_x[:, 0] < edge_x / L)
    radius = p["receivers"]["radius_m"] / L
    defs = []
    for medium, candidates in (("water", ~is_ice), ("ice", main)):
        for rec in p["receivers"][medium]:
            target = np.array(targets[medium, rec["name"]]) / L
            d = np.linalg.norm(release_x - target, axis=1)
            d[~candidates] = np.inf
            members = np.flatnonzero(d <= radius)
            members = members if len(members) else np.array([int(np.argmin(d))])
            defs.append({"name": rec["name"], "medium": medium, "column": f"{medium}_{rec['name']}",
                         "target": list(target * L), "members": members})
    receiver_columns = [f"{d['column']}_{q}" for d in defs for q in ("ax", "ay", "az", "x", "y", "z")]
    previous = {}
    for d in defs:
        mm = m[d["members"]]
        d["mass"] = float(mm.sum())
        previous[d["column"]] = (mm[:, None] * v[d["members"]]).sum(axis=0)
        centre = (mm[:, None] * release_x[d["members"]]).sum(axis=0) / d["mass"] * L
        d.update({"x0": centre[0], "y0": centre[1], "z0": centre[2],
                  "distance_to_target": float(np.linalg.norm(centre - np.array(d["target"])))})

    # --- the falling block, first contact with the water, stops ----------------------------------------------
    # the design goals outside a fracture zone main_body_margin_m either side of the cliff edge, as the YADE scene:
    # the main body is the bonded cluster holding most of the ice behind it; broken off: the overhang beyond it
    margin_m = p["main_body_margin_m"]
    main_margin = main[:n_ice] & (release_x[:n_ice, 0] >= (edge_x + margin_m) / L)
    overhang_far = overhang[:n_ice] & (release_x[:n_ice, 0] <= (edge_x - margin_m) / L)

    def main_root(root):
        values, counts = np.unique(root[main_margin], return_counts=True)
        return values[np.argmax(counts)]
    water_rows = np.flatnonzero(~is_ice)
    events = {"t_crack": math.nan, "t_detach": math.nan, "t_impact": math.nan, "impact_x": math.nan,
              "impact_y": math.nan, "detached_fraction": 0.0, "falling": np.flatnonzero(overhang), "vy": None}
    intact = {"pairs": intact_preload}
    snapshots = {}
    # the main body at release (as the YADE scene): the small clusters of GenGeo's bond network never bonded to the
    # block are not part of it
    root_release = components(n_ice, intact_preload.keys())
    main_block = main_margin & (root_release == main_root(root_release))
    # ... nor of what falls: the falling ice is what leaves the main body
    leaves = ~(main[:n_ice] & (root_release != main_root(root_release)))

    def snapshot(x_):
        return np.column_stack([x_[:, 0] * L, x_[:, 1] * L, radii * L, (~is_ice).astype(float)])

    def touching(x_, falling):
        """(x, y) in m of a falling ice particle overlapping a water particle, else None (positions only)."""
        f = falling[(x_[falling, 1] - radii[falling]) < (x_[water_rows, 1] + radii[water_rows]).max()]
        if not len(f):
            return None
        lo_, hi_ = x_[f].min(axis=0) - 2 * rmax, x_[f].max(axis=0) + 2 * rmax
        w_ = water_rows[((x_[water_rows] >= lo_) & (x_[water_rows] <= hi_)).all(axis=1)]
        if not len(w_):
            return None
        gap = np.linalg.norm(x_[f][:, None, :] - x_[w_][None, :, :], axis=2) - radii[f][:, None] - radii[w_][None, :]
        hit = np.argwhere(gap < 0)
        return None if not len(hit) else tuple(x_[f[hit[0, 0]], :2] * L)

    rows = []
    v_cap = speed_cap(p, p["gravity"], ly)

    def sample(step):
        x_, v_, _, m_ = particles()
        now = (step - preload_steps) * dt
        row = {"step": step, "time": now}
        for d in defs:
            k, mm = d["members"], m_[d["members"]]
            momentum = (mm[:, None] * v_[k]).sum(axis=0)
            a = (momentum - previous[d["column"]]) / (d["mass"] * interval) * L
            previous[d["column"]] = momentum
            centre = (mm[:, None] * x_[k]).sum(axis=0) / d["mass"] * L
            for axis, q in enumerate("xyz"):
                row[f"{d['column']}_a{q}"] = float(a[axis])
                row[f"{d['column']}_{q}"] = float(centre[axis])
        pairs = bond_list.take()
        if pairs is not None:
            intact["pairs"] = pairs
        n_intact = len(intact["pairs"])
        row["bonds_intact"], row["bonds_broken"] = n_intact, bonds_initial - n_intact
        if math.isnan(events["t_crack"]) and bonds_initial - n_intact > bonds_broken_preload:
            events["t_crack"] = now
        if math.isnan(events["t_detach"]):
            root = components(n_ice, intact["pairs"].keys())
            body = main_root(root)
            still = overhang_far & (root == body)
            events["detached_fraction"] = 1.0 - still.sum() / overhang_far.sum()
            if events["detached_fraction"] >= p["detach_fraction"]:
                events["t_detach"] = now
                events["falling"] = np.flatnonzero((root != body) & leaves)
        f = events["falling"]
        mf = m_[f]
        cx, cy = ((mf[:, None] * x_[f][:, :2]).sum(axis=0) / mf.sum()) * L
        vx, vy = ((mf[:, None] * v_[f][:, :2]).sum(axis=0) / mf.sum()) * L
        row.update({"block_x": cx, "block_y": cy, "block_vx": vx, "block_vy": vy,
                    "block_ay": (vy - events["vy"]) / interval if events["vy"] is not None else 0.0})
        events["vy"] = vy
        hit = touching(x_, f)
        row["touching_water"] = 0.0 if hit is None else 1.0
        if hit is not None and math.isnan(events["t_impact"]):
            events["t_impact"], (events["impact_x"], events["impact_y"]) = now, hit
            snapshots["snapshot_impact"] = snapshot(x_)
        row["vmax"] = float(np.sqrt((v_ ** 2).sum(axis=1)).max()) * L
        if "snapshot_release" not in snapshots:
            snapshots["snapshot_release"] = snapshot(x_)
        rows.append(row)
        state["x"] = x_
        return row

    def stop(row):
        return stop_reason(row, ("block_x", "block_y", "vmax") + tuple(receiver_columns), events, p, v_cap)

    log(f"ESyS calving {p['scenario']}: {n_ice} ice ({int(overhang.sum())} overhang) + {n_water} water particles, "
        f"{bonds_initial} bonds, {ice['rattlers']} ice rattlers removed, dt={dt:.3e} s ({timestep['dt_limited_by']}), "
        f"receivers every {sample_steps} steps ({interval:.3e} s), {workers} worker(s); {units.describe()}")
    sample(state["step"])
    reason, status = f"max_steps {max_steps}", "ok"
    loop_start = time.time()
    while state["step"] - preload_steps < max_steps:
        advance(sample_steps)
        row = sample(state["step"])
        if len(rows) % 100 == 0:
            log(f"t={row['time']:.3f} s bonds_intact={row['bonds_intact']} block_y={row['block_y']:.3f} "
                f"vmax={row['vmax']:.3g} detached={events['detached_fraction']:.3f}")
        why = stop(row)
        if why:
            reason, status = why, ("unstable" if why.startswith("unstable") else "ok")
            break
    loop_seconds = time.time() - loop_start
    steps = state["step"] - preload_steps
    x_end = state["x"]
    session.exit()  # no sim.* call after this

    # --- design goals: main body intact, falling block broken up --------------------------------------------------
    root = components(n_ice, intact["pairs"].keys())
    body = main_root(root)
    main_kept = float((root[main_block] == body).mean())
    main_drop = float((release_x[:n_ice, 1][main_block] - x_end[:n_ice, 1][main_block]).max()) * L
    falling = np.flatnonzero((root != body) & leaves)
    sizes = np.unique(root[falling], return_counts=True)[1] if len(falling) else np.array([], dtype=int)
    falling_set = set(falling.tolist())
    falling_bonds = [(a, b) for a, b in ice["bonds"] if a in falling_set and b in falling_set]
    falling_broken = sum(1 for a, b in falling_bonds if (min(a, b), max(a, b)) not in intact["pairs"])
    snapshots["snapshot_end"] = snapshot(x_end)
    record = Record(SERIES + receiver_columns)
    for row in rows:
        record.add(**row)
    receivers = [{"name": d["name"], "medium": d["medium"], "target": d["target"], "members": int(len(d["members"])),
                  "mass_kg": d["mass"] / L, "radius_m": p["receivers"]["radius_m"], "ids": d["members"].tolist(),
                  "x0": d["x0"], "y0": d["y0"], "z0": d["z0"], "distance_to_target": d["distance_to_target"]}
                 for d in defs]
    t_free = math.sqrt(2 * p["height_m"] / p["gravity"])
    record.write(args.out, provenance(p, timestep, workers, {
        **run_attributes("calving", status, reason, steps, wall_start, loop_seconds, n, bonds_initial, args.packing,
                         ice_geo, packing),
        "particles_ice": n_ice, "particles_water": n_water, "particles_overhang": int(overhang.sum()),
        "ice_rattlers_removed": ice["rattlers"], "bonds_broken_final": bonds_initial - len(intact["pairs"]),
        "height_m": p["height_m"], "overhang_m": p["overhang_m"], "volume_m3": p["overhang_m"] * ly * lz,
        "surface_y": surface_y, "ledge_y": ledge_y, "tip_x": tip_x, "overhang_mass_kg": float(m[overhang].sum()) / L,
        "sample_steps": sample_steps, "sample_interval_s": interval, "receivers": receivers,
        "receiver_radius_m": p["receivers"]["radius_m"],
        "t_crack": events["t_crack"], "t_detach": events["t_detach"], "t_impact": events["t_impact"],
        "impact_x": events["impact_x"], "impact_y": events["impact_y"], "t_free_fall": t_free,
        "detached": not math.isnan(events["t_detach"]), "detached_fraction": float(events["detached_fraction"]),
        "main_body_kept_fraction": main_kept, "main_body_max_drop_m": main_drop,
        "main_body_bonded_at_release": float(main_block.sum() / main_margin.sum()),
        "falling_particles": int(len(falling)), "falling_fragments": int(len(sizes)),
        "falling_fragments_ge3": int((sizes >= 3).sum()),
        "largest_fragment_share": float(sizes.max() / len(falling)) if len(falling) else math.nan,
        "falling_bonds": len(falling_bonds), "falling_bonds_broken": falling_broken,
        "preload_reason": preload_reason, "preload_time_s": preload_steps * dt, "preload_steps": preload_steps,
        "bonds_broken_preload": bonds_broken_preload,
        "preload_rule": "kinetic damping: every particle's velocity set to 0 at every sample "
                        "(setTaggedParticleVelocity)",
        "time_origin": "release (the temporary support's mesh interaction group removed)",
        "water_file": os.path.abspath(args.water), "scene_geo": "calving.geo (ice tag 100 + water tag 200, deleted)",
        "planar": "no: 3-D blocks between the walls z = 0 and z = lz",
        "engine_model": "esys-particle", "units": units.describe(), "length_unit_m": L,
        "series_not_given": NOT_GIVEN, "esys_viscosity": p["esys_viscosity"],
        "laws": "BrittleBeamPrms bonds (ESyS 2.3.5), FrictionPrms contacts kn = pi E (R1+R2)/4, NRotElasticWallPrms "
                "and NRotElasticTriMeshPrms k = pi R normalK (normalK = wall_young_Pa), GravityPrms, "
                "Lin/RotDampingPrms",
    }), extra_datasets=snapshots)
    shutil.rmtree(scratch, ignore_errors=True)
    log(f"done: {reason}; crack {events['t_crack']:.3f} s, detach {events['t_detach']:.3f} s, impact "
        f"{events['t_impact']:.3f} s (free fall {t_free:.3f} s); {bonds_initial - len(intact['pairs'])} bonds broken; "
        f"fragments {len(sizes)}; main body kept {main_kept:.3f}; {steps} steps in {loop_seconds:.1f} s "
        f"({n * steps / max(loop_seconds, 1e-9):.3g} particle-steps/s); record {args.out}")


if __name__ == "__main__":
    run_guarded(main)
