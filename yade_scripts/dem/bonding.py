"""Bonding a packing and imposing the beam law (Eq. 19) on every bond.
"""
from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade import utils
from yade.minieigenHP import Vector3

from dem.beam_law import beam_properties, beam_strengths
from dem.breakage import bond_distance, esys_adhesions, esys_thresholds


def is_bond(i):
    return isinstance(i.phys, CohFrictPhys) and not i.phys.cohesionBroken


def create_bonds(pairs=None):
    """Create the cohesive interactions, then set the detection range back to contact.

    pairs None: one step at a vanishing time step, in which YADE bonds every pair within the detection
    range without moving anything. pairs a list of body-id pairs (the packer's bond list): exactly those
    pairs, each with its own gap, and no other. YADE's Ip2 makes a new interaction cohesive (and stores
    the pair's initial orientation) while setCohesionNow is on; it is switched off before the first step,
    so that no pair outside the list becomes a bond then.
    """
    collider, interaction_loop = O.engines[1], O.engines[2]
    if pairs is None:
        dt_run = O.dt
        O.dt = 1e-30
        O.step()
        O.dt = dt_run
    else:
        cohesion = interaction_loop.physDispatcher.functors[0]
        cohesion.setCohesionNow = True
        for a, b in pairs:
            utils.createInteraction(int(a), int(b))
        cohesion.setCohesionNow = False
    collider.boundDispatcher.functors[0].aabbEnlargeFactor = 1.0
    interaction_loop.geomDispatcher.functors[0].interactionDetectionFactor = 1.0


def bond_packing(E, nu, cohesion, tan_angle, criterion, pairs=None, esys_truncated=1.0):
    """Bond the packing and impose the beam law exactly on each bond.

    Must be called once the engines from `cohesive_engines` are in O.engines. The bonds are the listed
    `pairs` (the packer's bond list, see create_bonds) or, without a list, every pair within the
    detection range. Then per bond: beam stiffnesses (Eq. 19), strengths (Eq. 18 in forces), and the equilibrium
    penetration `unp` set to the present overlap so bonds across small gaps start stress-free.
    The adhesions depend on `criterion` (yade, eq17, esys; `esys_truncated`: ESyS's `truncated`).
    Returns the number of bonds.
    """
    create_bonds(pairs)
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
