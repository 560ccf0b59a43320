"""Uniaxial compression of a bonded cylinder between two platens (study Section 4.2, Tables 1-7).

    yade -n -j1 -x yade_scripts/uniaxial_compression.py --packing P.h5 --params RUN.json --out R.h5

Both platens move towards each other at v = (v/c) sqrt(E/rho), ramped over `ramp_transits` P-wave
transits of the sample, with v/c = min(velocity_over_c, velocity_per_strength x cohesion/E): the
peak strain grows with cohesion/E, so brittle sets are loaded more slowly to stay quasi-static
(tens of wave transits to the peak). No gravity (a laboratory test). The run stops at
failure (stress below `stop_drop_fraction` of its peak, after the peak), at `strain_cap`, or when the
watchdog sees a numerical blow-up (checked at every record and, cheaply, every 0.01 % of `max_steps`).

Energy balance per record: W_external (platen work) against Ek_linear + Ek_rotational + the intact
bonds' E_normal, E_shear, E_bending, E_twisting + E_contacts (particle contacts) + E_walls (platen
contacts) + E_damping + E_friction + E_released (broken bonds, BondBook) + E_gravity (YADE's
gravWork, 0 without gravity); the relative imbalance
goes into the record's attributes (energy_imbalance, energy_imbalance_max; docs/stability.md).
The stability sweep (rules/stability.smk) sets `network_bound: false`: dt is then dt_fraction x
min(Eq. 21, P-wave) as chosen before YADE starts, and the bonded network's bound is only recorded.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.bonding import bonded_network  # noqa: E402
from dem.checkpoint import Checkpoint  # noqa: E402
from dem.cli import parse_args  # noqa: E402
from dem.esys_model import contact_young, wall_k_per_radius, wall_young  # noqa: E402
from dem.energies import ENERGY_TERMS, WallWork, energy_balance, gravity_energy, kinetic_energies, wall_contact_energy  # noqa: E402
from dem.engines import add_python_engine, cohesive_engines  # noqa: E402
from dem.loading import VelocityRamp  # noqa: E402
from dem.log import Progress, log  # noqa: E402
from dem.materials import cohesive_material, wall_material  # noqa: E402
from dem.packing_input import load_packing, packer_bond_pairs  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.run_loop import install_signal_handlers, run_until  # noqa: E402
from dem.stops import PeakDrop  # noqa: E402
from dem.time_step import apply_network_bound, choose_time_step, describe_time_step, network_time_step  # noqa: E402
from dem.watchdog import Watchdog  # noqa: E402


args, p = parse_args(extra=["packing"])
install_signal_handlers()
wall_start = time.time()
centres, radii, packing = load_packing(args.packing)
radius = packing["dims"][0]
# Platens just touching the outermost spheres: the packing's own walls overlapped them slightly,
# and that overlap at the bond modulus would pre-stress the sample.
z_low, z_high = (centres[:, 2] - radii).min(), (centres[:, 2] + radii).max()
height = z_high - z_low
E, nu, rho = p["young_Pa"], p["poisson"], p["density"]
timestep = choose_time_step(rho, E, radii.min(), radii.max(), p["dt_fraction"], p["allow_dt_above_bound"])
O.dt = timestep["dt"]

# --- scene: bonded spheres between two frictionless platens --------------------------------------
# engine_model esys: contacts and platen contacts as ESyS's (platen normalK = E: k = pi R E, dem.esys_model)
model = p["engine_model"]
particle_young = contact_young(E, model)
platen_young, platen_exact = wall_young(E, particle_young, model, fallback=E)
bonded = O.materials.append(cohesive_material(particle_young, nu, rho, p["friction"]))
walls = O.materials.append(wall_material(platen_young))
for c, r in zip(centres, radii):
    O.bodies.append(utils.sphere(tuple(c), float(r), material=bonded))
bottom = O.bodies.append(utils.wall((0, 0, z_low), axis=2, sense=1, material=walls))
top = O.bodies.append(utils.wall((0, 0, z_high), axis=2, sense=-1, material=walls))
O.engines = cohesive_engines(p["bond_detection_factor"], p["damping"],
                                 extra_bound=[Bo1_Wall_Aabb()], extra_geom=[Ig2_Wall_Sphere_ScGeom()])
if p.get("gravity", 0.0):  # left out (a laboratory test); only analysis/cost/leave_out_savings.py switches it on
    O.engines[-1].gravity = (0, 0, -float(p["gravity"]))
O.trackEnergy = True
bonds_initial, book, rule = bonded_network(p, E, nu, p["cohesion_Pa"], p["tan_angle"], p["friction"],
                                           packer_bond_pairs(args.packing, range(len(radii))))
if p.get("network_bound", True):
    timestep = apply_network_bound(timestep, wall_k_per_radius=wall_k_per_radius(platen_young, particle_young, E,
                                                                                 model))
else:  # stability sweep: keep dt = dt_fraction x min(Eq. 21, P-wave); record the network's bound
    timestep["dt_bound_network"] = network_time_step()
    timestep["dt_limited_by"] = "eq21" if timestep["dt_bound_eq21"] <= timestep["dt_bound_pwave"] else "pwave"

wave_speed = math.sqrt(E / rho)
velocity_over_c = min(p["velocity_over_c"], p["velocity_per_strength"] * p["cohesion_Pa"] / E)
speed = velocity_over_c * wave_speed
transit = height / wave_speed
record_every = max(1, int(round(transit / O.dt / p["records_per_transit"])))
ramp = VelocityRamp([(bottom, (0, 0, speed)), (top, (0, 0, -speed))], p["ramp_transits"] * transit)
add_python_engine("ramp", ramp, "apply", 10)
ramp.apply()

# --- what is measured -----------------------------------------------------------------------------
area = math.pi * radius ** 2
rmax = radii.max()
z0 = {b.id: b.state.pos[2] for b in O.bodies if b.id < len(radii)}
lower_gauge = [i for i, z in z0.items() if abs(z - z_low - height / 4) < rmax]
upper_gauge = [i for i, z in z0.items() if abs(z - z_low - 3 * height / 4) < rmax]
mantle = [i for i, z in z0.items() if height / 4 < z - z_low < 3 * height / 4
          and math.hypot(*centres[i][:2]) > radius - 2 * rmax]
mantle_rho0 = {i: math.hypot(*centres[i][:2]) for i in mantle}


def radial(i):
    pos = O.bodies[i].state.pos
    return math.hypot(pos[0], pos[1])


def mean_z(ids):
    return sum(O.bodies[i].state.pos[2] for i in ids) / len(ids)


gauge0 = mean_z(upper_gauge) - mean_z(lower_gauge)
record = Record(["step", "time", "strain_axial", "strain_axial_gauge", "strain_diametral", "stress_axial",
                     "bonds_intact", "E_normal", "E_shear", "E_bending", "E_bending_unreported", "E_twisting",
                     "E_contacts", "Ek_linear",
                     "Ek_rotational", "W_external", "E_damping", "E_friction", "E_walls", "E_released",
                     "E_gravity"])
work = WallWork([bottom, top])  # work of the platens on the sample (updated by the watchdog too)


def sample():
    gap = O.bodies[top].state.pos[2] - O.bodies[bottom].state.pos[2]
    row = {
        "step": O.iter, "time": O.time,
        "strain_axial": 1.0 - gap / height,
        "strain_axial_gauge": 1.0 - (mean_z(upper_gauge) - mean_z(lower_gauge)) / gauge0,
        "strain_diametral": sum(radial(i) / r0 for i, r0 in mantle_rho0.items()) / len(mantle_rho0) - 1.0,
        "stress_axial": 0.5 * (O.forces.f(top)[2] - O.forces.f(bottom)[2]) / area,
        "W_external": work.update(),
        "E_walls": wall_contact_energy((bottom, top)),
        "E_gravity": gravity_energy(),  # 0 unless param gravity (analysis/cost/leave_out_savings.py)
        "E_damping": O.energy["nonviscDamp"] if "nonviscDamp" in O.energy.keys() else 0.0,
        "E_friction": O.energy["shearDissip"] if "shearDissip" in O.energy.keys() else 0.0,
    }
    row.update(book.update())
    row.update(kinetic_energies())
    record.add(**row)
    return row


strength = PeakDrop(p["stop_drop_fraction"])
# Energy floor: the elastic energy of the sample at a strain of 1e-9 (far below any load's in the first
# steps; a floor at 1e-6 missed fused blow-ups of low-cohesion samples, whose kinetic energy stays small).
# Quick checks every 1e-4 of the planned steps (at most one per record): a blow-up grows ~10x per step.
watchdog = Watchdog(speed, energy_floor=0.5 * E * area * height * 1e-18, work=work.update,
                        every=max(1, min(record_every, p["max_steps"] // 10000)), terms=ENERGY_TERMS)
ramp_strain = 2 * speed * p["ramp_transits"] * transit / height
stops = [
    watchdog.check,
    lambda s: strength.check(s["stress_axial"]) if s["strain_axial"] > ramp_strain else None,
    lambda s: f"strain cap {p['strain_cap']}" if s["strain_axial"] >= p["strain_cap"] else None,
]
log(f"uniaxial compression ({model} model): {len(radii)} particles, {bonds_initial} bonds, "
    + describe_time_step(timestep)
        + f", v={speed:.3e} m/s (v/c={velocity_over_c:.3g}), record every {record_every} steps")
# Checkpoint and resume (config yade.checkpoint_minutes, off by default): the YADE scene and the Python state.
checkpoint = Checkpoint(args.out, args.checkpoint_minutes, p, inputs=[args.packing], started=wall_start,
                            objects={"record": record, "book": book, "work": work, "strength": strength, "ramp": ramp,
                                     **({"esys_rule": rule} if rule else {})})
first_step = O.iter  # after bonding (one step): the run's step 0 for the watchdog's steps to detection
checkpoint.restore()
loop_start, steps_start = time.time(), O.iter
progress = Progress(shown=["strain_axial", "stress_axial", "bonds_intact"],
                    ends=[lambda s: (s["strain_axial"], p["strain_cap"], f"strain cap {p['strain_cap']}")])
reason, steps = run_until(record_every, sample, stops, p["max_steps"], checkpoint=checkpoint, watch=watchdog,
                          progress=progress)
loop_seconds, loop_steps = time.time() - loop_start, O.iter - steps_start  # this attempt's stepping loop
status = "unstable" if reason.startswith("unstable") else "ok"
peak_index = max(range(len(record.rows)), key=lambda k: record.rows[k][record.columns.index("stress_axial")])
peak_time = record.rows[peak_index][record.columns.index("time")]
record.write(args.out, provenance(p, timestep, {
    "scene": "uniaxial_compression",
    "engine_model": model,
    "platen_contact_k_exact": int(platen_exact),
    **(rule.provenance() if rule else {}),
    "status": status,
    "stop_reason": reason,
    "steps": steps,
    "wall_seconds": checkpoint.wall_seconds(),
    "loop_seconds": loop_seconds,
    "loop_steps": loop_steps,
    "particles": len(radii),
    "bonds_initial": bonds_initial,
    "packing_file": os.path.abspath(args.packing),
    "packing": packing,
    "sample_radius": radius,
    "sample_height": height,
    "wave_speed": wave_speed,
    "platen_speed": speed,
    "velocity_over_c": velocity_over_c,
    "record_every": record_every,
    "wave_transit_time": transit,
    "wave_transits_to_peak": peak_time / transit,
    "ramp_time": p["ramp_transits"] * transit,
    **watchdog.provenance(p["max_steps"], first_step),
    **energy_balance(record),
    "energy_released_method": "state at the last BondBook.update (every record; with criterion esys also every "
                              "esys_every steps) before YADE broke the bond "
                              "(at its threshold if within 90 % of it), minus the pair's contact energy after and "
                              "YADE's shearDissip share; exact at the break for bonds BondBook breaks itself (criteria eq17, esys)",
    **checkpoint.provenance(),
}))
checkpoint.discard()
balance = energy_balance(record)
log(f"done: {reason}; {steps} steps; energy imbalance {balance['energy_imbalance']:.3e} "
        f"(max {balance['energy_imbalance_max']:.3e}); record {args.out}")
