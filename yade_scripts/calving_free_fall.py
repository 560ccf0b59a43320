"""Check of the calving receivers: a receiver on a particle in free fall must read g.

    yade -n -j1 -x yade_scripts/calving_free_fall.py [SAMPLE_RATE_HZ] [DT_S]

One ice-like sphere (planar DOFs as in the scene) falls under gravity 9.81 m/s2 with nothing to touch;
a Receivers object on it is sampled at the scene's fixed rate. Prints `RESULT <json>` with the readings.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from dem.engines import cohesive_engines  # noqa: E402
from dem.materials import cohesive_material  # noqa: E402
from dem.run_loop import advance  # noqa: E402
from calving_receivers import Receivers  # noqa: E402

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 200.0
dt = float(sys.argv[2]) if len(sys.argv) > 2 else 9.4e-5
g = 9.81
mat = O.materials.append(cohesive_material(1e9, 0.25, 940.0, 0.4, label="ice"))
b = utils.sphere((0, 100, 1), 0.3, material=mat)
b.state.blockedDOFs = "zXY"
body = O.bodies.append(b)
O.engines = cohesive_engines(1.0, 0.0)
for e in O.engines:
    if isinstance(e, NewtonIntegrator):
        e.gravity = (0, -g, 0)
O.dt = dt
steps = max(1, int(round(1.0 / (rate * dt))))
receivers = Receivers(["probe"], [body], steps * dt)
rows = []
for _ in range(50):
    advance(steps)
    rows.append(receivers.sample())
print("RESULT " + json.dumps({
    "g": g, "interval": steps * dt, "steps_per_sample": steps, "time": O.time,
    "ax": [r["probe_ax"] for r in rows], "ay": [r["probe_ay"] for r in rows], "az": [r["probe_az"] for r in rows],
    "y": [r["probe_y"] for r in rows], "vy_final": O.bodies[body].state.vel[1],
}), flush=True)
