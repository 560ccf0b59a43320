"""Brazilian disc test in ESyS-Particle 2.3.5: the YADE scene (yade_scripts/brazilian.py) in the study's own engine,
written as the study's Section 4.3 scene (Table 8: BrittleBeamPrms, FrictionPrms, NRotElasticWallPrms plates,
Lin/RotDampingPrms).

    python3 esys_scripts/launch.py --workers W esys_scripts/brazilian.py \
        --packing P.h5 --params RUN.json --out R.h5

The disc is the GenGeo packing of the YADE run (axis z, radius R, thickness t): its .geo (model units, bonds
included) is read by sim.readGeometry. It is loaded along y between two walls (the plates) just touching the
outermost spheres: the lower fixed, the upper moving down at v = velocity_over_c sqrt(E/rho), ramped linearly
over ramp_transits P-wave transits of the diameter. The run parameters are the YADE rule's JSON (SI) plus
`esys_workers`, `esys_viscosity`, `esys_static_mu`:
- BrittleBeamPrms(youngsModulus = E L^2, poissonsRatio, cohesion = C L^2, tanAngle) on GenGeo's bonds;
- FrictionPrms(youngsModulus, poissonsRatio, dynamicMu = friction, staticMu = esys_static_mu) between unbonded
  particles (excluded between bonded pairs);
- NRotElasticWallPrms(normalK = plate_young_factor x E L^2) on both plates: Table 8's normalK 1e6 = 10 x its
  youngsModulus 1e5 (ESyS's contact k = pi R normalK, Model/EWallInteraction.hpp); `esys_plate_normalK_factor`
  replaces plate_young_factor there if given (diagnostic runs);
- LinDampingPrms and RotDampingPrms(viscosity = esys_viscosity, maxIterations 50): Table 8's 0.002;
- density rho L^4.
Stop as the YADE scene: the load on the upper plate below stop_drop_fraction of its peak after the ramp (the
disc has split), at the displacement cap (displacement_cap x D) or at max_steps; records every
transit/records_per_transit. dt = dt_fraction x min(Eq. 21, P-wave, network bound with ESyS's beam constants).

Series (SI), the YADE record's: displacement (upper plate travel, getWallPosition), load (-getWallForce of the
upper plate along y: the particles push it up), load_lower (getWallForce of the lower plate), bonds_broken
(bonds_initial - the bonds' `count` field), Ek_linear, Ek_rotational (particle field savers), E_bond (sum of
the bonds' e_pot_normal, _shear, _bend, _twist field savers; each also as its own column), E_contact
(potential_energy of the friction group), E_plate (0.5 k pen^2 of the plate contacts from the positions of
the particles near the plates and ESyS's wall law; `plate_force_check` compares its k pen sum with
getWallForce), W_external (work of the upper plate, trapezoid between records), Gamma = W - (Ekin + Epot).
E_damping, E_friction, E_released are NaN (ESyS gives no such series). Datasets as the YADE record: breaks
(step, displacement, bond position x, y, z relative to the disc centre, from the bonds' RAW_WITH_ID saves
at every record), final_positions, radii, broken_per_particle.
"""
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import numpy as np  # noqa: E402

from esys_dem import (BEAM_FIELDS, BondList, PeakDrop, Platens, Record, beam_material,  # noqa: E402
                      beam_time_step, brittle_beam_groups, field_sums, fill_fields, gengeo_scene, log,
                      provenance, run_attributes, run_guarded, scene_arguments, step_until, wall_contact_energy)

SERIES = ["step", "time", "displacement", "load", "load_lower", "bonds_broken", "Ek_linear", "Ek_rotational",
          "E_bond", "E_contact", "E_plate", "W_external", "Gamma", "E_damping", "E_friction", "E_released",
          "E_normal", "E_shear", "E_bending", "E_twisting", "plate_force_check"]
NOT_GIVEN = ["E_damping", "E_friction", "E_released"]  # NaN: ESyS has no such series (module doc)



