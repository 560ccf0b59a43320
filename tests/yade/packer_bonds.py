"""Bond a packing file with its packer's own bond list and report what YADE made of it.

    yade -n -j1 -x tests/yade/packer_bonds.py <packing.h5> [detection_factor]

The detection factor (default 1.05) would bond every pair within 5 % of contact; with a bond list it
must not matter. Prints `RESULT {json}`: listed bonds, bonds in YADE, listed pairs missing in YADE,
bonded pairs not in the list (after bonding and after 100 steps), and the largest bond force after
100 unloaded steps relative to the bond strength C A (bonds across gaps must start stress-free).
"""
import json
import os
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.beam_law import beam_properties  # noqa: E402
from dem.bonding import bond_packing, is_bond  # noqa: E402
from dem.engines import cohesive_engines  # noqa: E402
from dem.materials import cohesive_material  # noqa: E402
from dem.packing_input import load_packing, packer_bond_pairs  # noqa: E402
from dem.run_loop import advance  # noqa: E402

path = sys.argv[1]
factor = float(sys.argv[2]) if len(sys.argv) > 2 else 1.05
E, nu, C, rho = 1e9, 0.25, 1e6, 2000.0
centres, radii, _ = load_packing(path)
with h5py.File(path, "r") as f:
    listed = {tuple(sorted(map(int, pair))) for pair in f["bonds"][()]}
mat = O.materials.append(cohesive_material(E, nu, rho, 0.4))
for c, r in zip(centres, radii):
    O.bodies.append(utils.sphere(tuple(c), float(r), material=mat))
O.engines = cohesive_engines(factor, 0.0)
O.dt = 0.1 * utils.PWaveTimeStep()
count = bond_packing(E, nu, C, 1.0, "yade", packer_bond_pairs(path, range(len(radii))))


def bonded():
    return {tuple(sorted((i.id1, i.id2))) for i in O.interactions if is_bond(i)}


after_bonding = bonded()
advance(100)
after_steps = bonded()
force_over_strength = max(
    (i.phys.normalForce.norm() / (C * beam_properties(E, nu, O.bodies[i.id1].shape.radius,
                                                      O.bodies[i.id2].shape.radius)["A"])
     for i in O.interactions if is_bond(i)), default=0.0)
print("RESULT " + json.dumps({
    "listed": len(listed), "bonds": count, "missing": len(listed - after_bonding),
    "extra": len(after_bonding - listed), "extra_after_steps": len(after_steps - listed),
    "missing_after_steps": len(listed - after_steps), "max_force_over_strength": force_over_strength,
}))
