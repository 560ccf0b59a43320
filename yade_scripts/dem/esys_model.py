"""ESyS-Particle 2.3.5's model in YADE (`engine_model: esys`): the study's engine's beam, breaking rule, contacts,
wall contacts and clamps, on YADE's CohFrictPhys.

Read from ESyS's source (github danielfrascarelli/esys-particle, AC_INIT 2.3.5), see also dem.breakage:
- beam (BrittleBeamPrms, meanR_scaling): sized from the centre distance d0 at bonding, Rb = d0/2, L = d0
  (Model/RotBondedInteraction.cpp:135-156): kn = E A/L, ks = G A/L, kb = E I/L, kt = G J/L.
- moments (Model/ARotBondedInteraction.cpp:372, 408): twisting kt theta, bending **0.5 kb theta**
  (`Mbp = Vec3(-0.5*m_kb*sita*s_fai, 0.5*m_kb*sita*c_fai, 0)`). YADE applies kr theta, so kr = 0.5 kb.
- bond energies (ARotBondedInteraction.cpp:451-475, the field savers e_pot_normal, _shear, _twist, _bend):
  0.5 F^2/k per mode with ESyS's own k. The bending one, 0.5 Mb^2/kb, is half the work the moment stores
  (0.5 Mb^2/(0.5 kb)): `bending_energies` gives both; records' E_bending is ESyS's, E_bending_unreported the other
  half (a term of the energy balance).
- breaking (RotBondedInteraction.cpp:208-211): Fn/Fn0 + Mb/Mb0 + |Fs|/Fs0 + Mt/Mt0 > 1 (with truncated >= 1;
  Fn signed, tension > 0), every step: `MomentRule`.
- unbonded contacts (FrictionPrms, Model/RotFricInteraction.cpp:77, 133): kn = pi E (R1+R2)/4,
  ks = pi G (R1+R2)/4: `contact_young`.
- wall contacts (NRotElasticWallPrms, Model/EWallInteraction.hpp:33): k = pi R normalK: `wall_young`,
  `preset_wall_contacts`.
- clamps (NRotBondedWallPrms, Model/BWallInteraction.hpp:20-40): each clamp particle glued to its wall by a spring
  k = pi R normalK in x, y and z: `clamp_springs`.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade import utils
from yade.minieigenHP import Vector3

from dem.breakage import bond_distance, break_bond, esys_thresholds

ESYS = "esys"


def esys_beam(E, nu, d0):
    """ESyS's beam of a bond made at centre distance d0: the stiffnesses YADE must apply (kr = 0.5 kb) and kb."""
    rb = 0.5 * d0
    area, inertia, polar = math.pi * rb ** 2, math.pi * rb ** 4 / 4.0, math.pi * rb ** 4 / 2.0
    shear_modulus = E / (2.0 * (1.0 + nu))
    kb = E * inertia / d0
    return {"kn": E * area / d0, "ks": shear_modulus * area / d0, "kr": 0.5 * kb, "ktw": shear_modulus * polar / d0,
            "kb": kb}


def contact_young(E, engine_model):
    """Young's modulus of the bonded particles' material: it sets only contacts made after bonding (and walls').

    YADE gives a contact kn = 2 E' R1 R2/(R1+R2); ESyS's FrictionPrms pi E (R1+R2)/4. E' = pi E/2 makes them equal
    for equal radii (a radius ratio 1.5 gives YADE's 0.96 of ESyS's, 3 gives 0.75); ks/kn = G/E in both.
    """
    return 0.5 * math.pi * E if engine_model == ESYS else E


