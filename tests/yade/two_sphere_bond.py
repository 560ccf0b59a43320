"""Two bonded spheres loaded in one mode; prints `RESULT {json}` with measured and predicted values.

    yade -n -j1 -x tests/yade/two_sphere_bond.py <mode> <yade|eq17|esys|esys_model|esys_model_every> [break] [key=value ...]

mode: axial, shear, bending, twisting (pure modes), or bending_tension, shear_tension, shear_compression
(two modes at once, loaded proportionally so that each takes half of ESyS's failure budget; for
shear_compression the compression doubles ESyS's shear strength). key=value: tan_angle (default 0.5),
gap (sphere 2 starts at (1 + gap)(r1 + r2); default 0), break_steps (steps to the predicted break,
default 20000), reach (give up after reach x break_steps steps; default 3).

Sphere 1 is fixed; sphere 2 is driven kinematically (its other DOFs blocked except one that the mode
cannot excite, so that the pair stays dynamic and YADE computes it). Without `break` the stiffness is
measured after a small imposed displacement/rotation; with `break` the load is increased until the
bond breaks and the largest load carried is reported. esys_model: engine_model esys (ESyS's beam from d0 with its
bending moment 0.5 kb theta, its rule applied by MomentRule, scheduled; esys_model_every: every step).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "..", "..", "yade_scripts"))
from dem.beam_law import beam_properties, beam_strengths  # noqa: E402
from dem.bond_book import BondBook  # noqa: E402
from dem.bonding import bond_packing, bonded_network  # noqa: E402
from dem.breakage import esys_stresses, esys_thresholds  # noqa: E402
from dem.engines import cohesive_engines  # noqa: E402
from dem.esys_model import esys_beam  # noqa: E402
from dem.materials import cohesive_material  # noqa: E402

mode, criterion = sys.argv[1], sys.argv[2]
to_break = "break" in sys.argv[3:]
options = dict(a.split("=", 1) for a in sys.argv[3:] if "=" in a)
E, nu, C, rho = 1e9, 0.25, 1e6, 2000.0
tan_angle = float(options.get("tan_angle", 0.5))
gap = float(options.get("gap", 0.0))
# m/s or rad/s are set so that the predicted break comes after BREAK_STEPS steps (a load increment of
# 1/BREAK_STEPS of the strength per step) and the stiffness test stays far below the strength
BREAK_STEPS = int(options.get("break_steps", 20000))
reach = float(options.get("reach", 3.0))
r1, r2 = 1.0e-3, 1.6e-3
d0 = (1.0 + gap) * (r1 + r2)

mat = O.materials.append(cohesive_material(E, nu, rho, 0.4))
s1 = O.bodies.append(utils.sphere((0, 0, 0), r1, material=mat, fixed=True))
s2 = O.bodies.append(utils.sphere((d0, 0, 0), r2, material=mat))
O.engines = cohesive_engines(1.0 + 2.0 * gap + 0.01, 0.0)
O.dt = 1e-8
esys_model = criterion.startswith("esys_model")
if esys_model:
    run = {"engine_model": "esys", "esys_rule": "every_step" if criterion == "esys_model_every" else "scheduled",
           "esys_rule_margin": 0.1, "esys_rule_index_growth": 0.02, "esys_rule_index_growth_intact": 0.005,
           "esys_rule_index_growth_near": 0.1, "esys_rule_near_steps": 50, "esys_rule_max_interval": 200,
           "esys_rule_safety": 2.0}
    bonds, book, rule = bonded_network(run, E, nu, C, tan_angle, 0.4, None)
    beam = esys_beam(E, nu, d0)  # the stiffnesses YADE applies: kr = 0.5 kb (ESyS's moment 0.5 kb theta)
else:
    bonds = bond_packing(E, nu, C, tan_angle, criterion)
    book = BondBook(E, nu, C, tan_angle, 0.4, criterion)
    book.install_check({"eq17_every": 1, "esys_every": 1})
    beam = beam_properties(E, nu, r1, r2)  # stiffnesses: the YADE beam (R1 + R2), whatever the criterion
if criterion == "esys" or esys_model:
    esys = esys_thresholds(C, tan_angle, d0)
    strength = {"Fr0": esys["Fn0"], "Fs0": esys["Fs0"], "Mb0": esys["Mb0"], "Mt0": esys["Mt0"]}
else:
    strength = beam_strengths(C, beam)
b = O.bodies[s2]
T = BREAK_STEPS * O.dt


def rate(stiffness, threshold, share=1.0):
    """Speed that brings `stiffness` x displacement to `share` x threshold after BREAK_STEPS steps; a
    threshold of inf (tan phi = 0 in tension) is replaced by C A, the scale it is compared with."""
    if not math.isfinite(threshold):
        threshold = strength["Fs0"]
    return share * threshold / (beam[stiffness] * T)


# blocked DOFs (the driven ones included; the one left free is not excited by the mode), the load
# reported, its stiffness and the predicted strength (the load at the break)
if mode == "axial":
    blocked, load_kind, stiffness, predicted = "xyzXY", "axial", "kn", strength["Fr0"]
    b.state.vel = Vector3(rate("kn", strength["Fr0"]), 0, 0)
elif mode == "shear":
    blocked, load_kind, stiffness, predicted = "xyzYZ", "shear", "ks", strength["Fs0"]
    b.state.vel = Vector3(0, rate("ks", strength["Fs0"]), 0)
elif mode == "bending":
    blocked, load_kind, stiffness, predicted = "xyzYZ", "bending", "kr", strength["Mb0"]
    # rotate about z and translate with the contact point so that no shear displacement arises
    w = rate("kr", strength["Mb0"])
    b.state.angVel = Vector3(0, 0, w)
    b.state.vel = Vector3(0, w * r2, 0)
elif mode == "twisting":
    blocked, load_kind, stiffness, predicted = "xyzXY", "twisting", "ktw", strength["Mt0"]
    b.state.angVel = Vector3(rate("ktw", strength["Mt0"]), 0, 0)
elif mode == "bending_tension":
    # ESyS's normal term Fn/Fn0 + |Mb|/Mb0 reaches 1 after BREAK_STEPS with half from each: Fn = Fn0/2
    blocked, load_kind, stiffness, predicted = "xyzYZ", "axial", None, 0.5 * strength["Fr0"]
    w = rate("kr", strength["Mb0"], 0.5)
    b.state.angVel = Vector3(0, 0, w)
    b.state.vel = Vector3(rate("kn", strength["Fr0"], 0.5), w * r2, 0)
elif mode == "shear_tension":
    # ESyS: |Fs|/Fs0 > 1 - Fn/Fn0; both grow to 1/2 after BREAK_STEPS: |Fs| = Fs0/2 = C A (1 - Fn/Fn0)
    blocked, load_kind, stiffness, predicted = "xyzYZ", "shear", None, 0.5 * strength["Fs0"]
    b.state.vel = Vector3(rate("kn", strength["Fr0"], 0.5), rate("ks", strength["Fs0"], 0.5), 0)
elif mode == "shear_compression":
    # compression Fc = Fn0 t/T and shear Fs = 2 Fs0 t/T: |Fs|/Fs0 = 1 + Fc/Fn0 at t = T, |Fs| = 2 Fs0
    blocked, load_kind, stiffness, predicted = "xyzYZ", "shear", None, 2.0 * strength["Fs0"]
    b.state.vel = Vector3(-rate("kn", strength["Fr0"]), rate("ks", strength["Fs0"], 2.0), 0)
else:
    raise SystemExit(f"unknown mode {mode}")
b.state.blockedDOFs = blocked


def phys():
    i = O.interactions[s1, s2]
    if i is None or not i.isReal or i.phys.cohesionBroken:
        return None
    return i


def load(i):
    p = i.phys
    return {"axial": p.normalForce.norm(), "shear": p.shearForce.norm(), "bending": p.moment_bending.norm(),
            "twisting": p.moment_twist.norm()}[load_kind]


result = {"mode": mode, "criterion": criterion, "bonds": bonds, "tan_angle": tan_angle, "gap": gap, "beam": beam,
          "predicted_strength": predicted, "C_A": strength["Fs0"],
          "normal_adhesion": O.interactions[s1, s2].phys.normalAdhesion}
if not to_break:
    steps = BREAK_STEPS // 50
    for _ in range(steps):
        O.step()
    result["predicted_stiffness"] = beam[stiffness]
    result["measured_stiffness"] = load(phys()) / (b.state.vel.norm() if load_kind in ("axial", "shear")
                                                   else b.state.angVel.norm()) / (steps * O.dt)
else:
    carried, esys_normal, esys_shear = 0.0, 0.0, 0.0
    chunk = max(1, int(BREAK_STEPS / 2000))
    broken = False
    previous = None
    while O.iter < reach * BREAK_STEPS:
        for _ in range(chunk):  # O.step(), not O.run(n, True), which waits ~40 ms per call
            O.step()
        i = phys()
        if i is None:
            broken = True
            break
        value = load(i)
        if criterion == "esys" or esys_model:  # ESyS's two terms at the last intact state, from the measured loads
            p = i.phys
            e = esys_thresholds(C, tan_angle, d0)
            esys_normal, esys_shear = esys_stresses(-p.normalForce.dot(i.geom.normal), p.shearForce.norm(),
                                                    p.moment_twist.norm(), p.moment_bending.norm(), e)
        if previous is not None:
            result["step_increment"] = abs(value - previous)  # load added per chunk
        previous = value
        carried = max(carried, value)
    result["broken"] = broken
    result["carried"] = carried
    result["steps"] = O.iter
    result["esys_normal"], result["esys_shear"] = esys_normal, esys_shear
print("RESULT " + json.dumps(result), flush=True)
