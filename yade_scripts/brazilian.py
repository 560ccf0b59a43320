"""Brazilian disc test: a bonded disc split between two rigid plates (study Section 4.3, Table 8).

    yade -n -j1 -x yade_scripts/brazilian.py --packing P.h5 --params RUN.json --out R.h5

The disc is a short cylinder packing (axis z, radius R, thickness t). It is loaded diametrically
along y between two frictionless rigid plates (YADE walls): the lower one fixed, the upper one moving
down at v = velocity_over_c * sqrt(E/rho), ramped over `ramp_transits` P-wave transits of the
diameter. No gravity. The run stops when the load on the upper plate has fallen below
`stop_drop_fraction` of its peak (after the ramp), at the displacement cap (`displacement_cap` x D),
or when the watchdog sees a numerical blow-up.

Recorded per interval (what the Brazilian tables use): plate displacement, load on the upper plate
(and on the lower one, for the quasi-static check), broken bonds, kinetic energy (linear, rotational),
elastic energy in intact bonds, in frictional particle contacts and in plate contacts, the work W of
the load and Gamma = W - (Ekin + Epot). Per break: step, displacement and the bond's midpoint
relative to the disc centre (for the nucleation site). At the end: particle positions and broken-bond
counts per particle (for the picture of the broken disc).
"""
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.bonding import bonded_network, is_bond  # noqa: E402
from dem.checkpoint import Checkpoint  # noqa: E402
from dem.cli import parse_args  # noqa: E402
from dem.energies import WallWork, energy_balance, kinetic_energies, wall_contact_energy  # noqa: E402
from dem.engines import add_python_engine, cohesive_engines  # noqa: E402
from dem.esys_model import (contact_young, fix_wall_contacts, preset_wall_contacts, wall_k_per_radius,  # noqa: E402
                            wall_young)
from dem.loading import VelocityRamp  # noqa: E402
from dem.log import Progress, log  # noqa: E402
from dem.materials import cohesive_material, wall_material  # noqa: E402
from dem.packing_input import load_packing, packer_bond_pairs  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.run_loop import install_signal_handlers, run_until  # noqa: E402
from dem.stops import PeakDrop  # noqa: E402
from dem.time_step import apply_network_bound, choose_time_step, describe_time_step  # noqa: E402
from dem.watchdog import Watchdog  # noqa: E402


args, p = parse_args(extra=["packing"])
install_signal_handlers()
wall_start = time.time()
centres, radii, packing = load_packing(args.packing)
if packing["shape"] != "cylinder":
    raise SystemExit(f"the Brazilian disc needs a cylinder packing, got {packing['shape']}")
disc_radius, thickness = packing["dims"]          # nominal disc: the container the packing grew in
diameter = 2.0 * disc_radius
centre = np.array([0.0, 0.0, 0.5 * thickness])    # make_packing: axis z, base at z = 0
# Plates just touching the outermost spheres along y (the loading axis).
y_low, y_high = (centres[:, 1] - radii).min(), (centres[:, 1] + radii).max()
E, nu, rho = p["young_Pa"], p["poisson"], p["density"]
timestep = choose_time_step(rho, E, radii.min(), radii.max(), p["dt_fraction"], p["allow_dt_above_bound"])
O.dt = timestep["dt"]

# --- scene: bonded disc between two frictionless plates ------------------------------------------
# engine_model esys: contacts as ESyS's; its plate contacts k = pi R normalK (normalK = plate_young_factor x E)
# are preset for the particles the plates can reach before the displacement cap (dem.esys_model)
model = p["engine_model"]
plate_normal_k = p["plate_young_factor"] * E
particle_young = contact_young(E, model)
plate_young, plate_exact = wall_young(plate_normal_k, particle_young, model, fallback=plate_normal_k)
bonded = O.materials.append(cohesive_material(particle_young, nu, rho, p["friction"]))
plates = O.materials.append(wall_material(plate_young, label="plates"))
for c, r in zip(centres, radii):
    O.bodies.append(utils.sphere(tuple(c), float(r), material=bonded))
