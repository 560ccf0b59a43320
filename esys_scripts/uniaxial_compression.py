"""Uniaxial compression in ESyS-Particle 2.3.5: the YADE scene (yade_scripts/uniaxial_compression.py) in the
study's own engine, written as the study's Section 4.2 scene (BrittleBeamPrms, FrictionPrms, NRotElasticWallPrms,
Lin/RotDampingPrms).

    python3 esys_scripts/launch.py --workers W esys_scripts/uniaxial_compression.py \
        --packing P.h5 --params RUN.json --out R.h5

The packing is the GenGeo packing of the YADE run: its .geo (model units, bonds included) is read by
sim.readGeometry; the .h5 beside it gives the cylinder's radius and the length unit. The run parameters are
the YADE rule's JSON (SI) plus `esys_workers`, `esys_viscosity` and `esys_static_mu`:
- BrittleBeamPrms(youngsModulus = E L^2, poissonsRatio = nu, cohesion = C L^2, tanAngle = tan phi, tag 0) on
  GenGeo's bonds (ESyS's defaults meanR_scaling, beta1 = beta2 = truncated = 1);
- FrictionPrms(youngsModulus = E L^2, poissonsRatio = nu, dynamicMu = friction, staticMu = esys_static_mu) for
  unbonded contacts (excluded between bonded pairs, as the study);
- NRotElasticWallPrms(normalK = E L^2) on both platens: the study's "normalK = youngsModulus";
- LinDampingPrms and RotDampingPrms(viscosity = esys_viscosity, 1/s, maxIterations 50): the study's 0.002;
- density rho L^4 (sim.setParticleDensity; the .geo gives unit model density).
Loading as the YADE scene: each platen at v = (v/c) sqrt(E/rho) with v/c = min(velocity_over_c,
velocity_per_strength C/E), ramped linearly over ramp_transits P-wave transits; records every
transit/records_per_transit; stop at failure (stress below stop_drop_fraction of its peak after the ramp),
at strain_cap or at max_steps. dt = dt_fraction x min(Eq. 21, P-wave, the bonded network's Gershgorin bound
with ESyS's beam constants). Stress = (F_bottom - F_top)/2 / (pi R^2): the mean of the two platens' forces
over the nominal cross-section, as the YADE scene.

Series (SI): as the YADE record. From ESyS's field savers (SUM every record): bonds_intact (count),
E_normal, E_shear, E_bending, E_twisting (e_pot_normal, _shear, _bend, _twist of the bonds), E_contacts
(potential_energy of the friction contacts), Ek_linear, Ek_rotational (e_kin_linear, e_kin_rot). From the
master between steps: strains (wall positions; gauge and mantle particles by sim.getParticleList(idList)),
stress (getWallForce), W_external (platen work, trapezoid between records). ESyS gives no damping,
wall-contact or released-bond energy series: E_damping, E_walls, E_released are NaN; E_friction is NaN
(ESyS's dissipated_energy is per step, not the cumulative YADE term); E_gravity is 0 (no gravity).
"""
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import numpy as np  # noqa: E402

from esys_dem import (BEAM_FIELDS, PeakDrop, Platens, Record, beam_material,  # noqa: E402
                      beam_time_step, brittle_beam_groups, field_sums, fill_fields, gengeo_scene, log,
                      provenance, run_attributes, run_guarded, scene_arguments, step_until)

SERIES = ["step", "time", "strain_axial", "strain_axial_gauge", "strain_diametral", "stress_axial",
          "bonds_intact", "E_normal", "E_shear", "E_bending", "E_twisting", "E_contacts", "Ek_linear",
          "Ek_rotational", "W_external", "E_damping", "E_friction", "E_walls", "E_released", "E_gravity"]
NOT_GIVEN = ["E_damping", "E_friction", "E_walls", "E_released"]  # NaN: ESyS has no such series (module doc)
FIELDS = BEAM_FIELDS  # record column: (interaction group or None for particles, ESyS field name)



