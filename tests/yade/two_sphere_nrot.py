"""Two spheres joined by one NRotBondPrms bond (dem.nrot_*); prints `RESULT {json}`.

    yade -n -j1 -x tests/yade/two_sphere_nrot.py <pull|drag>

pull: sphere 1 is fixed, sphere 2 (radius ratio 1.6, bonded across a small gap) is pulled apart at
constant speed along the bond; reports the spring constant measured from force and stretch, the
separation d - (R1+R2) at which the bond broke, the largest shear force and moment seen, and the
network time-step bounds of dem (which drops the fixed sphere's spring) and of nrot_network_time_step.
drag: one free sphere coasting under viscous_drag_engines; reports v(t)/v(0).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.engines import cohesive_engines, viscous_drag_engines  # noqa: E402
from dem.nrot import nrot_bond_packing, nrot_bond_stiffness, nrot_material, nrot_network_time_step  # noqa: E402
from dem.time_step import network_time_step  # noqa: E402

mode = sys.argv[1]
normal_k, shear_k, rho, break_distance = 5.0e8, 1.0e8, 2000.0, 0.5
r1, r2 = 1.0e-3, 1.6e-3
mat = O.materials.append(nrot_material(normal_k, shear_k, rho, 0.6))

if mode == "drag":
    s = O.bodies.append(utils.sphere((0, 0, 0), r1, material=mat))
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0.0)]
    drag, error = viscous_drag_engines([s], viscosity=50.0, bins=4)
    O.engines = O.engines[:1] + drag + O.engines[1:]
    O.dt = 1e-5
    O.bodies[s].state.vel = Vector3(1.0, 0, 0)
    O.bodies[s].state.blockedDOFs = "XYZ"
    O.run(2000, True)  # 0.02 s: exp(-50 x 0.02) = exp(-1)
    print("RESULT " + json.dumps({"v_ratio": O.bodies[s].state.vel[0], "time": O.time, "viscosity": 50.0,
                                  "engines": len(drag), "bin_error": error}))
    sys.exit(0)

gap = 0.002 * (r1 + r2)  # bonded across a gap: stress-free at d0, break still measured from R1+R2
s1 = O.bodies.append(utils.sphere((0, 0, 0), r1, material=mat, fixed=True))
s2 = O.bodies.append(utils.sphere((r1 + r2 + gap, 0, 0), r2, material=mat))
O.engines = cohesive_engines(1.01, 0.0)
O.dt = 1e-6
pairs = nrot_bond_packing(normal_k, break_distance)
b = O.bodies[s2]
b.state.blockedDOFs = "xyzXY"  # driven along x; z rotation left free (a central force cannot excite it)
bound_dem = network_time_step()
bound_nrot = nrot_network_time_step(contact_young=normal_k)
bound_bond_only = nrot_network_time_step()
speed = 1.0  # m/s: 1e-6 m per step against a break separation of 1.3e-3 m
b.state.vel = Vector3(speed, 0, 0)
d0 = r1 + r2 + gap
k_measured = None
max_shear = max_moment = 0.0
last_intact = None
broken_at = None
while O.iter < 5000:
    # forces of a step come from the positions before it: d is the distance the law saw
    d = (O.bodies[s2].state.pos - O.bodies[s1].state.pos).norm()
    O.step()
    i = O.interactions[s1, s2] if O.interactions.has(s1, s2) else None
    bonded = i is not None and i.isReal and not i.phys.cohesionBroken
    if bonded:
        last_intact = d
        max_shear = max(max_shear, i.phys.shearForce.norm())
        max_moment = max(max_moment, i.phys.moment_bending.norm() + i.phys.moment_twist.norm())
        if k_measured is None and d - d0 > 1e-4:
            k_measured = i.phys.normalForce.norm() / (d - d0)
            force_on_2 = O.forces.f(s2)[0]
    else:
        broken_at = d
        break
print("RESULT " + json.dumps({
    "bonds": len(pairs), "kn": nrot_bond_stiffness(normal_k, r1, r2), "k_measured": k_measured,
    "force_on_2": force_on_2, "r1": r1, "r2": r2, "d0": d0, "normal_k": normal_k, "break_distance": break_distance,
    "last_intact_separation": last_intact - (r1 + r2), "broken_separation": broken_at - (r1 + r2) if broken_at else None,
    "step_length": speed * O.dt, "max_shear": max_shear, "max_moment": max_moment,
    "mass2": O.bodies[s2].state.mass, "bound_dem": bound_dem if math.isfinite(bound_dem) else None,
    "bound_nrot": bound_nrot, "bound_bond_only": bound_bond_only,
}))
