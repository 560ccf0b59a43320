"""Uniaxial stretching in ESyS-Particle 2.3.5: the YADE scene (yade_scripts/stretching.py) in the study's own
engine, written as the study's Section 4.4 scene (Table 9: NRotBondPrms bonds, NRotFrictionPrms contacts,
LinDampingPrms).

    python3 esys_scripts/launch.py --workers W esys_scripts/stretching.py \
        --packing P.h5 --params RUN.json --out R.h5

The plate is the GenGeo packing of the YADE run (box lx x ly x lz): its .geo (model units) is read by
sim.readGeometry after the clamp particles are retagged in a copy (and, with `esys_bond_tolerance`, rebonded).
Pulled along y. The run parameters are the YADE rule's JSON (SI; plan.stretching.run_params) plus ESyS's:
- NRotSphere particles (no rotations);
- NRotBondPrms(normalK, breakDistance = break_distance, tag 0, scaling = esys_bond_scaling) on the bonds:
  k = normalK (R1+R2)/4 with scaling, normalK without (Model/BondedInteraction.cpp); equilibrium length R1+R2;
  broken when d - (R1+R2) > breakDistance (R1+R2);
- NRotFrictionPrms(normalK, dynamicMu = friction, shearK, scaling=True) between unbonded particles, excluded
  between bonded pairs (Table 9);
- clamps: the YADE scene's clamp particles (surface within clamp_gap x rmin of y = 0 and y = ly), tags 1 and 2,
  glued to two walls by NRotBondedWallPrms (k = esys_clamp_k_factor x normalK x pi R, a spring in x, y and z to
  the particle's start position relative to its wall, Model/BWallInteraction.hpp): the walls move apart at
  +-v ramped over ramp_time_s, so the clamps follow them as the YADE scene's kinematic layers (moving tagged
  particles from Python every step is 15 x slower);
- LinDampingPrms(viscosity, maxIterations 100) on every particle (ESyS has no tag filter: the clamps are damped
  too, unlike the YADE scene's: their drag and inertia are taken out of `stress`, see Series);
- mass: `esys_mass` 'density' sets density_kg_m3 (1 t/mm^3, the project's reading); 'geo' sets none, as a scene
  that never calls setParticleDensity: ESyS then gives each particle 4/3 pi r^3, unit density in model units
  (Geometry/SimpleParticleData.hpp:25, get3dMass), which is the project's reading again for mm units.
Stops as the YADE scene (SplitStop, strain cap, the calibration pull's drop). dt = min(dt_fraction x min(Eq. 21,
P-wave, the network's Gershgorin bound with the glue and contact springs), max_strain_per_step ly/(2v)).

Series (SI), the YADE record's: strain (change of the wall distance / ly), stress (the plate's force on the clamps
over lx lz, mean of the two: (F_top - F_bottom)/2 from getWallForce, the walls' forces on the clamps, minus the
clamp particles' own inertia and drag, M_clamps (a + viscosity v)/2, a and v of the walls' ramp; the raw wall
value is `stress_walls`), Ek_linear (field saver e_kin, every particle), E_bonds
(potential_energy of the bonds), bonds_intact (count), bonds_broken (since the previous record), connected
(union-find over the intact bonds of the RAW_WITH_ID save), W_external (work of the walls), E_drag (2 viscosity
Ek integrated in time, as the YADE scene). Datasets as the YADE record (rows, not ESyS ids).
"""
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import numpy as np  # noqa: E402

from esys_dem import (BondList, PeakDrop, Platens, Record, SplitStop, bonds_within,  # noqa: E402
                      clamps_connected, eq21_bound, field_sums, fill_fields, gengeo_scene, log,
                      nrot_network_time_step, provenance, pwave_bound, run_attributes, run_guarded, scene_arguments,
                      step_until, tightest_bound, write_geo)

FIELDS = {"bonds_intact": ("pp_bonds", "count"), "E_bonds": ("pp_bonds", "potential_energy"),
          "Ek_linear": (None, "e_kin")}



