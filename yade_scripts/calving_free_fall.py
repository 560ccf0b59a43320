"""Check of the calving receivers: a receiver on a group in free fall must read -g.

    yade -n -j1 -x yade_scripts/calving_free_fall.py [SAMPLE_RATE_HZ] [DT_S] [N_SIDE]

N_SIDE^3 spheres of radii 0.2-0.4 m (masses differing up to 8 x), packed closer than their radii so that they push
each other apart while they fall under 9.81 m/s2 with nothing else to touch (N_SIDE 1: one sphere). A receiver on the
whole group is sampled at the scene's fixed rate: the contact forces inside the group cancel in its momentum, so
its mass-weighted mean acceleration is -g; a single member's is not (the `member_*` readings, the negative control).
Prints `RESULT <json>` with the readings.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.engines import cohesive_engines  # noqa: E402
from dem.materials import cohesive_material  # noqa: E402
from dem.run_loop import advance  # noqa: E402
from calving_receivers import Receivers, within  # noqa: E402

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 200.0
dt = float(sys.argv[2]) if len(sys.argv) > 2 else 9.4e-5
n_side = int(sys.argv[3]) if len(sys.argv) > 3 else 1
g = 9.81
mat = O.materials.append(cohesive_material(1e9, 0.25, 940.0, 0.4, label="ice"))
spacing = 0.55  # below the sum of two radii for most pairs: the group is compressed
ids = []
for k in range(n_side ** 3):
    i, j, l = k % n_side, (k // n_side) % n_side, k // n_side ** 2
    r = 0.2 + 0.2 * ((7 * k) % 5) / 4.0
    ids.append(O.bodies.append(utils.sphere((i * spacing, 100 + j * spacing, 1 + l * spacing), r, material=mat)))
O.engines = cohesive_engines(1.0, 0.0)
for e in O.engines:
    if isinstance(e, NewtonIntegrator):
        e.gravity = (0, -g, 0)
O.dt = dt
steps = max(1, int(round(1.0 / (rate * dt))))
centre = (0.5 * (n_side - 1) * spacing, 100 + 0.5 * (n_side - 1) * spacing, 1 + 0.5 * (n_side - 1) * spacing)
group = within(ids, centre, 10.0)
receivers = Receivers(["probe", "member"], [group, [ids[0]]], steps * dt)
rows = []
for _ in range(50):
    advance(steps)
    rows.append(receivers.sample())
print("RESULT " + json.dumps({
    "g": g, "interval": steps * dt, "steps_per_sample": steps, "time": O.time, "members": len(group),
    "contacts": sum(1 for i in O.interactions if i.isReal),
    **{f"{name}_{q}": [r[f"{name}_{q}"] for r in rows] for name in ("probe", "member") for q in ("ax", "ay", "az", "y")},
    "vy_final": sum(O.bodies[i].state.mass * O.bodies[i].state.vel[1] for i in group) / receivers.mass[0],
}), flush=True)
