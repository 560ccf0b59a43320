"""run_until's progress lines on the real YADE: one free sphere, a sampled load and bond count, a stop criterion
planned for step 40 within a step cap of 100 (the nearer end), and a run without a Progress (the step cap and every
number of the state). The lines go to stdout as in a run's log; prints `RESULT <json>` last.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.log import Progress  # noqa: E402
from dem.run_loop import run_until  # noqa: E402

O.bodies.append(utils.sphere((0, 0, 0), 1.0))
O.engines = [ForceResetter(), NewtonIntegrator()]
O.dt = 1e-3
BONDS = 7


def sample():
    return {"step": O.iter, "time": O.time, "load": 2.5 * O.iter, "bonds_intact": BONDS}


progress = Progress(shown=["load", "bonds_intact"], ends=[lambda s: (s["step"], 40, "end at step 40")])
planned = run_until(5, sample, [lambda s: "done" if s["step"] >= 40 else None], 100, progress_every=2,
                    progress=progress)
plain = run_until(5, sample, [], 120, progress_every=2)
print("RESULT " + json.dumps({"planned": planned, "plain": plain}), flush=True)
