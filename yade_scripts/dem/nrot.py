"""Non-rotational bonds: the study's NRotBondPrms (Section 3.3.2), used by the stretching scene.

ESyS-Particle's rules (Model/BondedInteraction.cpp, Model/FrictionInteraction.cpp) imposed on
CohFrictPhys with the moment law switched off (CohFrictMat momentRotationLaw=False).
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade.minieigenHP import Vector3

from bounds import nrot_bond_stiffness  # noqa: E402,F401  (plain Python, shared with analysis/)

from dem.beam_law import beam_properties
from dem.bonding import create_bonds


def nrot_friction_stiffness(modulus, r1, r2):
    """NRotFrictionPrms with scaling=True: normalK and shearK are multiplied by (R1+R2)/2 (ESyS)."""
    return modulus * 0.5 * (r1 + r2)


def nrot_material(normal_k, shear_k, density, friction, rotations=False, label="nrot"):
    """CohFrictMat for NRot bonds and the frictional contacts between unbonded particles.

    Contacts formed after bonding get YADE's kn = 2 E R1 R2/(R1+R2) and ks = poisson kn: with
    young = normalK and poisson = shearK/normalK that is ESyS's NRotFrictionPrms for equal radii and
    between 0.75 and 1 of it for radius ratios up to 3. `rotations=True` (the benchmark's rotational
    law) switches the moment law on; bonds then also get bending and twisting springs.
    """
    return CohFrictMat(young=normal_k, poisson=shear_k / normal_k, density=density,
                       frictionAngle=math.atan(friction), normalCohesion=1e300, shearCohesion=1e300,
                       isCohesive=True, fragile=True, momentRotationLaw=bool(rotations),
                       etaRoll=-1, etaTwist=-1, label=label)


def nrot_bond_packing(normal_k, break_distance, rotations=False, pairs=None):
    """Bond the packing with NRotBondPrms springs; return the bonded pairs.

    Call once the engines are in O.engines. The bonds are the listed `pairs` (the packer's bond list)
    or every pair within the detection range (bonding.create_bonds, as in `bond_packing`). Per bond: kn = normalK (R1+R2)/4, no shear spring (ks = 0), no moments (kr = ktw
    = 0; with `rotations` the beam values of Eq. 19 with E = normalK, for the benchmark only), stress-
    free at the initial distance d0 (unp = R1+R2-d0), and ESyS's break rule: broken when
    d - (R1+R2) > breakDistance (R1+R2), i.e. YADE's tension threshold
    normalAdhesion = kn (d - d0) at that d = kn (breakDistance (R1+R2) + R1+R2-d0).
    """
    create_bonds(pairs)
    pairs = []
    for i in O.interactions:
        if not isinstance(i.phys, CohFrictPhys):
            continue
        r1, r2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
        p = i.phys
        p.kn = nrot_bond_stiffness(normal_k, r1, r2)
        p.ks = 0.0
        if rotations:
            beam = beam_properties(normal_k, 0.25, r1, r2)
            p.kr, p.ktw = beam["kr"], beam["ktw"]
        else:
            p.kr = p.ktw = 0.0
        p.unp = i.geom.penetrationDepth
        p.normalAdhesion = p.kn * (break_distance * (r1 + r2) + i.geom.penetrationDepth)
        p.shearAdhesion = 1e300
        p.cohesionBroken = False
        p.shearForce = Vector3(0, 0, 0)
        p.moment_bending = Vector3(0, 0, 0)
        p.moment_twist = Vector3(0, 0, 0)
        pairs.append((i.id1, i.id2))
    return pairs


def nrot_network_time_step(contact_young=None, rotations=False):
    """Critical time step of a central-spring network with kinematic (clamped) particles in it.

    `network_time_step` drops every pair with a non-dynamic member, so a particle bonded to a clamp
    loses that spring from its Gershgorin row; here the row of dynamic particle i is
    sum_j k_ij (1/m_i + [j dynamic]/sqrt(m_i m_j)), and dt < 2/sqrt(max row). k_ij is the larger of the
    bond's kn and, with `contact_young`, the kn YADE gives a contact formed between the same two
    particles later (2 E R1 R2/(R1+R2)), so the bound still holds once bonds turn into contacts.
    With `rotations` the rotational rows (kr, ktw and the moments of inertia) are included too.
    """
    rows = {}
    for i in O.interactions:
        p = i.phys
        if type(p) is not CohFrictPhys or p.cohesionBroken:
            continue
        ids = (i.id1, i.id2)
        bodies = [O.bodies[k] for k in ids]
        k = p.kn
        if contact_young is not None:
            r1, r2 = bodies[0].shape.radius, bodies[1].shape.radius
            k = max(k, 2.0 * contact_young * r1 * r2 / (r1 + r2))
        for me, other in ((0, 1), (1, 0)):
            b, o = bodies[me], bodies[other]
            if not b.dynamic:
                continue
            m = b.state.mass
            row = k * (1.0 / m + (1.0 / math.sqrt(m * o.state.mass) if o.dynamic else 0.0))
            rows[(ids[me], "t")] = rows.get((ids[me], "t"), 0.0) + row
            if rotations:
                inertia, other_inertia = b.state.inertia[0], o.state.inertia[0]
                k_rot = max(p.kr, p.ktw) + p.ks * b.shape.radius ** 2
                row = k_rot * (1.0 / inertia + (1.0 / math.sqrt(inertia * other_inertia) if o.dynamic else 0.0))
                rows[(ids[me], "r")] = rows.get((ids[me], "r"), 0.0) + row
    lam = max(rows.values(), default=0.0)
    return 2.0 / math.sqrt(lam) if lam > 0 else float("inf")