def wall_young(normal_k, particle_young, engine_model, fallback):
    """Young's modulus of a wall whose contacts YADE makes itself, and whether they reach ESyS's k = pi R normalK.

    A wall contact's kn is 2 Ew Es r/(Ew + Es) (Ig2_Wall_Sphere_ScGeom gives both radii as the sphere's; a facet's,
    radius 2r, gives 4 Ew Es r/(2 Ew + Es)), at most 2 Es r. With Es = pi E/2 (`contact_young`) that is pi E r: ESyS's
    k for normalK = E (the compression platens),
    reached to 1e-6 with Ew = 1e6 Es. Stiffer walls (the Brazilian plates' normalK = 10 E) need their contacts
    preset (`preset_wall_contacts`). Returns (Ew, exact); with engine_model yade (`fallback`, False).
    """
    if engine_model != ESYS:
        return fallback, False
    target = 0.5 * math.pi * normal_k      # Ew Es/(Ew + Es) that gives kn = pi r normalK
    if target < particle_young * (1.0 - 1e-6):
        return particle_young * target / (particle_young - target), True
    return 1e6 * particle_young, target <= particle_young


def wall_k_per_radius(wall_young_, particle_young, normal_k, engine_model):
    """A wall contact's k / r: ESyS's pi normalK (engine_model esys), else YADE's 2 Ew Es/(Ew + Es)."""
    if engine_model == ESYS:
        return math.pi * normal_k
    return 2.0 * wall_young_ * particle_young / (wall_young_ + particle_young)


def preset_wall_contacts(wall, ids, normal_k):
    """Make wall-particle contacts with ESyS's k = pi R normalK before they touch; return how many.

    YADE computes a contact's kn once, when it is made, and from the materials (`wall_young`). The contacts made
    here keep theirs: the wall law (Law2_ScGeom_FrictPhys_CundallStrack, which only wall contacts use: the
    particles' own contacts are CohFrictPhys) gets neverErase, so an open contact stays, with zero force. Contacts
    YADE makes later with particles outside `ids` are set right by `fix_wall_contacts` at the next record.
    """
    for law in O.engines[2].lawDispatcher.functors:
        if type(law).__name__ == "Law2_ScGeom_FrictPhys_CundallStrack":
            law.neverErase = True
    count = 0
    for k in ids:
        i = O.interactions[wall, k] if O.interactions.has(wall, k) else utils.createInteraction(wall, k)
        i.phys.kn = math.pi * O.bodies[k].shape.radius * normal_k
        count += 1
    return count


def fix_wall_contacts(walls, normal_k):
    """Give ESyS's stiffness to wall contacts YADE made since the last call (outside the preset band); return how
    many."""
    fixed = 0
    for w in walls:
        for i in O.interactions.withBody(w):
            other = i.id2 if i.id1 == w else i.id1
            k = math.pi * O.bodies[other].shape.radius * normal_k
            if i.isReal and abs(i.phys.kn - k) > 1e-9 * k:
                i.phys.kn = k
                fixed += 1
    return fixed


def bending_energies(moment_squared, kr, engine_model):
    """(bending energy as the engine reports it, energy the bending spring stores): YADE 0.5 M^2/kr for both;
    ESyS 0.5 M^2/kb = 0.25 M^2/kr (kb = 2 kr) and the stored 0.5 M^2/kr."""
    stored = 0.5 * moment_squared / kr
    return (0.5 * stored if engine_model == ESYS else stored), stored


