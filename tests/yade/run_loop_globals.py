"""run_until and advance leave the scene script's globals alone while a PyRunner is active.

YADE 2023.02a copies the locals of the Python frame that calls O.step() into __main__ whenever a
PyRunner runs; a plain function stepping the scene shows it (`leaked`). Prints `RESULT <json>`.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.engines import add_python_engine  # noqa: E402
from dem.run_loop import advance, run_until  # noqa: E402


class Ramp:
    def apply(self):
        pass


O.bodies.append(utils.sphere((0, 0, 0), 1.0))
O.engines = [ForceResetter(), NewtonIntegrator()]
add_python_engine("ramp", Ramp(), "apply", 1)
O.dt = 1e-3
# the run loop's own local names, as globals of a scene
n = reason = state = stop = chunk = todo = every = steps = "scene's own"


def plain_loop():
    n = "local of plain_loop"  # noqa: F841
    for _ in range(3):
        O.step()


reason_run, steps_run = run_until(5, lambda: {"step": float(O.iter)},
                                      [lambda s: "done" if s["step"] >= 20 else None], 100)
advance(7)
after_dem = {k: globals()[k] for k in ("n", "reason", "state", "stop", "chunk", "todo", "every", "steps")}
plain_loop()
print("RESULT " + json.dumps({"after_dem": after_dem, "leaked": n, "stop_reason": reason_run,
                              "steps": steps_run, "iter": O.iter}), flush=True)
