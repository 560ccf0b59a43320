"""Two bonded spheres loaded in one mode; prints `RESULT {json}` with measured and predicted values.

    yade -n -j1 -x tests/yade/two_sphere_bond.py <axial|shear|bending|twisting> <yade|eq17> [break]

Sphere 1 is fixed; sphere 2 is driven kinematically in one pure mode (its other DOFs blocked except one
that the mode cannot excite, so that the pair stays dynamic and YADE computes it). Without `break`
the stiffness is measured after a small imposed displacement/rotation; with `break` the load is
increased until the bond breaks and the largest load carried is reported.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.beam_law import beam_properties, beam_strengths  # noqa: E402
from dem.bond_book import BondBook  # noqa: E402
from dem.bonding import bond_packing  # noqa: E402
from dem.engines import add_python_engine, cohesive_engines  # noqa: E402
from dem.materials import cohesive_material  # noqa: E402

mode, criterion = sys.argv[1], sys.argv[2]
to_break = len(sys.argv) > 3 and sys.argv[3] == "break"
E, nu, C, tan_angle, rho = 1e9, 0.25, 1e6, 0.5, 2000.0
r1, r2 = 1.0e-3, 1.6e-3

mat = O.materials.append(cohesive_material(E, nu, rho, 0.4))
s1 = O.bodies.append(utils.sphere((0, 0, 0), r1, material=mat, fixed=True))
s2 = O.bodies.append(utils.sphere((r1 + r2, 0, 0), r2, material=mat))
O.engines = cohesive_engines(1.01, 0.0)
O.dt = 1e-8
bonds = bond_packing(E, nu, C, tan_angle, criterion)
book = BondBook(E, nu, C, tan_angle, 0.4, criterion)
if criterion == "eq17":
    add_python_engine("bond_book", book, "check_eq17", 1)

beam = beam_properties(E, nu, r1, r2)
strength = beam_strengths(C, beam)
b = O.bodies[s2]
# blocked DOFs (the driven one included; the one left free is not excited by the mode),
# predicted stiffness, predicted strength
drive = {
    "axial": ("xyzXY", "kn", "Fr0"),
    "shear": ("xyzYZ", "ks", "Fs0"),
    "bending": ("xyzYZ", "kr", "Mb0"),
    "twisting": ("xyzXY", "ktw", "Mt0"),
}[mode]
b.state.blockedDOFs = drive[0]
# m/s or rad/s, so that the predicted break comes after BREAK_STEPS steps (a load increment of
# 1/BREAK_STEPS of the strength per step) and the stiffness test stays far below the strength
BREAK_STEPS = 20000
rate = strength[drive[2]] / (beam[drive[1]] * O.dt * BREAK_STEPS)
if mode == "axial":
    b.state.vel = Vector3(rate, 0, 0)
elif mode == "shear":
    b.state.vel = Vector3(0, rate, 0)
elif mode == "bending":
    # rotate about z and translate with the contact point so that no shear displacement arises
    b.state.angVel = Vector3(0, 0, rate)
    b.state.vel = Vector3(0, rate * r2, 0)
else:
    b.state.angVel = Vector3(rate, 0, 0)


def load():
    i = O.interactions[s1, s2]
    if i is None or not i.isReal or i.phys.cohesionBroken:
        return None
    p = i.phys
    return {"axial": p.normalForce.norm(), "shear": p.shearForce.norm(), "bending": p.moment_bending.norm(),
            "twisting": p.moment_twist.norm()}[mode]


result = {"mode": mode, "criterion": criterion, "bonds": bonds, "predicted_stiffness": beam[drive[1]],
          "predicted_strength": strength[drive[2]]}
if not to_break:
    steps = BREAK_STEPS // 50
    for _ in range(steps):
        O.step()
    result["measured_stiffness"] = load() / (rate * steps * O.dt)
else:
    # a break at the predicted load is reached after about predicted/(stiffness*rate*dt) steps
    expected = BREAK_STEPS
    carried = 0.0
    chunk = max(1, int(expected / 2000))
    broken = False
    while O.iter < 3 * expected:
        for _ in range(chunk):  # O.step(), not O.run(n, True), which waits ~40 ms per call
            O.step()
        value = load()
        if value is None:
            broken = True
            break
        carried = max(carried, value)
    result["broken"] = broken
    result["carried"] = carried
    result["steps"] = O.iter
    result["step_increment"] = beam[drive[1]] * rate * O.dt * chunk
print("RESULT " + json.dumps(result), flush=True)