class MomentRule:
    """ESyS's breaking rule with the moments, applied by YADE's own per-step C++ test.

    ESyS breaks a bond when its index f = Fn/Fn0 + Mb/Mb0 + |Fs|/Fs0 + Mt/Mt0 exceeds 1 (dem.breakage; Fn tension
    > 0; with truncated >= 1). YADE's C++ tests every step -Fn > normalAdhesion (tension) and |Fs| > shearAdhesion +
    Fn tan(phi) (shear; Fn compression > 0, tan(phi) = Fs0/Fn0). With normalAdhesion = Fn0 (1 - b) and
    shearAdhesion = Fs0 (1 - b - t), b = Mb/Mb0, t = Mt/Mt0, the two tests are ESyS's rule exactly (the tension
    test its first half, the shear test the whole sum). The forces are YADE's of the step; b and t those of the
    bond's last refresh from here, scheduled per bond by how far it is from breaking:
    - a bond refreshed at index f is refreshed again after 1 + (1 - margin - f) / g steps (at most `max_interval`):
      before its index could pass 1 - margin growing by g per step. g is `index_growth_intact` until a refresh finds
      the first broken bond (no load has been redistributed yet; every bond is refreshed then), `index_growth` from
      then on, or `safety` x the fastest growth of a bond away from breaks (and in tension) measured lately
      (forgetting by DECAY a step) if that is faster; and `index_growth_near` for `near_steps` steps for the bonds of
      the two particles of a bond found broken (they are refreshed at once: the broken bond's load passes to them).
      A bond found above 1 at a refresh is broken there (from Python, as YADE's C++ would); one whose moments were
      more than a step old is counted (`esys_rule_late_breaks`, with the largest index found): it broke later than
      ESyS would break it;
    - a bond above 1 - margin is refreshed every step: near breaking it sees the moments of the last step, as in an
      every-step check. Compressed bonds (f < 0, however large their moments) wait longest.
    `every_step` refreshes every bond every step (the reference of the scheduled check): each bond then breaks at the
    step ESyS would break it, by C++ (forces, moments of the step before) or here (moments of the step). A bond found
    broken in shear gets the contacts' `friction` at once (YADE keeps the bond's tan(phi); BondBook resets it at
    records).
    """

    DECAY = 0.99   # per step: a measured growth rate's weight halves in about 70 steps

    def __init__(self, cohesion, tan_angle, friction, margin=0.1, max_interval=200, index_growth=0.02,
                 index_growth_intact=0.005, index_growth_near=0.1, near_steps=50, safety=2.0, every_step=False):
        self.cohesion, self.tan_angle, self.friction = cohesion, tan_angle, friction
        self.margin, self.max_interval, self.near_steps, self.safety = margin, max_interval, near_steps, safety
        self.growth = {"intact": index_growth_intact, "far": index_growth, "near": index_growth_near}
        self.near_steps_per_index = 1.0 / index_growth_near
        self.every_step = every_step
        self.stats = {"refreshes": 0, "steps": 0, "most_in_a_step": 0, "growth_max": 0.0, "late": 0,
                      "late_index_max": 0.0, "first_break": -1, "breaks_found": 0, "far_growth_max": 0.0}
        self.collect()

    def collect(self):
        """Take every intact bond of the scene with ESyS's thresholds from its d0; each is refreshed at the next
        step."""
        self.inter, self.fn0, self.fs0, self.inv_mb0, self.inv_mt0 = [], [], [], [], []
        for i in O.interactions:
            if type(i.phys) is CohFrictPhys and not i.phys.cohesionBroken:
                r1, r2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
                t = esys_thresholds(self.cohesion, self.tan_angle, bond_distance(r1, r2, i.phys.unp))
                self.inter.append(i)
                # tan(phi) = 0: Fn0 = Mb0 = inf, never in tension (1e300 x (1 - 0) stays 1e300)
                self.fn0.append(t["Fn0"] if math.isfinite(t["Fn0"]) else 1e300)
                self.fs0.append(t["Fs0"])
                self.inv_mb0.append(1.0 / t["Mb0"])
                self.inv_mt0.append(1.0 / t["Mt0"])
        self.pairs = [(i.id1, i.id2) for i in self.inter]
        self.phys = [i.phys for i in self.inter]
        self.inv_fn0 = [1.0 / f for f in self.fn0]
        self.inv_fs0 = [1.0 / f for f in self.fs0]
        n = len(self.inter)
        self.index, self.refreshed = [0.0] * n, [O.iter] * n
        self.due = {O.iter + 1: list(range(n))}
        self.normal0 = [Vector3(i.geom.normal) for i in self.inter]   # to tell tension from compression
        self.next_due, self.near_until = [O.iter + 1] * n, [-1] * n
        self.far_growth, self.far_growth_step = 0.0, O.iter
        by_particle = {}
        for k, i in enumerate(self.inter):
            by_particle.setdefault(i.id1, []).append(k)
            by_particle.setdefault(i.id2, []).append(k)
        self.neighbours = [[j for j in by_particle[i.id1] + by_particle[i.id2] if j != k]
                           for k, i in enumerate(self.inter)]

    HANDLES = ("inter", "phys")   # YADE objects: not pickled; found again by their pairs after a checkpoint's O.load

    def checkpoint_state(self):
        """What a Checkpoint saves: everything but the YADE handles (the schedule, the measured growth, the stats)."""
        return {k: v for k, v in self.__dict__.items() if k not in self.HANDLES}

    def restore_state(self, state):
        """After a checkpoint's O.load: the saved schedule, and each bond's interaction found again by its pair (a bond
        erased since is never refreshed again)."""
        self.__dict__.update(state)
        self.inter = [O.interactions[a, b] if O.interactions.has(a, b) else None for a, b in self.pairs]
        self.phys = [i.phys if i is not None and i.isReal else None for i in self.inter]
        for k, p in enumerate(self.phys):
            if p is None:
                self.next_due[k] = -1

    def _soon(self, j, soon):
        if self.next_due[j] > soon:
            self.next_due[j] = soon
            self.due.setdefault(soon, []).append(j)

    def _broken(self, k, now):
        """Bond k was found broken: its neighbours (the bonds of its two particles) take over its load now, so they
        are refreshed at the next step and scheduled with `index_growth_near` for `near_steps` steps. The first break
        ends the intact regime: every bond is refreshed at the next step (its wait was set for slower growth)."""
        soon = now + 1
        if self.stats["first_break"] < 0:
            self.stats["first_break"] = now
            for j, due in enumerate(self.next_due):
                if due >= 0:
                    self._soon(j, soon)
        self.stats["breaks_found"] += 1
        self.next_due[k] = -1
        for j in self.neighbours[k]:
            self.near_until[j] = now + self.near_steps
            self._soon(j, soon)

    def step(self):
        """Engine hook, every step: refresh the bonds due now (one loop, its names local: it is the rule's cost)."""
        now = O.iter
        todo = self.due.pop(now, None)
        if todo is None:
            return
        limit = 1.0 - self.margin
        st, due, index, refreshed, next_due, near_until = (self.stats, self.due, self.index, self.refreshed,
                                                           self.next_due, self.near_until)
        phys, inter, normal0 = self.phys, self.inter, self.normal0
        fn0, fs0, inv_fn0, inv_fs0, inv_mb0, inv_mt0 = (self.fn0, self.fs0, self.inv_fn0, self.inv_fs0,
                                                         self.inv_mb0, self.inv_mt0)
        every_step, max_interval = self.every_step, self.max_interval
        # bonds away from breaks: the configured growth, or `safety` x their growth measured lately (forgetting by
        # DECAY per step) if that is faster
        far_growth = self.far_growth * self.DECAY ** (now - self.far_growth_step)
        floor = self.growth["far"] if st["first_break"] >= 0 else self.growth["intact"]
        far = 1.0 / max(floor, self.safety * far_growth)
        near = self.near_steps_per_index
        measured = 0.0
        done = 0
        for k in todo:
            if next_due[k] != now:   # refreshed earlier than planned (a neighbour broke), or broken
                continue
            done += 1
            p = phys[k]
            if p.cohesionBroken:   # YADE broke it in shear: a contact now, with the study's friction at once
                p.tangensOfFrictionAngle = self.friction
                self._broken(k, now)
                continue
            b = p.moment_bending.norm() * inv_mb0[k]
            m = b + p.moment_twist.norm() * inv_mt0[k]
            p.normalAdhesion = fn0[k] * (1.0 - b)
            p.shearAdhesion = fs0[k] * (1.0 - m)
            # YADE's normal force is > 0 in compression; the bond's normal turns little before it breaks
            f = -p.normalForce.dot(normal0[k]) * inv_fn0[k] + p.shearForce.norm() * inv_fs0[k] + m
            elapsed = now - refreshed[k]
            if f > index[k] and index[k] < limit and elapsed > 0:   # a scheduled bond's growth
                growth = (f - index[k]) / elapsed
                if growth > st["growth_max"]:
                    st["growth_max"] = growth
                # away from breaks when it was scheduled, and in tension by now (a compressed bond's index swings with
                # its moments but is far from breaking)
                if growth > measured and f > 0.0 and near_until[k] < refreshed[k]:
                    measured = growth
            if f > 1.0:
                if not inter[k].isReal:   # erased by YADE in this step's tension test: its forces are frozen
                    self._broken(k, now)
                    continue
                # Above 1 with the moments of now: ESyS breaks it at this step. C++ has not (its moments were older,
                # or |Fs| = 0 exactly, which YADE's strict |Fs| > max(0, ...) never breaks): break it here.
                if index[k] < limit and elapsed > 1:   # a scheduled bond whose moments were more than a step old
                    st["late"] += 1
                    st["late_index_max"] = max(st["late_index_max"], f)
                break_bond(p, self.friction)
                self._broken(k, now)
                continue
            index[k], refreshed[k] = f, now
            if every_step or f >= limit:
                wait = 1
            else:
                wait = 1 + int((limit - f) * (near if near_until[k] >= now else far))
                if wait > max_interval:
                    wait = max_interval
            next_due[k] = now + wait
            later = due.get(now + wait)
            if later is None:
                due[now + wait] = [k]
            else:
                later.append(k)
        self.far_growth, self.far_growth_step = max(far_growth, measured), now
        st["far_growth_max"] = max(st["far_growth_max"], measured)
        st["refreshes"] += done
        st["steps"] += 1
        st["most_in_a_step"] = max(st["most_in_a_step"], done)

    def provenance(self):
        st = self.stats
        return {"esys_rule": "every step" if self.every_step else "scheduled by the distance to breaking",
                "esys_rule_margin": self.margin, "esys_rule_max_interval": self.max_interval,
                "esys_rule_index_growth": self.growth["far"], "esys_rule_index_growth_intact": self.growth["intact"],
                "esys_rule_index_growth_near": self.growth["near"], "esys_rule_near_steps": self.near_steps,
                "esys_rule_safety": self.safety, "esys_rule_far_growth_measured_max": st["far_growth_max"],
                "esys_rule_bonds": len(self.inter), "esys_rule_breaks_found": st["breaks_found"],
                "esys_rule_refreshes": st["refreshes"], "esys_rule_steps_with_refreshes": st["steps"],
                "esys_rule_most_refreshes_in_a_step": st["most_in_a_step"],
                "esys_rule_index_growth_per_step_seen_max": st["growth_max"],
                # bonds found above 1 at a scheduled refresh with moments more than a step old: broken late, then
                "esys_rule_late_breaks": st["late"], "esys_rule_late_index_max": st["late_index_max"],
                # the step a refresh first found a bond broken (-1: none); exact (+1) with every_step
                "esys_rule_first_break_found": st["first_break"]}