def gauge_zones(z0, xy_radius, z_low, height, rmax, radius):
    """Row indices of the YADE scene's gauge layers (within rmax of 1/4 and 3/4 height) and of its mantle
    particles (middle half, centre beyond radius - 2 rmax)."""
    rel = z0 - z_low
    lower = np.nonzero(np.abs(rel - height / 4) < rmax)[0]
    upper = np.nonzero(np.abs(rel - 3 * height / 4) < rmax)[0]
    mantle = np.nonzero((rel > height / 4) & (rel < 3 * height / 4) & (xy_radius > radius - 2 * rmax))[0]
    return lower, upper, mantle


def main(session):
    from esys.lsm import NRotElasticWallPrms
    from esys.lsm.util import BoundingBox, Vec3
    args, p = scene_arguments(__doc__.split("\n")[0])
    wall_start = time.time()
    packing, units, geo, (pos, radii, ids, bonds) = gengeo_scene(args.packing)
    L = units.length_m
    radius = packing["dims"][0] / L
    z_low, z_high = float((pos[:, 2] - radii).min()), float((pos[:, 2] + radii).max())
    height = z_high - z_low
    rmin, rmax = float(radii.min()), float(radii.max())

    E, C, rho = beam_material(p, L)      # model stress and density units
    nu, tan_angle = p["poisson"], p["tan_angle"]
    dt, timestep = beam_time_step(p, pos, radii, bonds, L)

    wave_speed = math.sqrt(E / rho)      # model velocity units (mm/s)
    velocity_over_c = min(p["velocity_over_c"], p["velocity_per_strength"] * p["cohesion_Pa"] / p["young_Pa"])
    speed = velocity_over_c * wave_speed
    transit = height / wave_speed
    record_every = max(1, int(round(transit / dt / p["records_per_transit"])))
    ramp_time = p["ramp_transits"] * transit
    max_steps = int(p["max_steps"])
    workers = int(p.get("esys_workers", 1))

    sim = session.start(workers)
    sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * rmax, verletDist=0.2 * rmin)
    sim.setNumTimeSteps(max_steps)
    sim.setTimeStepSize(dt)
    margin = 0.5 * radius + 2 * rmax  # room for the bulging and broken sample
    sim.setSpatialDomain(BoundingBox(Vec3(-radius - margin, -radius - margin, z_low - 2 * rmax),
                                     Vec3(radius + margin, radius + margin, z_high + 2 * rmax)))
    sim.readGeometry(geo)
    if sim.getNumParticles() != len(radii):
        raise RuntimeError(f"ESyS read {sim.getNumParticles()} particles from {geo}, the file has {len(radii)}")
    sim.setParticleDensity(0, 0, rho)  # mask 0: every tag (the .geo's particles have unit model density otherwise)
    sim.createWall(name="bottom", posn=Vec3(0, 0, z_low), normal=Vec3(0, 0, 1))
    sim.createWall(name="top", posn=Vec3(0, 0, z_high), normal=Vec3(0, 0, -1))
    brittle_beam_groups(sim, E, nu, C, tan_angle, p["friction"], p["esys_static_mu"], p["esys_viscosity"])
    for wall in ("bottom", "top"):
        sim.createInteractionGroup(NRotElasticWallPrms(name=wall + "_repel", wallName=wall, normalK=E))
    scratch = args.out + ".fields"
    fields = field_sums(sim, scratch, record_every, max_steps, FIELDS)
    platens = Platens(sim, "bottom", "top", speed, ramp_time, dt)

    xy = np.hypot(pos[:, 0], pos[:, 1])
    lower, upper, mantle = gauge_zones(pos[:, 2], xy, z_low, height, rmax, radius)
    watched = sorted(set(lower) | set(upper) | set(mantle))
    watched_ids = [int(ids[k]) for k in watched]
    slot = {k: n for n, k in enumerate(watched)}
    area = math.pi * radius ** 2

    def positions():
        got = {q.getId(): q.getPosn() for q in sim.getParticleList(idList=watched_ids)}
        nan = (math.nan, math.nan, math.nan)  # a particle that left ESyS's spatial domain is no longer listed
        return np.array([[v for v in got.get(i, nan)] for i in watched_ids])

    def mean_z(xyz, rows):
        return float(np.nanmean([xyz[slot[k], 2] for k in rows]))

    xyz0 = positions()
    gauge0 = mean_z(xyz0, upper) - mean_z(xyz0, lower)
    rho0 = np.array([math.hypot(*xyz0[slot[k], :2]) for k in mantle])
    rows, work = [], {"W": 0.0, "last": None}

    def sample(step):
        xyz = positions()
        zb, zt = platens.z()
        fb, ft = platens.forces_z()
        gap = zt - zb
        if work["last"] is not None:  # work of the platens on the sample: trapezoid between records
            (zb0, zt0, fb0, ft0) = work["last"]
            work["W"] += 0.5 * (fb + fb0) * (zb - zb0) + 0.5 * (ft + ft0) * (zt - zt0)
        work["last"] = (zb, zt, fb, ft)
        rho_now = np.array([math.hypot(*xyz[slot[k], :2]) for k in mantle])
        row = {"step": step, "time": step * dt, "strain_axial": 1.0 - gap / height,
               "strain_axial_gauge": 1.0 - (mean_z(xyz, upper) - mean_z(xyz, lower)) / gauge0,
               "strain_diametral": float(np.nanmean(rho_now / rho0)) - 1.0,
               "particles_listed": int(np.isfinite(xyz[:, 0]).sum()),
               "stress_axial": 0.5 * (fb - ft) / area * units.stress_Pa,
               "stress_bottom_minus_top": (fb - ft) / area * units.stress_Pa,
               "W_external": work["W"] * units.energy_J}
        rows.append(row)
        return row

    strength = PeakDrop(p["stop_drop_fraction"])
    ramp_strain = 2 * speed * ramp_time / height
    log(f"ESyS uniaxial compression: {len(radii)} particles, {len(bonds)} bonds, dt={dt:.3e} s "
        f"({timestep['dt_limited_by']}), v={speed * L:.3e} m/s (v/c={velocity_over_c:.3g}), "
        f"record every {record_every} steps, {workers} worker(s); {units.describe()}")

    def stop(row):
        failed = strength.check(row["stress_axial"]) if row["strain_axial"] > ramp_strain else None
        if failed:
            return failed
        return f"strain cap {p['strain_cap']}" if row["strain_axial"] >= p["strain_cap"] else None

    reason, status, step, loop_seconds = step_until(sim, platens, max_steps, record_every, sample, None,
                                                    "stress or strain", stop)
    session.exit()  # the workers flush the field savers; no sim.* call after this

    record = Record(SERIES + ["stress_bottom_minus_top", "particles_listed"])
    lengths = fill_fields(rows, fields, FIELDS, units.energy_J, NOT_GIVEN)
    for row in rows:
        row["E_gravity"] = 0.0
        record.add(**row)
    stress = record.column("stress_axial")
    peak_time = record.column("time")[int(np.argmax(stress))]
    record.write(args.out, provenance(p, timestep, workers, {
        **run_attributes("uniaxial_compression", status, reason, step, wall_start, loop_seconds, len(radii),
                         len(bonds), args.packing, geo, packing),
        "sample_radius": radius * L,
        "sample_height": height * L,
        "wave_speed": wave_speed * L,
        "platen_speed": speed * L,
        "velocity_over_c": velocity_over_c,
        "record_every": record_every,
        "wave_transit_time": transit,
        "wave_transits_to_peak": peak_time / transit,
        "ramp_time": ramp_time,
        "units": units.describe(),
        "length_unit_m": L,
        "series_not_given": NOT_GIVEN,
        "field_saver_rows": lengths,
        "stress_rule": "getWallForce is the force of a wall on the particles (bottom +z, top -z in compression): "
                       "stress_axial = (F_bottom - F_top)/2 / (pi R^2), the mean of the two platens as the YADE "
                       "scene; stress_bottom_minus_top = (F_bottom - F_top)/(pi R^2), the ESyS tutorial's "
                       "two walls' forces over one area (twice stress_axial)",
        "laws": "BrittleBeamPrms bonds (ESyS 2.3.5, meanR_scaling), FrictionPrms contacts kn = pi E (R1+R2)/4, "
                "NRotElasticWallPrms k = pi R normalK, Lin/RotDampingPrms",
    }))
    shutil.rmtree(scratch, ignore_errors=True)
    log(f"done: {reason}; {step} steps in {loop_seconds:.1f} s; record {args.out}")


if __name__ == "__main__":
    run_guarded(main)
