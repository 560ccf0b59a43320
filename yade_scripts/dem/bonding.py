"""Bonding a packing and imposing the beam law (Eq. 19) on every bond.
"""
from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade import utils
from yade.minieigenHP import Vector3

from dem.beam_law import beam_properties, beam_strengths
from dem.bond_book import BondBook
from dem.breakage import bond_distance, esys_adhesions, esys_params, esys_thresholds
from dem.engines import add_python_engine
from dem.esys_model import ESYS, MomentRule, esys_beam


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


def bond_packing(E, nu, cohesion, tan_angle, criterion, pairs=None, esys_truncated=1.0, engine_model="yade"):
    """Bond the packing and impose the beam law exactly on each bond.

    Must be called once the engines from `cohesive_engines` are in O.engines. The bonds are the listed
    `pairs` (the packer's bond list, see create_bonds) or, without a list, every pair within the
    detection range. Then per bond: beam stiffnesses (Eq. 19; `engine_model` esys: ESyS's beam from the centre
    distance d0 with its halved bending moment, dem.esys_model), strengths (Eq. 18 in forces), and the equilibrium
    penetration `unp` set to the present overlap so bonds across small gaps start stress-free.
    The adhesions depend on `criterion` (yade, eq17, esys; `esys_truncated`: ESyS's `truncated`); engine_model
    esys always takes ESyS's (its moments are then MomentRule's). Returns the number of bonds.
    """
    create_bonds(pairs)
    esys_model = engine_model == ESYS
    count = 0
    for i in O.interactions:
        if not isinstance(i.phys, CohFrictPhys):
            continue
        r1, r2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
        p = i.phys
        p.unp = i.geom.penetrationDepth
        beam = esys_beam(E, nu, bond_distance(r1, r2, p.unp)) if esys_model else beam_properties(E, nu, r1, r2)
        p.kn, p.ks, p.kr, p.ktw = beam["kn"], beam["ks"], beam["kr"], beam["ktw"]
        p.tangensOfFrictionAngle = tan_angle
        p.cohesionBroken = False
        if criterion == "esys" or esys_model:
            # ESyS's force-only rule is YADE's C++ test with ESyS's thresholds (exact, every step); the
            # moment terms of its rule are checked from Python (BondBook, MomentRule). ESyS sizes the beam from
            # the centre distance d0 at bonding, not R1+R2 (dem.breakage).
            d0 = bond_distance(r1, r2, p.unp)
            p.normalAdhesion, p.shearAdhesion = esys_adhesions(esys_thresholds(cohesion, tan_angle, d0),
                                                               esys_truncated)
        elif criterion == "yade":
            # YADE checks, every step in C++: tension -Fn > normalAdhesion; shear
            # |Fs| > shearAdhesion + Fn tan(phi) (Eq. 18 in forces). Moments never break a bond in 2023.02a.
            strength = beam_strengths(cohesion, beam)
            p.normalAdhesion, p.shearAdhesion = strength["Fr0"], strength["Fs0"]
        else:
            # Eq. 17 is checked from Python (BondBook); C++ must not break the bond first.
            p.normalAdhesion, p.shearAdhesion = 1e300, 1e300
        p.shearForce = Vector3(0, 0, 0)
        p.moment_bending = Vector3(0, 0, 0)
        p.moment_twist = Vector3(0, 0, 0)
        count += 1
    return count


def bonded_network(p, E, nu, cohesion, tan_angle, friction, pairs):
    """Bond the packing with the run's model and breaking rule; return (bonds made, BondBook, MomentRule or None).

    `p['engine_model']` yade: YADE's CohFrictPhys conventions and `p['criterion']` (yade: C++ forces only; eq17,
    esys: checked from Python every eq17_every / esys_every steps, BondBook). esys: ESyS-Particle's beam and its
    whole rule with the moments (MomentRule, every step; `esys_rule` scheduled or every_step; a Checkpoint carries
    its state).
    """
    engine_model = p.get("engine_model", "yade")
    criterion = "esys" if engine_model == ESYS else p.get("criterion", "yade")
    esys = esys_params(dict(p, criterion=criterion))
    count = bond_packing(E, nu, cohesion, tan_angle, criterion, pairs, esys["esys_truncated"], engine_model)
    book = BondBook(E, nu, cohesion, tan_angle, friction, criterion, engine_model=engine_model, **esys)
    rule = None
    if engine_model == ESYS:
        if esys["esys_beta1"] != 1.0 or esys["esys_beta2"] != 1.0 or esys["esys_truncated"] < 1.0:
            raise SystemExit("engine_model esys applies ESyS's rule with BrittleBeamPrms' own beta1 = beta2 = 1 and "
                             "truncated >= 1")
        rule = MomentRule(cohesion, tan_angle, friction, margin=p["esys_rule_margin"],
                          max_interval=int(p["esys_rule_max_interval"]),
                          index_growth=p["esys_rule_index_growth"],
                          index_growth_intact=p["esys_rule_index_growth_intact"],
                          index_growth_near=p["esys_rule_index_growth_near"], near_steps=int(p["esys_rule_near_steps"]),
                          safety=p["esys_rule_safety"],
                          every_step=p["esys_rule"] == "every_step")
        add_python_engine("esys_rule", rule, "step", 1)
    else:
        book.install_check(p)
    return count, book, rule
