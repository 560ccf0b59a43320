"""Inside YADE: the compression scene up to its records, then timed steps per variant (analysis/cost/profile_scene.py).

    yade -n -j1 -x analysis/cost/yade_profile.py PACKING PARAMS_JSON STEPS

Prints lines `PROFILE ...` only.
"""
import os
import sys
import time

from yade import timing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
SCENE = os.path.join(ROOT, "yade_scripts", "uniaxial_compression.py")
packing, params, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.argv = [SCENE, "--packing", packing, "--params", params, "--out", os.devnull]
source = open(SCENE).read().split("# --- what is measured")[0]   # the scene as built, before its records
exec(compile(source, SCENE, "exec"))   # noqa: S102  (the project's own scene script)


def timed(n):
    start = time.perf_counter()
    for _ in range(n):
        O.step()
    return (time.perf_counter() - start) / n


def engine(label):
    return next(e for e in O.engines if getattr(e, "label", "") == label)


O.step()
O.timingEnabled = True
base = timed(steps)
total = sum(e.execTime for e in O.engines) or 1
print(f"PROFILE engine_model {p['engine_model']}, {len(O.bodies)} bodies, {len(O.interactions)} interactions; "
      f"{steps} steps at {1e3 * base:.3f} ms per step (O.timingEnabled)")
for e in O.engines:
    print(f"PROFILE   {type(e).__name__ + (' ' + e.label if e.label else ''):<48} {100 * e.execTime / total:6.1f} %")
O.timingEnabled = False
timing.reset()
reference = timed(steps)
print(f"PROFILE {'variant':<56} {'ms/step':>8} {'x scene':>8}")
print(f"PROFILE {'the scene as it runs':<56} {1e3 * reference:>8.3f} {1.0:>8.2f}")
collider = engine("collider")
law = next(f for f in O.engines[2].lawDispatcher.functors if type(f).__name__.startswith("Law2_ScGeom6D"))
verlet = collider.verletDist   # YADE's default -0.5: half the smallest radius
variants = [
    ("collider verletDist 0.1 x rmin (default 0.5 x)", lambda: setattr(collider, "verletDist", -0.1),
     lambda: setattr(collider, "verletDist", verlet)),
    ("collider verletDist 1.0 x rmin", lambda: setattr(collider, "verletDist", -1.0),
     lambda: setattr(collider, "verletDist", verlet)),
    ("the law's total form (useIncrementalForm False)", lambda: setattr(law, "useIncrementalForm", False),
     lambda: setattr(law, "useIncrementalForm", True)),
    ("energy tracking off (O.trackEnergy False)", lambda: setattr(O, "trackEnergy", False),
     lambda: setattr(O, "trackEnergy", True)),
    ("the ramp's PyRunner every 100 steps", lambda: setattr(engine("ramp_runner"), "iterPeriod", 100),
     lambda: setattr(engine("ramp_runner"), "iterPeriod", 10)),
]
if any(getattr(e, "label", "") == "esys_rule_runner" for e in O.engines):
    variants.append(("without ESyS's rule (its PyRunner dead; nothing breaks here)",
                     lambda: setattr(engine("esys_rule_runner"), "dead", True),
                     lambda: setattr(engine("esys_rule_runner"), "dead", False)))
for name, on, off in variants:
    on()
    t = timed(steps)
    off()
    print(f"PROFILE {name:<56} {1e3 * t:>8.3f} {t / reference:>8.2f}")
again = timed(steps)
print(f"PROFILE {'the scene again (drift of the machine)':<56} {1e3 * again:>8.3f} {again / reference:>8.2f}")