n_particles = len(radii)
bottom = O.bodies.append(utils.wall((0, y_low, 0), axis=1, sense=1, material=plates))
top = O.bodies.append(utils.wall((0, y_high, 0), axis=1, sense=-1, material=plates))
O.engines = cohesive_engines(p["bond_detection_factor"], p["damping"],
                                 extra_bound=[Bo1_Wall_Aabb()], extra_geom=[Ig2_Wall_Sphere_ScGeom()])
O.trackEnergy = True
bonds_initial, book, rule = bonded_network(p, E, nu, p["cohesion_Pa"], p["tan_angle"], p["friction"],
                                           packer_bond_pairs(args.packing, range(n_particles)))
preset = 0
if model == "esys" and not plate_exact:
    reach = p["displacement_cap"] * diameter + 2.0 * radii.max()
    preset = (preset_wall_contacts(bottom, [k for k in range(n_particles) if centres[k, 1] - radii[k] < y_low + reach],
                                   plate_normal_k)
              + preset_wall_contacts(top, [k for k in range(n_particles) if centres[k, 1] + radii[k] > y_high - reach],
                                     plate_normal_k))
plate_contacts_fixed = {"count": 0}
timestep = apply_network_bound(timestep, wall_k_per_radius=wall_k_per_radius(plate_young, particle_young,
                                                                             plate_normal_k, model))

wave_speed = math.sqrt(E / rho)
speed = p["velocity_over_c"] * wave_speed
transit = diameter / wave_speed
ramp_time = p["ramp_transits"] * transit
ramp = VelocityRamp([(top, (0, -speed, 0))], ramp_time)
add_python_engine("ramp", ramp, "apply", 10)
ramp.apply()
record_every = max(1, int(round(transit / O.dt / p["records_per_transit"])))

# --- what is measured -----------------------------------------------------------------------------
# Bonds intact at the last record; per break: step, displacement, bond midpoint relative to the centre.
track = {"intact": {(i.id1, i.id2) for i in O.interactions if is_bond(i)}, "breaks": [],
         "broken_per_particle": [0] * n_particles}


def find_breaks(displacement):
    """Bonds intact at the last call and not now (broken, or their interaction deleted)."""
    now = {(i.id1, i.id2) for i in O.interactions if is_bond(i)}
    for a, b in sorted(track["intact"] - now):
        mid = 0.5 * (np.array(O.bodies[a].state.pos) + np.array(O.bodies[b].state.pos)) - centre
        track["breaks"].append([O.iter, displacement, mid[0], mid[1], mid[2]])
        track["broken_per_particle"][a] += 1
        track["broken_per_particle"][b] += 1
    track["intact"] = now


work = WallWork([top])  # the lower plate does not move: no work


def sample():
    f, x = O.forces.f(top), O.bodies[top].state.pos
    displacement = y_high - x[1]
    energies = book.update()
    if energies["bonds_intact"] < len(track["intact"]):
        find_breaks(displacement)
    kinetic = kinetic_energies()
    e_bond = energies["E_normal"] + energies["E_shear"] + energies["E_bending"] + energies["E_twisting"]
    if preset:  # plate contacts YADE made outside the preset band since the last record
        plate_contacts_fixed["count"] += fix_wall_contacts((bottom, top), plate_normal_k)
    e_plate = wall_contact_energy((bottom, top))
    row = {
        "step": O.iter, "time": O.time,
        "displacement": displacement,
        "load": f[1],                          # spheres push the upper plate up (+y): P > 0 in compression
        "load_lower": -O.forces.f(bottom)[1],
        "bonds_broken": bonds_initial - energies["bonds_intact"],
        "Ek_linear": kinetic["Ek_linear"], "Ek_rotational": kinetic["Ek_rotational"],
        "E_bond": e_bond, "E_bending_unreported": energies["E_bending_unreported"],
        "E_contact": energies["E_contacts"], "E_plate": e_plate,
        "W_external": work.update(),
        # energy balance (analysis/energy_balance.py): W = kinetic + E_bond + E_contact + E_plate + these
        "E_damping": O.energy["nonviscDamp"] if "nonviscDamp" in O.energy.keys() else 0.0,
        "E_friction": O.energy["shearDissip"] if "shearDissip" in O.energy.keys() else 0.0,
        "E_released": energies["E_released"],
    }
    # Gamma as the study's (from the energies ESyS reports: with engine_model esys it holds E_bending_unreported)
    row["Gamma"] = row["W_external"] - (row["Ek_linear"] + row["Ek_rotational"] + e_bond
                                        + row["E_contact"] + e_plate)
    record.add(**row)
    return row


