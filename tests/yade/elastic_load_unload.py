"""An undamped, unbreakable bonded cylinder loaded and unloaded between two platens; energy balance.

    yade -n -j1 -x tests/yade/elastic_load_unload.py --packing P.h5 --out R.h5 [--strain 1e-3] [--transits 20]

The scene of yade_scripts/uniaxial_compression.py (beam bonds, frictionless platens, no gravity) with
damping 0 and cohesion so large that no bond can break. Both platens follow x(t) = D (1 - cos(2 pi t/T))/2
towards the centre (peak axial strain `strain` at t = T/2, back at the start at t = T, zero velocity at
both ends), T = 2 x `transits` P-wave transits of the sample. Recorded every `records_per_transit`-th of
a transit with the energy terms of the compression scene (WallWork, wall_contact_energy,
BondBook, YADE's tracker); the record has the compression record's energy columns. Prints
`RESULT {json}` with energy_balance's figures and what the test checks besides.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.bond_book import BondBook  # noqa: E402
from dem.bonding import bond_packing  # noqa: E402
from dem.energies import WallWork, energy_balance, gravity_energy, kinetic_energies, wall_contact_energy  # noqa: E402
from dem.engines import cohesive_engines  # noqa: E402
from dem.materials import cohesive_material, wall_material  # noqa: E402
from dem.packing_input import load_packing  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.time_step import apply_network_bound, choose_time_step  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--packing", required=True)
parser.add_argument("--out", required=True)
parser.add_argument("--strain", type=float, default=1e-3)
parser.add_argument("--transits", type=float, default=20.0)
parser.add_argument("--records-per-transit", type=float, default=4.0)
args = parser.parse_args(sys.argv[1:])
options = {"strain": args.strain, "transits": args.transits, "records_per_transit": args.records_per_transit}

E, nu, rho, C, tan_angle, friction = 1e10, 0.25, 2260.0, 1e250, 1.0, 0.4
centres, radii, packing = load_packing(args.packing)
z_low, z_high = (centres[:, 2] - radii).min(), (centres[:, 2] + radii).max()
height = z_high - z_low
timestep = choose_time_step(rho, E, radii.min(), radii.max(), 0.5)
O.dt = timestep["dt"]
bonded = O.materials.append(cohesive_material(E, nu, rho, friction))
walls = O.materials.append(wall_material(E))
for c, r in zip(centres, radii):
    O.bodies.append(utils.sphere(tuple(c), float(r), material=bonded))
bottom = O.bodies.append(utils.wall((0, 0, z_low), axis=2, sense=1, material=walls))
top = O.bodies.append(utils.wall((0, 0, z_high), axis=2, sense=-1, material=walls))
O.engines = cohesive_engines(1.05, 0.0, extra_bound=[Bo1_Wall_Aabb()], extra_geom=[Ig2_Wall_Sphere_ScGeom()])
O.trackEnergy = True
bonds_initial = bond_packing(E, nu, C, tan_angle, "yade")
timestep = apply_network_bound(timestep)
book = BondBook(E, nu, C, tan_angle, friction, "yade")
work = WallWork([bottom, top])

transit = height / math.sqrt(E / rho)
period = 2.0 * options["transits"] * transit
amplitude = 0.5 * options["strain"] * height  # each platen's travel at the peak
steps = int(round(period / O.dt))
record_every = max(1, int(round(transit / O.dt / options["records_per_transit"])))
record = Record(["step", "time", "gap", "bonds_intact", "E_normal", "E_shear", "E_bending", "E_bending_unreported", "E_twisting",
                     "E_contacts", "Ek_linear", "Ek_rotational", "W_external", "E_damping", "E_friction", "E_walls",
                     "E_released", "E_gravity"])


def sample():
    row = {"step": O.iter, "time": O.time, "gap": O.bodies[top].state.pos[2] - O.bodies[bottom].state.pos[2],
           "W_external": work.update(), "E_walls": wall_contact_energy((bottom, top)),
           "E_gravity": gravity_energy(),
           "E_damping": O.energy["nonviscDamp"] if "nonviscDamp" in O.energy.keys() else 0.0,
           "E_friction": O.energy["shearDissip"] if "shearDissip" in O.energy.keys() else 0.0}
    row.update(book.update())
    row.update(kinetic_energies())
    record.add(**row)


start = O.iter
t0 = O.time
while O.iter - start < steps:
    # platen velocity at the middle of the coming step: dx/dt of D (1 - cos(2 pi t/T))/2
    t = O.time - t0 + 0.5 * O.dt
    speed = amplitude * math.pi / period * math.sin(2.0 * math.pi * t / period)
    O.bodies[bottom].state.vel = Vector3(0, 0, speed)
    O.bodies[top].state.vel = Vector3(0, 0, -speed)
    O.step()
    work.update()  # every step: the work integral is then as fine as the integrator
    if (O.iter - start) % record_every == 0:
        sample()
O.bodies[bottom].state.vel = Vector3(0, 0, 0)
O.bodies[top].state.vel = Vector3(0, 0, 0)
sample()
balance = energy_balance(record)
record.write(args.out, provenance({"strain": options["strain"], "transits": options["transits"]}, timestep, {
    "scene": "elastic_load_unload", "status": "ok", "stop_reason": "load and unload done", "steps": O.iter,
    "bonds_initial": bonds_initial, "particles": len(radii), "sample_height": height, **balance}))
result = dict(balance)
result.update({
    "particles": len(radii), "bonds_initial": bonds_initial, "bonds_final": record.last("bonds_intact"),
    "steps": O.iter - start, "gap_start": height, "gap_peak": float(record.column("gap").min()),
    "gap_end": record.last("gap"), "W_max": float(record.column("W_external").max()),
    "W_end": record.last("W_external"), "E_walls_max": float(record.column("E_walls").max()),
    "E_bonds_max": float((record.column("E_normal") + record.column("E_shear") + record.column("E_bending")
                          + record.column("E_twisting")).max()),
})
print("RESULT " + json.dumps(result), flush=True)