def main(session):
    from esys.lsm import NRotElasticWallPrms
    from esys.lsm.util import BoundingBox, Vec3
    args, p = scene_arguments(__doc__.split("\n")[0])
    wall_start = time.time()
    packing, units, geo, (pos, radii, ids, bonds) = gengeo_scene(args.packing, shape="cylinder")
    L = units.length_m
    disc_radius, thickness = packing["dims"][0] / L, packing["dims"][1] / L
    diameter = 2.0 * disc_radius
    centre = np.array([0.0, 0.0, 0.5 * thickness])  # GenGeo cylinder: axis z, base at z = 0 (as make_packing)
    y_low, y_high = float((pos[:, 1] - radii).min()), float((pos[:, 1] + radii).max())
    rmin, rmax = float(radii.min()), float(radii.max())

    E, C, rho = beam_material(p, L)
    nu, tan_angle = p["poisson"], p["tan_angle"]
    # Table 8's normalK/youngsModulus (= plate_young_factor, 10); esys_plate_normalK_factor overrides it (a diagnostic:
    # 1.82/pi = 0.58 gives the YADE plates' contact stiffness 1.82 E r)
    plate_factor = p.get("esys_plate_normalK_factor") or p["plate_young_factor"]
    plate_k = plate_factor * E
    dt, timestep = beam_time_step(p, pos, radii, bonds, L)
    wave_speed = math.sqrt(E / rho)
    speed = p["velocity_over_c"] * wave_speed
    transit = diameter / wave_speed
    ramp_time = p["ramp_transits"] * transit
    record_every = max(1, int(round(transit / dt / p["records_per_transit"])))
    max_steps = int(p["max_steps"])
    workers = int(p.get("esys_workers", 1))

    sim = session.start(workers, [1, workers, 1])  # two workers split the disc across the loading axis
    sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * rmax, verletDist=0.2 * rmin)
    sim.setNumTimeSteps(max_steps)
    sim.setTimeStepSize(dt)
    margin = 0.5 * disc_radius + 2 * rmax
    sim.setSpatialDomain(BoundingBox(Vec3(-disc_radius - margin, y_low - 2 * rmax, -margin),
                                     Vec3(disc_radius + margin, y_high + 2 * rmax, thickness + margin)))
    sim.readGeometry(geo)
    if sim.getNumParticles() != len(radii):
        raise RuntimeError(f"ESyS read {sim.getNumParticles()} particles from {geo}, the file has {len(radii)}")
    sim.setParticleDensity(0, 0, rho)  # mask 0: every tag (the .geo's particles have unit model density otherwise)
    sim.createWall(name="bottom", posn=Vec3(0, y_low, 0), normal=Vec3(0, 1, 0))
    sim.createWall(name="top", posn=Vec3(0, y_high, 0), normal=Vec3(0, -1, 0))
    brittle_beam_groups(sim, E, nu, C, tan_angle, p["friction"], p["esys_static_mu"], p["esys_viscosity"])
    for wall in ("bottom", "top"):
        sim.createInteractionGroup(NRotElasticWallPrms(name=wall + "_repel", wallName=wall, normalK=plate_k))
    scratch = args.out + ".fields"
    fields = field_sums(sim, scratch, record_every, max_steps, BEAM_FIELDS)
    bond_list = BondList(sim, scratch, "pp_bonds", record_every, max_steps)
    platens = Platens(sim, "bottom", "top", speed, ramp_time, dt, axis=1, moving={"top": -1.0})

    radius_of = {int(i): float(r) for i, r in zip(ids, radii)}
    row_of = {int(i): k for k, i in enumerate(ids)}
    reach = 3.0 * rmax + p["displacement_cap"] * diameter  # particles that can touch a plate before the cap
    near_bottom = [int(ids[k]) for k in np.nonzero(pos[:, 1] - radii < y_low + reach)[0]]
    near_top = [int(ids[k]) for k in np.nonzero(pos[:, 1] + radii > y_high - reach)[0]]
    track = {"intact": None, "breaks": [], "broken_per_particle": np.zeros(len(radii), dtype=int)}
    rows, work = [], {"W": 0.0, "last": None}

    def sample(step):
        yb, yt = platens.z()
        fb, ft = platens.forces_z()
        load, load_lower = -ft, fb
        displacement = y_high - yt
        if work["last"] is not None:
            d0, p0 = work["last"]
            work["W"] += 0.5 * (load + p0) * (displacement - d0)
        work["last"] = (displacement, load)
        e_bottom, f_bottom = wall_contact_energy(sim, near_bottom, radius_of, 1, yb, 1.0, plate_k)
        e_top, f_top = wall_contact_energy(sim, near_top, radius_of, 1, yt, -1.0, plate_k)
        intact = bond_list.take()
        if intact is not None:
            if track["intact"] is not None:
                for a, b in sorted(set(track["intact"]) - set(intact)):
                    x = np.array(track["intact"][(a, b)]) - centre  # its position at the last record it was intact
                    track["breaks"].append([step, displacement * L, *(x * L)])
                    track["broken_per_particle"][row_of[a]] += 1
                    track["broken_per_particle"][row_of[b]] += 1
            track["intact"] = intact
        row = {"step": step, "time": step * dt, "displacement": displacement * L, "load": load,
               "load_lower": load_lower, "E_plate": (e_bottom + e_top) * units.energy_J,
               "W_external": work["W"] * units.energy_J,
               "plate_force_check": (f_top / load - 1.0) if abs(load) > 0 else float("nan")}
        rows.append(row)
        return row

    strength = PeakDrop(p["stop_drop_fraction"])
    ramp_displacement = 0.5 * speed * ramp_time
    cap = p["displacement_cap"] * diameter
    log(f"ESyS brazilian {p['run_id']}: {len(radii)} particles, {len(bonds)} bonds, D={diameter * L:.4g} m, "
        f"t={thickness * L:.4g} m, dt={dt:.3e} s ({timestep['dt_limited_by']}), v={speed * L:.3e} m/s "
        f"(v/c={p['velocity_over_c']}), record every {record_every} steps, {workers} worker(s); {units.describe()}")

    def stop(row):
        failed = strength.check(row["load"]) if row["displacement"] > ramp_displacement * L else None
        if failed:
            return failed
        return f"displacement cap {p['displacement_cap']} D" if row["displacement"] >= cap * L else None

    reason, status, step, loop_seconds = step_until(sim, platens, max_steps, record_every, sample,
                                                    ("displacement", "load", "load_lower"), "load or displacement",
                                                    stop)
    final = {q.getId(): q.getPosn() for q in sim.getParticleList()}
    session.exit()  # the workers flush the field savers; no sim.* call after this

    lengths = fill_fields(rows, fields, BEAM_FIELDS, units.energy_J, NOT_GIVEN)
    record = Record(SERIES + ["bonds_intact", "E_contacts"])
    bonds_initial = len(bonds)
    for row in rows:
        row["E_bond"] = row["E_normal"] + row["E_shear"] + row["E_bending"] + row["E_twisting"]
        row["E_contact"] = row["E_contacts"]
        row["bonds_broken"] = bonds_initial - row["bonds_intact"]
        row["Gamma"] = row["W_external"] - (row["Ek_linear"] + row["Ek_rotational"] + row["E_bond"]
                                            + row["E_contact"] + row["E_plate"])
        record.add(**row)
    nan3 = (math.nan, math.nan, math.nan)
    final_positions = (np.array([list(final.get(int(i), nan3)) for i in ids]) - centre) * L
    record.write(args.out, provenance(p, timestep, workers, {
        **run_attributes("brazilian", status, reason, step, wall_start, loop_seconds, len(radii), bonds_initial,
                         args.packing, geo, packing),
        "disc_diameter": diameter * L,
        "disc_thickness": thickness * L,
        "disc_extent_y": (y_high - y_low) * L,
        "rmin": rmin * L,
        "rmax": rmax * L,
        "wave_speed": wave_speed * L,
        "plate_speed": speed * L,
        "velocity_over_c": p["velocity_over_c"],
        "wave_transit_time": transit,
        "ramp_time": ramp_time,
        "record_every": record_every,
        "plate_normalK_model": plate_k,
        "plate_normalK_factor": plate_factor,
        "units": units.describe(),
        "length_unit_m": L,
        "series_not_given": NOT_GIVEN,
        "field_saver_rows": lengths,
        "load_rule": "load = -getWallForce(top)_y (the particles push the upper plate up), load_lower = "
                     "getWallForce(bottom)_y; plate_force_check = (sum of k pen over the upper plate's contacts "
                     "from positions) / load - 1",
        "laws": "BrittleBeamPrms bonds (ESyS 2.3.5, meanR_scaling), FrictionPrms contacts kn = pi E (R1+R2)/4, "
                "NRotElasticWallPrms plates k = pi R normalK (normalK = plate_young_factor E), Lin/RotDampingPrms",
    }), extra_datasets={
        "breaks": np.array(track["breaks"], dtype=float).reshape(-1, 5),
        "final_positions": final_positions,
        "radii": radii * L,
        "broken_per_particle": track["broken_per_particle"],
    })
    shutil.rmtree(scratch, ignore_errors=True)
    log(f"done: {reason}; {step} steps in {loop_seconds:.1f} s; {len(track['breaks'])} bonds broken; "
        f"record {args.out}")


if __name__ == "__main__":
    run_guarded(main)