def main(session):
    from esys.lsm import (LinDampingPrms, NRotBondedWallPrms, NRotBondPrms, NRotFrictionPrms)
    from esys.lsm.util import BoundingBox, Vec3
    args, p = scene_arguments(__doc__.split("\n")[0])
    wall_start = time.time()
    packing, units, geo, (pos, radii, ids, bonds) = gengeo_scene(args.packing)
    L = units.length_m
    lx, ly, lz = (d / L for d in packing["dims"])
    n = len(radii)
    scaling = bool(p.get("esys_bond_scaling", True))
    mass_mode = p.get("esys_mass", "density")
    tolerance = p.get("esys_bond_tolerance")
    if tolerance is not None:  # model units, GenGeo's absolute gap
        bonds = bonds_within(pos, radii, float(tolerance))

    normal_k = p["normalK_Pa"] * L ** 2   # N/mm^2 in the study's units: the same number
    shear_k = p["shearK_Pa"] * L ** 2
    rho = p["density"] * L ** 4
    speed = p["velocity"] / L
    glue = p["esys_clamp_k_factor"] * normal_k
    if mass_mode == "density":
        masses = 4.0 / 3.0 * math.pi * rho * radii ** 3
    elif mass_mode == "geo":  # no density set: ESyS's SimpleParticleData mass 4/3 pi r^3, unit density in model units
        masses = 4.0 / 3.0 * math.pi * radii ** 3
    else:
        raise SystemExit(f"esys_mass {mass_mode!r}: 'density' or 'geo'")

    y_low, y_high = float((pos[:, 1] - radii).min()), float((pos[:, 1] + radii).max())
    gap = p["clamp_gap"] * radii.min()
    bottom = [k for k in range(n) if pos[k, 1] - radii[k] < y_low + gap]
    top = [k for k in range(n) if pos[k, 1] + radii[k] > y_high - gap]
    tags = np.zeros(n, dtype=int)
    tags[bottom], tags[top] = 1, 2
    scratch = args.out + ".fields"
    os.makedirs(scratch, exist_ok=True)
    tagged_geo = os.path.join(scratch, "plate.geo")
    write_geo(tagged_geo, pos, radii, ids, tags, bonds, (-1.0, -1.0, -1.0), (lx + 1, ly + 1, lz + 1))

    # time step: the network's bound (bonds, contacts that may replace them, glue), the study's ceiling
    glue_k = np.where(tags > 0, glue * math.pi * radii, 0.0)
    timestep = {"dt_bound_eq21": eq21_bound(p["density"], p["normalK_Pa"], radii.min() * L, radii.max() * L),
                "dt_bound_pwave": pwave_bound(p["density"], p["normalK_Pa"], radii.min() * L),
                "dt_bound_network": nrot_network_time_step(radii, masses, bonds, normal_k, scaling, glue_k,
                                                           contact_k=normal_k),
                "dt_fraction": p["dt_fraction"]}
    if mass_mode == "density":
        tightest, limited_by = tightest_bound(timestep)
    else:  # unit density in model units, not density_kg_m3: only the network bound (its masses) applies
        tightest, limited_by = timestep["dt_bound_network"], "network"
    timestep["dt_stable"] = p["dt_fraction"] * tightest
    timestep["dt_resolution"] = p["max_strain_per_step"] * ly / (2.0 * speed)
    dt = min(timestep["dt_stable"], timestep["dt_resolution"])
    timestep["dt"] = dt
    timestep["dt_limited_by"] = "strain resolution" if dt == timestep["dt_resolution"] else limited_by
    timestep["dt_rule"] = ("dt = min(max_strain_per_step * ly / (2 v), dt_fraction * min(Eq. 21, P-wave, Gershgorin "
                           "bound of the bond network with ESyS's NRotBond springs, the contacts that may replace "
                           "them and the clamp glue)); with esys_mass 'geo' (unit model density) the network bound only")
    record_every = max(1, int(round(p["record_strain"] * ly / (2.0 * speed) / dt)))
    max_steps = int(p["max_steps"])
    workers = int(p.get("esys_workers", 1))

    sim = session.start(workers, [1, workers, 1])  # two workers split the plate along the pull
    sim.initNeighbourSearch(particleType="NRotSphere", gridSpacing=2.5 * radii.max(), verletDist=0.2 * radii.min())
    sim.setNumTimeSteps(max_steps)
    sim.setTimeStepSize(dt)
    reach = p["strain_cap"] * ly + 2.0  # room for the pulled halves
    sim.setSpatialDomain(BoundingBox(Vec3(-1.0, y_low - reach, -1.0), Vec3(lx + 1.0, y_high + reach, lz + 1.0)))
    sim.readGeometry(tagged_geo)
    if sim.getNumParticles() != n:
        raise RuntimeError(f"ESyS read {sim.getNumParticles()} particles from {tagged_geo}, the file has {n}")
    if mass_mode == "density":
        sim.setParticleDensity(0, 0, rho)
    sim.createWall(name="bottom", posn=Vec3(0, y_low, 0), normal=Vec3(0, 1, 0))
    sim.createWall(name="top", posn=Vec3(0, y_high, 0), normal=Vec3(0, -1, 0))
    sim.createInteractionGroup(NRotBondPrms(name="pp_bonds", normalK=normal_k, breakDistance=p["break_distance"],
                                            tag=0, scaling=scaling))
    sim.createInteractionGroup(NRotFrictionPrms(name="pp_friction", normalK=normal_k, dynamicMu=p["friction"],
                                                shearK=shear_k, scaling=True))
    sim.createExclusion(interactionName1="pp_bonds", interactionName2="pp_friction")
    sim.createInteractionGroup(NRotBondedWallPrms(name="bottom_glue", wallName="bottom", normalK=glue, particleTag=1))
    sim.createInteractionGroup(NRotBondedWallPrms(name="top_glue", wallName="top", normalK=glue, particleTag=2))
    if p["viscosity"] > 0:
        sim.createInteractionGroup(LinDampingPrms(name="damping", viscosity=p["viscosity"], maxIterations=100))
    fields = field_sums(sim, scratch, record_every, max_steps, FIELDS)
    bond_list = BondList(sim, scratch, "pp_bonds", record_every, max_steps)
    walls = Platens(sim, "bottom", "top", speed, p["ramp_time_s"], dt, axis=1, moving={"bottom": -1.0, "top": 1.0})

    row_of = {int(i): k for k, i in enumerate(ids)}
    bond_index = {(int(min(a, b)), int(max(a, b))): k for k, (a, b) in enumerate(bonds)}
    break_time = np.full(len(bonds), -1.0)
    break_strain = np.full(len(bonds), np.nan)
    area = lx * lz
    clamp_mass = float(masses[tags > 0].sum())  # both clamps
    yb0, yt0 = walls.z()
    state = {"alive": set(bond_index), "connected": True, "W": 0.0, "last": None}
    rows = []

    def sample(step):
        yb, yt = walls.z()
        fb, ft = walls.forces_z()
        strain = ((yt - yt0) - (yb - yb0)) / ly
        if state["last"] is not None:  # work of the walls on the plate: trapezoid between records
            yb_, yt_, fb_, ft_ = state["last"]
            state["W"] += 0.5 * (fb + fb_) * (yb - yb_) + 0.5 * (ft + ft_) * (yt - yt_)
        state["last"] = (yb, yt, fb, ft)
        lost = 0
        intact = bond_list.take()
        if intact is not None:
            now = {tuple(sorted((row_of[a], row_of[b]))) for a, b in intact}
            gone = state["alive"] - now
            for pair in gone:
                break_time[bond_index[pair]], break_strain[bond_index[pair]] = step * dt, strain
            state["alive"] -= gone
            lost = len(gone)
            if gone:
                state["connected"] = clamps_connected(bottom, top, state["alive"])
        t = step * dt
        v_wall = speed * min(1.0, t / p["ramp_time_s"]) if p["ramp_time_s"] > 0 else speed
        a_wall = speed / p["ramp_time_s"] if 0 < t < p["ramp_time_s"] else 0.0
        raw = 0.5 * (ft - fb) / area
        # the plate's force on the clamps (the YADE scene's stress): the glue's force minus what accelerates and
        # drags the clamp particles themselves, which follow their walls (a, v of the walls' ramp)
        clamp_share = 0.5 * clamp_mass * (a_wall + p["viscosity"] * v_wall) / area
        row = {"step": step, "time": t, "strain": strain, "stress": (raw - clamp_share) * units.stress_Pa,
               "stress_walls": raw * units.stress_Pa, "bonds_broken": lost,
               "connected": 1.0 if state["connected"] else 0.0, "W_external": state["W"] * units.energy_J,
               "bonds_intact_master": len(state["alive"])}
        rows.append(row)
        return row

    split = SplitStop(p["tail_fraction"], p["zero_stress_fraction"], p["zero_stress_strain"])
    calibration_drop = PeakDrop(p["calibration_drop_fraction"])
    log(f"ESyS stretching {p['model']}: {n} particles, {len(bonds)} bonds, clamps {len(bottom)}+{len(top)}, "
        f"dt={dt:.3e} s ({timestep['dt_limited_by']}), v={p['velocity']:.3e} m/s each clamp, record every "
        f"{record_every} steps, bond scaling {scaling}, mass {mass_mode}, {workers} worker(s); {units.describe()}")

    def stop(row):
        why = split.check(row)
        if why is None and row["strain"] >= p["strain_cap"]:
            why = f"strain cap {p['strain_cap']}"
        if why is None and p["calibration"]:
            drop = calibration_drop.check(row["stress"])
            if drop and row["bonds_intact_master"] < 0.99 * len(bonds):
                why = "calibration " + drop
        return why

    reason, status, step, loop_seconds = step_until(sim, walls, max_steps, record_every, sample,
                                                    ("strain", "stress"), "stress or strain", stop)
    final = {q.getId(): q.getPosn() for q in sim.getParticleList()}
    session.exit()  # the workers flush the field savers; no sim.* call after this

    lengths = fill_fields(rows, fields, FIELDS, units.energy_J)
    record = Record(["step", "time", "strain", "stress", "stress_walls", "Ek_linear", "E_bonds", "bonds_intact", "bonds_broken",
                     "connected", "W_external", "E_drag", "bonds_intact_master"])
    e_drag, last = 0.0, None
    for row in rows:  # drag dissipation: power 2 viscosity Ek, trapezoid in time (as the YADE scene)
        power = 2.0 * p["viscosity"] * row["Ek_linear"]
        if last is not None:
            e_drag += 0.5 * (power + last[1]) * (row["time"] - last[0])
        last = (row["time"], power)
        row["E_drag"] = e_drag
        record.add(**row)
    nan3 = (math.nan, math.nan, math.nan)
    wave_speed_bond = math.sqrt(p["normalK_Pa"] / p["density"])
    record.write(args.out, provenance(p, timestep, workers, {
        **run_attributes("stretching", status, reason, step, wall_start, loop_seconds, n, len(bonds), args.packing,
                         geo, packing),
        "run_seconds": loop_seconds,
        "cpu_seconds": loop_seconds,  # the master's stepping loop (the workers' CPU is not measured separately)
        "record_every": record_every,
        "bonds_from": f"pairs with gap < {tolerance} (model units)" if tolerance is not None else "the .geo",
        "clamp_bottom": len(bottom),
        "clamp_top": len(top),
        "plate_dims": [lx * L, ly * L, lz * L],
        "area": area * L ** 2,
        "length": ly * L,
        "stretch_axis": "y",
        "velocity_each_clamp": p["velocity"],
        "wave_speed_bond": wave_speed_bond,
        "velocity_over_c_bond": p["velocity"] / wave_speed_bond,
        "clamp_drag_stress": p["viscosity"] * 0.5 * clamp_mass * speed / area * units.stress_Pa,  # each clamp: half the mass
        "split_strain": split.split_strain if split.split_strain is not None else float("nan"),
        "split_time": split.split_time if split.split_time is not None else float("nan"),
        "split_how": split.how or "",
        "rotations": 0,
        "esys_bond_scaling": int(scaling),
        "esys_mass": mass_mode,
        "units": units.describe(),
        "length_unit_m": L,
        "field_saver_rows": lengths,
        "stress_rule": "getWallForce is the force of a wall on its glued clamp (top +y, bottom -y in tension): "
                       "stress_walls = (F_top - F_bottom)/2 / (lx lz); stress = stress_walls - M_clamps (a + "
                       "viscosity v)/2 / (lx lz), the plate's force on the clamps as the YADE scene's (its clamps are "
                       "kinematic: their own inertia and drag are not in its stress), a and v of the walls' ramp",
        "laws": "NRotBondPrms bonds k = normalK (R1+R2)/4 (scaling) or normalK, NRotFrictionPrms contacts "
                "(scaling), NRotBondedWallPrms clamps k = factor normalK pi R, LinDampingPrms on every particle",
    }), extra_datasets={
        "radii": radii * L,
        "positions_initial": pos * L,
        "positions_final": np.array([list(final.get(int(i), nan3)) for i in ids]) * L,
        "clamp": np.where(tags == 1, -1, np.where(tags == 2, 1, 0)),
        "bonds": bonds,
        "bond_break_time": break_time,
        "bond_break_strain": break_strain,
    })
    shutil.rmtree(scratch, ignore_errors=True)
    log(f"done: {reason}; {step} steps in {loop_seconds:.1f} s; {int(np.sum(break_time >= 0))} bonds broken; "
        f"record {args.out}")


if __name__ == "__main__":
    run_guarded(main)
