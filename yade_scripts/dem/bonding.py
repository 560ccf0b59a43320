"""Bonding a packing and imposing the beam law (Eq. 19) on every bond.
"""
from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade.minieigenHP import Vector3

from dem.beam_law import beam_properties, beam_strengths
from dem.breakage import bond_distance, esys_adhesions, esys_thresholds


def is_bond(i):
    return isinstance(i.phys, CohFrictPhys) and not i.phys.cohesionBroken


def create_bonds():
    """One step at a vanishing time step: YADE creates a cohesive interaction for every pair within the
    detection range without moving anything; the detection range then goes back to contact."""
    dt_run = O.dt
    O.dt = 1e-30
    O.step()
    O.dt = dt_run
    O.engines[1].boundDispatcher.functors[0].aabbEnlargeFactor = 1.0
    O.engines[2].geomDispatcher.functors[0].interactionDetectionFactor = 1.0


def bond_packing(E, nu, cohesion, tan_angle, criterion, esys_truncated=1.0):
    """Bond every pair within the detection range and impose the beam law exactly on each bond.

    Must be called once the engines from `cohesive_engines` are in O.engines. Runs one step at a
    vanishing time step so that YADE creates the cohesive interactions without moving anything,
    then per bond: beam stiffnesses (Eq. 19), strengths (Eq. 18 in forces), and the equilibrium
    penetration `unp` set to the present overlap so bonds across small gaps start stress-free.
    The adhesions depend on `criterion` (yade, eq17, esys; `esys_truncated`: ESyS's `truncated`).
    Returns the number of bonds.
    """
    create_bonds()
    count = 0
    for i in O.interactions:
        if not isinstance(i.phys, CohFrictPhys):
            continue
        r1, r2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
        beam = beam_properties(E, nu, r1, r2)
        strength = beam_strengths(cohesion, beam)
        p = i.phys
        p.kn, p.ks, p.kr, p.ktw = beam["kn"], beam["ks"], beam["kr"], beam["ktw"]
        p.unp = i.geom.penetrationDepth
        p.tangensOfFrictionAngle = tan_angle
        p.cohesionBroken = False
        if criterion == "yade":
            # YADE checks, every step in C++: tension -Fn > normalAdhesion; shear
            # |Fs| > shearAdhesion + Fn tan(phi) (Eq. 18 in forces). Moments never break a bond in 2023.02a.
            p.normalAdhesion, p.shearAdhesion = strength["Fr0"], strength["Fs0"]
        elif criterion == "esys":
            # ESyS's force-only rule is YADE's C++ test with ESyS's thresholds (exact, every step); the
            # moment terms of its rule are checked from Python (BondBook). ESyS sizes the beam from the
            # centre distance d0 at bonding, not R1+R2 (dem.breakage).
            d0 = bond_distance(r1, r2, p.unp)
            p.normalAdhesion, p.shearAdhesion = esys_adhesions(esys_thresholds(cohesion, tan_angle, d0),
                                                               esys_truncated)
        else:
            # Eq. 17 is checked from Python (BondBook); C++ must not break the bond first.
            p.normalAdhesion, p.shearAdhesion = 1e300, 1e300
        p.shearForce = Vector3(0, 0, 0)
        p.moment_bending = Vector3(0, 0, 0)
        p.moment_twist = Vector3(0, 0, 0)
        count += 1
    return count
