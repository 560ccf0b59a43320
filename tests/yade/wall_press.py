"""One sphere pressed into a wall with the study's wall contact (engine_model esys); prints `RESULT {json}`.

    yade -n -j1 -x tests/yade/wall_press.py <platen|plate>

platen: the compression scene's walls, normalK = E, reached through the materials (dem.esys_model.wall_young);
plate: the Brazilian plates', normalK = 10 E, through a preset contact (preset_wall_contacts). The sphere (radius R,
touching the wall at y = 0) moves into it at a constant speed (its density 1e12: the contact cannot slow it) for
20 steps; the result holds the wall's force over the overlap at every step and pi R normalK.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.engines import cohesive_engines  # noqa: E402
from dem.esys_model import contact_young, preset_wall_contacts, wall_young  # noqa: E402
from dem.materials import cohesive_material, wall_material  # noqa: E402

case = sys.argv[1]
E, r = 1e9, 1e-3
normal_k = E if case == "platen" else 10.0 * E
particle_young = contact_young(E, "esys")
young, exact = wall_young(normal_k, particle_young, "esys", fallback=normal_k)
spheres = O.materials.append(cohesive_material(particle_young, 0.25, 1e12, 0.4))
walls = O.materials.append(wall_material(young))
s = O.bodies.append(utils.sphere((0, r, 0), r, material=spheres))
w = O.bodies.append(utils.wall((0, 0, 0), axis=1, sense=1, material=walls))
O.engines = cohesive_engines(1.0, 0.0, extra_bound=[Bo1_Wall_Aabb()], extra_geom=[Ig2_Wall_Sphere_ScGeom()])
O.dt = 1e-7
preset = 0 if exact else preset_wall_contacts(w, [s], normal_k)
b = O.bodies[s]
b.state.blockedDOFs = "xzXYZ"
b.state.vel = Vector3(0, -1e-3 * r / O.dt / 20, 0)   # 0.1 % of R in 20 steps
ratios = []
for _ in range(20):
    overlap = r - b.state.pos[1]   # the force of a step is computed before it moves the sphere
    O.step()
    if overlap > 0:
        ratios.append(-O.forces.f(w)[1] / overlap / (math.pi * r * normal_k))
print("RESULT " + json.dumps({"case": case, "exact_from_materials": exact, "preset": preset, "ratios": ratios,
                              "wall_young": young}), flush=True)
