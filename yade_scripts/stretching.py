"""Uniaxial stretching of a bonded plate with non-rotational bonds (study Section 4.4, Tables 9-12).

    yade -n -j1 -x yade_scripts/stretching.py --packing P.h5 --params RUN.json --out R.h5

The plate (packing box lx x ly x lz) is pulled along y: the particles touching the faces y = 0 and
y = ly are the clamps, pulled at -v and +v (each clamp at the velocity v, ramped over `ramp_time_s`):
engine_model yade moves them kinematically; esys glues each to a moving wall by ESyS's spring (NRotBondedWallPrms,
k = pi R normalK in x, y, z: dem.esys_model.clamp_springs, the walls' anchors moved kinematically), and the clamp
particles are free otherwise (drag included, as ESyS's). Bonds are the study's NRotBondPrms (one normal spring per
bonded pair, stiffness
normalK (R1+R2)/4, broken when d - (R1+R2) > breakDistance (R1+R2); `nrot_bond_packing`),
rotations are blocked and the moment law is off (`rotations: true` runs the rotational law instead,
for the benchmark only). Unbonded particles touch frictionally (mu = `friction`); the study's
linear viscous damping (force -viscosity m v) is applied by LinearDragEngines (`viscous_drag_engines`).
No gravity. A run stops once no path of intact bonds links the two clamps (plus a short tail of
`tail_fraction` x that strain), or when the stress stayed below `zero_stress_fraction` of its peak over
a strain `zero_stress_strain`, or at `strain_cap`; the calibration pull (`calibration`, 1 mm/s) stops
as soon as its stress fell below `calibration_drop_fraction` of its peak.
The time step is the stable one of the bonded network (with the clamp bonds) times `dt_fraction`, but
no longer than a step in which the clamps move apart by `max_strain_per_step` x ly.
"""
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.cli import parse_args  # noqa: E402
from dem.engines import add_python_engine, cohesive_engines, viscous_drag_engines  # noqa: E402
from dem.esys_model import ESYS, clamp_springs  # noqa: E402
from dem.log import Progress, log  # noqa: E402
from dem.nrot import nrot_bond_packing, nrot_material, nrot_network_time_step  # noqa: E402
from dem.packing_input import load_packing, packer_bond_pairs  # noqa: E402
from dem.provenance import provenance  # noqa: E402
from dem.records import Record  # noqa: E402
from dem.run_loop import install_signal_handlers, run_until  # noqa: E402
from dem.stops import PeakDrop, SplitStop, clamps_connected  # noqa: E402
from dem.time_step import choose_time_step, network_time_step, tightest_bound  # noqa: E402
from dem.watchdog import Watchdog  # noqa: E402

args, p = parse_args(extra=["packing"])
install_signal_handlers()
wall_start = time.time()
centres, radii, packing = load_packing(args.packing)
lx, ly, lz = packing["dims"]
n = len(radii)
normal_k, rho, speed = p["normalK_Pa"], p["density"], p["velocity"]
rotations = bool(p.get("rotations", False))
timestep = choose_time_step(rho, normal_k, radii.min(), radii.max(), p["dt_fraction"], p["allow_dt_above_bound"])
O.dt = timestep["dt"]

# --- scene: bonded plate, two clamp layers, viscous drag --------------------------------------------
mat = O.materials.append(nrot_material(normal_k, p["shearK_Pa"], rho, p["friction"], rotations))
for c, r in zip(centres, radii):
    O.bodies.append(utils.sphere(tuple(c), float(r), material=mat))
engines = cohesive_engines(p["bond_detection_factor"], 0.0)
O.engines = engines
pairs = nrot_bond_packing(normal_k, p["break_distance"], rotations, packer_bond_pairs(args.packing, range(n)))

y_low, y_high = (centres[:, 1] - radii).min(), (centres[:, 1] + radii).max()
gap = p["clamp_gap"] * radii.min()
bottom = [i for i in range(n) if centres[i, 1] - radii[i] < y_low + gap]
top = [i for i in range(n) if centres[i, 1] + radii[i] > y_high - gap]
bottom_set, top_set = set(bottom), set(top)
clamped = bottom_set | top_set
spring_clamps = p["engine_model"] == ESYS
if spring_clamps:   # each clamp particle glued to an anchor of its wall; the anchors move (kinematic)
    O.engines[1].avoidSelfInteractionMask = 2
    moved = {"bottom": clamp_springs(bottom, -1.0, normal_k, mat), "top": clamp_springs(top, 1.0, normal_k, mat)}
    free = list(range(n))
else:
    for i in clamped:
        O.bodies[i].dynamic = False  # kinematic: NewtonIntegrator moves it with the velocity we set
    moved = {"bottom": bottom, "top": top}
    free = [i for i in range(n) if i not in clamped]
if not rotations:
    for i in free:
        O.bodies[i].state.blockedDOFs = "XYZ"  # no rotational degrees of freedom (NRot)
drag, drag_error = viscous_drag_engines(free, p["viscosity"], p["drag_bins"])
O.engines = O.engines[:-1] + drag + [O.engines[-1]]