def clamp_springs(particles, anchors_side, normal_k, material):
    """ESyS's NRotBondedWallPrms in YADE: each clamp particle glued to a kinematic anchor by a spring k = pi R normalK
    in x, y and z; return the anchors' ids.

    An anchor is a sphere of the particle's radius 2 R outside it along `anchors_side` (+-1 along y), bonded to it
    by a CohFrictPhys with kn = ks = k (an isotropic spring for small rotations of the pair, as ESyS's three
    springs), stress-free at the start and unbreakable, no moments. Moving the anchors moves the wall. Anchors
    collide with nothing (groupMask 2, a mask the collider's avoidSelfInteractionMask keeps apart).
    """
    anchors = []
    cohesion = O.engines[2].physDispatcher.functors[0]   # Ip2_CohFrictMat_CohFrictMat_CohFrictPhys (create_bonds)
    cohesion.setCohesionNow = True
    for k in particles:
        b = O.bodies[k]
        r = b.shape.radius
        pos = b.state.pos + Vector3(0, anchors_side * 2.0 * r, 0)
        a = O.bodies.append(utils.sphere(tuple(pos), r, material=material, mask=2))
        O.bodies[a].dynamic = False
        i = utils.createInteraction(k, a)
        p = i.phys
        p.kn = p.ks = math.pi * r * normal_k
        p.kr = p.ktw = 0.0
        p.unp = i.geom.penetrationDepth
        p.normalAdhesion = p.shearAdhesion = 1e300
        p.cohesionBroken = False
        anchors.append(a)
    cohesion.setCohesionNow = False
    return anchors
