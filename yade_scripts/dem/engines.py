"""Engine lists and the Python hooks that scenes add to them.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)


def cohesive_engines(detection_factor, damping, extra_bound=(), extra_geom=(), rotations=True):
    """Engine list of a bonded scene: collider, beam law, wall law, integrator (no gravity)."""
    return [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=detection_factor, label="bo1s")]
                              + list(extra_bound), label="collider"),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=detection_factor, label="ig2ss")]
            + list(extra_geom),
            [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False,
                                                      label="ip2coh"),
             Ip2_FrictMat_FrictMat_FrictPhys()],
            [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=False,
                                                       label="law"),
             Law2_ScGeom_FrictPhys_CundallStrack()],
        ),
        NewtonIntegrator(damping=damping, kinSplit=True, label="newton"),
    ]


def add_python_engine(name, obj, method, every):
    """Run `obj.method()` every `every` steps from YADE's engine loop (PyRunner sees __main__ only)."""
    import __main__
    setattr(__main__, name, obj)
    O.engines = O.engines + [PyRunner(iterPeriod=every, command=f"{name}.{method}()", label=name + "_runner")]


def viscous_drag_engines(ids, viscosity, bins=16):
    """The study's LinDampingPrms (force -viscosity m v on every particle) as LinearDragEngines.

    NewtonIntegrator has only YADE's local (non-viscous) damping. LinearDragEngine applies
    F = -6 pi nu r v, proportional to r rather than to the mass, so the particles are binned
    geometrically by radius and each bin gets nu = viscosity sum(m)/(6 pi sum(r)): every bin's total
    drag coefficient is viscosity x its mass. Returns (engines, largest relative error of one
    particle's drag coefficient against viscosity m).
    """
    if viscosity <= 0 or not ids:
        return [], 0.0
    radii = {i: O.bodies[i].shape.radius for i in ids}
    lo, hi = min(radii.values()), max(radii.values())
    span = math.log(hi / lo) if hi > lo else 1.0
    groups = {}
    for i, r in radii.items():
        k = min(bins - 1, int(bins * math.log(r / lo) / span)) if hi > lo else 0
        groups.setdefault(k, []).append(i)
    engines, worst = [], 0.0
    for k, members in sorted(groups.items()):
        mass = sum(O.bodies[i].state.mass for i in members)
        nu = viscosity * mass / (6.0 * math.pi * sum(radii[i] for i in members))
        for i in members:
            worst = max(worst, abs(6.0 * math.pi * nu * radii[i] / (viscosity * O.bodies[i].state.mass) - 1.0))
        engines.append(LinearDragEngine(ids=members, nu=nu, label=f"drag{k}"))
    return engines, worst