# --- time step: the stable one of the network as built, and the study's own step as a ceiling --------
timestep["dt_bound_network_nrot"] = nrot_network_time_step(contact_young=normal_k, rotations=rotations)
timestep["dt_bound_network_dem"] = network_time_step()  # skips clamp bonds: recorded for comparison only
timestep["dt_bound_network"] = timestep["dt_bound_network_nrot"]
tightest, limited_by = tightest_bound(timestep)
timestep["dt_stable"] = timestep["dt_fraction"] * tightest
# Accuracy ceiling: the clamps move apart by at most `max_strain_per_step` x ly per step (the
# study's 1e-5 s step gives 1e-5 at 5 mm/s), so bond breaking is followed at every velocity.
timestep["dt_resolution"] = p["max_strain_per_step"] * ly / (2.0 * speed)
timestep["dt"] = min(timestep["dt_stable"], timestep["dt_resolution"])
timestep["dt_limited_by"] = "strain resolution" if timestep["dt"] == timestep["dt_resolution"] else limited_by
timestep["dt_rule"] = ("dt = min(max_strain_per_step * ly / (2 v), dt_fraction * min(Eq. 21, P-wave, Gershgorin "
                       "bound of the bonded network with clamp bonds and later contact stiffness included))")
O.dt = timestep["dt"]


class ClampRamp:
    """Clamp velocities ramped linearly from 0 to +-v over `ramp_time`, then held."""

    def __init__(self, ramp_time):
        self.ramp_time = ramp_time
        self.done = False

    def apply(self):
        if self.done:
            return
        factor = min(1.0, O.time / self.ramp_time) if self.ramp_time > 0 else 1.0
        for ids, sign in ((moved["bottom"], -1.0), (moved["top"], 1.0)):
            vel = Vector3(0, sign * speed * factor, 0)
            for i in ids:
                O.bodies[i].state.vel = vel
        if factor >= 1.0:
            self.done = True
            for e in O.engines:
                if getattr(e, "label", "") == "ramp_runner":
                    e.dead = True


ramp = ClampRamp(p["ramp_time_s"])
ramp_every = max(1, int(p["ramp_time_s"] / O.dt / 100))  # 100 velocity increments over the ramp
add_python_engine("ramp", ramp, "apply", ramp_every)
ramp.apply()

# --- what is measured -------------------------------------------------------------------------------
area = lx * lz
bond_index = {pair: k for k, pair in enumerate(pairs)}
break_time = np.full(len(pairs), -1.0)
break_strain = np.full(len(pairs), np.nan)
y_top0, y_bottom0 = O.bodies[moved["top"][0]].state.pos[1], O.bodies[moved["bottom"][0]].state.pos[1]
record = Record(["step", "time", "strain", "stress", "Ek_linear", "E_bonds", "bonds_intact",
                     "bonds_broken", "connected", "W_external", "E_drag"])
work = {"W": 0.0, "E_drag": 0.0, "f": (0.0, 0.0), "y": (y_bottom0, y_top0), "t": 0.0, "drag_power": 0.0}
alive = set(pairs)  # bonds not yet broken
links = {"connected": True, "sample_cpu": 0.0}


def sample():
    cpu = time.process_time()
    intact, e_bonds = set(), 0.0
    for i in O.interactions:  # every interaction here is CohFrictPhys (one material, no walls)
        ph = i.phys
        if ph.cohesionBroken or i.id2 >= n:  # a frictional contact, or a clamp's spring to its anchor
            continue
        intact.add((i.id1, i.id2))
        e_bonds += ph.normalForce.squaredNorm() / ph.kn
    e_bonds *= 0.5  # ESyS getPotentialEnergy of a bond: F^2/(2k)
    f_bottom = sum(O.forces.f(i)[1] for i in moved["bottom"])
    f_top = sum(O.forces.f(i)[1] for i in moved["top"])
    y_b, y_t = O.bodies[moved["bottom"][0]].state.pos[1], O.bodies[moved["top"][0]].state.pos[1]
    strain = ((y_t - y_top0) - (y_b - y_bottom0)) / ly
    # work of the clamps on the plate (trapezoidal between records)
    work["W"] -= (0.5 * (f_bottom + work["f"][0]) * (y_b - work["y"][0])
                  + 0.5 * (f_top + work["f"][1]) * (y_t - work["y"][1]))
    # translational kinetic energy of the free particles (rotations are blocked or, with the
    # rotational law, not part of the study's record); utils.kineticEnergy skips the kinematic clamps (anchors)
    ek = utils.kineticEnergy() - (sum(0.5 * inertia * w.squaredNorm() for inertia, w in
                                      ((O.bodies[i].state.inertia[0], O.bodies[i].state.angVel) for i in free))
                                  if rotations else 0.0)
    drag_power = 2.0 * p["viscosity"] * ek
    work["E_drag"] += 0.5 * (drag_power + work["drag_power"]) * (O.time - work["t"])
    work["f"], work["y"], work["t"], work["drag_power"] = (f_bottom, f_top), (y_b, y_t), O.time, drag_power
    lost = alive - intact
    for pair in lost:
        k = bond_index[pair]
        break_time[k], break_strain[k] = O.time, strain
    alive.difference_update(lost)
    if lost:
        links["connected"] = clamps_connected(bottom, top, alive)
    row = {"step": O.iter, "time": O.time, "strain": strain, "stress": 0.5 * (f_bottom - f_top) / area,
           "Ek_linear": ek, "E_bonds": e_bonds, "bonds_intact": len(intact),
           "bonds_broken": len(lost), "connected": 1.0 if links["connected"] else 0.0, "W_external": work["W"],
           "E_drag": work["E_drag"]}
    record.add(**row)
    links["sample_cpu"] += time.process_time() - cpu
    return dict(row, Ek_rotational=0.0)