record = Record(["step", "time", "displacement", "load", "load_lower", "bonds_broken", "Ek_linear",
                     "Ek_rotational", "E_bond", "E_bending_unreported", "E_contact", "E_plate", "W_external", "Gamma",
                     "E_damping",
                     "E_friction", "E_released"])
volume = math.pi * disc_radius ** 2 * thickness
# Energy floor: the elastic energy of the disc at a strain of 1e-5, far below any load's before the first break (1e-6
# tripped on a 300-particle disc of ESyS's stiff plates: 2.7e-9 J of kinetic energy before the plate had done work)
watchdog = Watchdog(speed, energy_floor=0.5 * E * volume * 1e-10)
strength = PeakDrop(p["stop_drop_fraction"])
ramp_displacement = 0.5 * speed * ramp_time
cap = p["displacement_cap"] * diameter
stops = [
    watchdog.check,
    lambda s: strength.check(s["load"]) if s["displacement"] > ramp_displacement else None,
    lambda s: f"displacement cap {p['displacement_cap']} D" if s["displacement"] >= cap else None,
]
log(f"brazilian {p['run_id']} ({model} model, {preset} plate contacts preset): {n_particles} particles, "
    f"{bonds_initial} bonds, D={diameter:.4g} m, "
        f"t={thickness:.4g} m, " + describe_time_step(timestep)
        + f", v={speed:.3e} m/s (v/c={p['velocity_over_c']}), record every {record_every} steps")
# Checkpoint and resume (config yade.checkpoint_minutes, off by default): the YADE scene and the Python state.
checkpoint = Checkpoint(args.out, args.checkpoint_minutes, p, inputs=[args.packing], started=wall_start,
                            objects={"record": record, "book": book, "work": work, "strength": strength,
                                     "ramp": ramp, "track": track, **({"esys_rule": rule} if rule else {})})
checkpoint.restore()
progress = Progress(shown=["displacement", "load", ("bonds_intact", lambda s: bonds_initial - s["bonds_broken"])],
                    ends=[lambda s: (s["displacement"], cap, f"displacement cap {p['displacement_cap']} D")])
reason, steps = run_until(record_every, sample, stops, p["max_steps"], checkpoint=checkpoint, progress=progress)
status = "unstable" if reason.startswith("unstable") else "ok"
final = np.array([np.array(O.bodies[k].state.pos) - centre for k in range(n_particles)])
record.write(args.out, provenance(p, timestep, {
    "scene": "brazilian",
    "engine_model": model,
    "plate_normal_k": plate_normal_k,
    "plate_contacts_preset": preset,
    "plate_contacts_fixed_at_records": plate_contacts_fixed["count"],
    **(rule.provenance() if rule else {}),
    "status": status,
    "stop_reason": reason,
    "steps": steps,
    "wall_seconds": checkpoint.wall_seconds(),
    "particles": n_particles,
    "bonds_initial": bonds_initial,
    "packing_file": os.path.abspath(args.packing),
    "packing": packing,
    "disc_diameter": diameter,
    "disc_thickness": thickness,
    "disc_extent_y": y_high - y_low,
    "rmin": float(radii.min()),
    "rmax": float(radii.max()),
    "wave_speed": wave_speed,
    "plate_speed": speed,
    "velocity_over_c": p["velocity_over_c"],
    "wave_transit_time": transit,
    "ramp_time": ramp_time,
    "record_every": record_every,
    **energy_balance(record, terms=("Ek_linear", "Ek_rotational", "E_bond", "E_bending_unreported", "E_contact",
                                    "E_plate", "E_damping", "E_friction", "E_released")),
    **checkpoint.provenance(),
}), extra_datasets={
    "breaks": np.array(track["breaks"], dtype=float).reshape(-1, 5),
    "final_positions": final,
    "radii": radii,
    "broken_per_particle": np.array(track["broken_per_particle"], dtype=int),
})
checkpoint.discard()
log(f"done: {reason}; {steps} steps; {len(track['breaks'])} bonds broken; record {args.out}")