watchdog = Watchdog(speed, energy_floor=0.5 * normal_k * area * ly * 1e-12)
split = SplitStop(p["tail_fraction"], p["zero_stress_fraction"], p["zero_stress_strain"])
stops = [watchdog.check, split.check,
         lambda s: f"strain cap {p['strain_cap']}" if s["strain"] >= p["strain_cap"] else None]
if p["calibration"]:
    # The calibration pull only gives the modulus, fitted between fractions of the peak stress
    # (analysis/stretching.py, macro_young): it stops once the stress has dropped after its peak.
    # Only once 1 % of the bonds broke, so that a ringing start cannot end it.
    calibration_drop = PeakDrop(p["calibration_drop_fraction"])

    def calibration_stop(s):
        why = calibration_drop.check(s["stress"])
        return "calibration " + why if why and s["bonds_intact"] < 0.99 * len(pairs) else None

    stops.append(calibration_stop)
record_every = max(1, int(round(p["record_strain"] * ly / (2.0 * speed) / O.dt)))
wave_speed_bond = math.sqrt(normal_k / rho)
log(f"stretching ({p['engine_model']} model, {'spring' if spring_clamps else 'kinematic'} clamps): {n} particles, "
    f"{len(pairs)} bonds, clamps {len(bottom)}+{len(top)}, "
        + f"dt={O.dt:.3e} s limited by {timestep['dt_limited_by']} (stable {timestep['dt_stable']:.3e}: Eq.21 "
        f"{timestep['dt_bound_eq21']:.3e}, P-wave {timestep['dt_bound_pwave']:.3e}, network "
        f"{timestep['dt_bound_network_nrot']:.3e}; resolution {timestep['dt_resolution']:.3e})"
        + f", v={speed:.3e} m/s each clamp, record every {record_every} steps, "
        f"rotations={rotations}")
run_start, cpu_start = time.time(), time.process_time()
progress = Progress(shown=["strain", "stress", "bonds_intact"],
                    ends=[lambda s: (s["strain"], p["strain_cap"], f"strain cap {p['strain_cap']}")])
reason, steps = run_until(record_every, sample, stops, p["max_steps"], progress_every=50, progress=progress)
run_seconds, cpu_seconds = time.time() - run_start, time.process_time() - cpu_start
status = "unstable" if reason.startswith("unstable") else "ok"
record.write(args.out, provenance(p, timestep, {
    "scene": "stretching",
    "engine_model": p["engine_model"],
    "clamps": "springs k = pi R normalK to moving anchors (ESyS NRotBondedWallPrms)" if spring_clamps else "kinematic",
    "status": status,
    "stop_reason": reason,
    "steps": steps,
    "wall_seconds": time.time() - wall_start,
    "run_seconds": run_seconds,
    "cpu_seconds": cpu_seconds,
    "record_cpu_seconds": links["sample_cpu"],
    "seconds_per_step": run_seconds / max(steps, 1),
    "cpu_seconds_per_step": cpu_seconds / max(steps, 1),
    "record_every": record_every,
    "particles": n,
    "bonds_initial": len(pairs),
    "clamp_bottom": len(bottom),
    "clamp_top": len(top),
    "packing_file": os.path.abspath(args.packing),
    "packing": packing,
    "plate_dims": [lx, ly, lz],
    "area": area,
    "length": ly,
    "stretch_axis": "y",
    "velocity_each_clamp": speed,
    "wave_speed_bond": wave_speed_bond,
    "velocity_over_c_bond": speed / wave_speed_bond,
    "drag_bins": len(drag),
    "drag_max_relative_error": drag_error,
    "split_strain": split.split_strain if split.split_strain is not None else float("nan"),
    "split_time": split.split_time if split.split_time is not None else float("nan"),
    "split_how": split.how or "",
    "rotations": int(rotations),
}), extra_datasets={
    "radii": radii,
    "positions_initial": centres,
    "positions_final": np.array([tuple(O.bodies[i].state.pos) for i in range(n)]),
    "clamp": np.array([-1 if i in bottom_set else 1 if i in top_set else 0 for i in range(n)]),
    "bonds": np.array(pairs, dtype=int).reshape(-1, 2),
    "bond_break_time": break_time,
    "bond_break_strain": break_strain,
})
log(f"done: {reason}; {steps} steps; {run_seconds:.1f} s wall, {cpu_seconds:.1f} s CPU; record {args.out}")
