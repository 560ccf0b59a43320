"""Intact bonds, their elastic energies, and the energy released by broken ones.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)

from dem.beam_law import beam_properties, beam_strengths
from dem.breakage import bond_distance, break_bond, eq17_damage, esys_broken, esys_stresses, esys_thresholds
from dem.engines import add_python_engine
from dem.esys_model import bending_energies

# criteria whose rule BondBook applies from Python, and the run parameter giving the steps between checks
PYTHON_CHECKED = {"eq17": "eq17_every", "esys": "esys_every"}


class BondBook:
    """Counts intact bonds, sums their elastic energies and the energy released by broken ones.

    YADE has one friction coefficient per contact and uses it both in the bond's shear strength
    (tan phi of Eq. 18) and, after a shear break, as the contact's friction; this resets broken
    contacts to the study's dynamic friction each time it is called. With criterion 'eq17' it also
    applies the study's combined criterion (Eq. 17) and breaks the bonds that reach it; with 'esys',
    ESyS-Particle's full BrittleBeam rule (dem.breakage), whose force-only part YADE's C++ already
    applies every step (bond_packing's adhesions), so that only the moment terms wait for this check.

    Energy released by broken bonds (YADE does not track it): the elastic energy a bond held when it
    broke minus what the same pair still holds as a frictional contact. Bonds broken here (eq17, esys)
    are counted exactly, at the break. Bonds YADE breaks between two calls (criteria 'yade', 'esys') are found
    at the next call and estimated from their state at the last call where they were intact (see
    _released_at_break), minus the pair's contact energy now and minus the share YADE books itself
    as shearDissip. Between calls this is close to a lower bound (bonds gain energy up to their
    break). Measured on the fastest sweep case (v/c 2e-3, 2,200 of 4,932 bonds broken): final
    imbalance +3.0 % with update() every 42 steps (the records), +0.69 % every 2 steps; with the
    energy at the last call alone -2.0 % every 2 steps (YADE's share counted twice), and with every
    break at its threshold -14 % every 42 steps. Call `update()` often where it matters.
    """

    NEAR_THRESHOLD = 0.9  # see _released_at_break

    def __init__(self, E, nu, cohesion, tan_angle, friction, criterion, esys_beta1=1.0, esys_beta2=1.0,
                 esys_truncated=1.0, engine_model="yade"):
        self.E, self.nu, self.cohesion = E, nu, cohesion
        self.engine_model = engine_model
        # engine_model esys: ESyS's MomentRule breaks the bonds (in C++, its moment terms refreshed from Python)
        self.python_checked = criterion in PYTHON_CHECKED and engine_model != "esys"
        self.tan_angle, self.friction, self.criterion = tan_angle, friction, criterion
        self.esys_beta1, self.esys_beta2, self.esys_truncated = esys_beta1, esys_beta2, esys_truncated
        self.initial = None
        self.thresholds = {}
        # (id1, id2) -> (energy, En, Es, Eb, Et, Fn, kn, ks, Fr0, Fs0, tan phi) of each bond intact at the last call
        self.last_energy = {}
        self.released = 0.0    # energy released by broken bonds so far (J)

    def _thresholds(self, i):
        key = (i.id1, i.id2)
        t = self.thresholds.get(key)
        if t is None:
            r1, r2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
            if self.criterion == "esys":  # ESyS's beam: from the centre distance at bonding
                t = esys_thresholds(self.cohesion, self.tan_angle, bond_distance(r1, r2, i.phys.unp))
            else:
                t = beam_strengths(self.cohesion, beam_properties(self.E, self.nu, r1, r2))
            self.thresholds[key] = t
        return t

    def _breaks(self, i, fn, fs, mt, mb):
        """The Python-checked rule (eq17 or esys) on one intact bond; fn > 0 in compression."""
        t = self._thresholds(i)
        if self.criterion == "eq17":
            return eq17_damage(-fn, fs, mt, mb, t, self.tan_angle, fn) >= 1.0
        normal, shear = esys_stresses(-fn, fs, mt, mb, t, self.esys_beta1, self.esys_beta2)
        return esys_broken(normal, shear, self.esys_truncated)

    def _retained_after_break(self, p, fn):
        """Elastic energy a bond keeps as a frictional contact once broken: the normal part in
        compression (fn > 0) and the shear part up to the friction limit fn x friction."""
        if fn <= 0.0:
            return 0.0
        fs = min(p.shearForce.norm(), fn * self.friction)
        return 0.5 * (fn * fn / p.kn + fs * fs / p.ks)

    def _released_at_break(self, bond, contact_now):
        """Energy released by a bond YADE broke since the last call (see the class).

        A bond already within NEAR_THRESHOLD of one of YADE's criteria at the last call is taken to
        have broken at that threshold (tension: -Fn = Fr0; shear: |Fs| = Fs0 + Fn tan phi), its other
        modes as at that call; any other with its energy at that call (a lower bound). YADE itself
        books part of a shear break as shearDissip: it caps the shear force at Fc = max(0, Fn tan phi)
        and adds (Fs - Fc) Fc / ks; that share is taken off, so that E_friction and E_released do not
        count it twice.
        """
        total, en, es, eb, et, fn, kn, ks, fr0, fs0, tan_phi = bond
        fs = math.sqrt(2.0 * es * ks)
        energy = total
        if self.criterion in ("yade", "esys"):  # YADE's C++ breaks bonds (eq17: never)
            max_fs = max(fs0 + fn * tan_phi, 1e-300)
            shear, tension = fs / max_fs, max(-fn, 0.0) / fr0
            if max(shear, tension) >= self.NEAR_THRESHOLD:
                if shear >= tension:
                    fs = max(fs, max_fs)
                    energy = max(total, en + 0.5 * fs * fs / ks + eb + et)
                else:
                    energy = max(total, 0.5 * fr0 * fr0 / kn + es + eb + et)
        share = 0.0
        if contact_now > 0.0 and fn > 0.0 and ks > 0.0:  # still pressed together: broken in shear
            capped = min(fs, fn * tan_phi)
            share = (fs - capped) * capped / ks
        return max(0.0, energy - contact_now - share)

    def update(self):
        """Check every bond once; return intact-bond count and elastic energies (J).

        Bond energies are 0.5 F^2/k per mode over intact bonds, as the run's engine model reports them (ESyS's
        bending energy is half the stored one: dem.esys_model.bending_energies; `E_bending_unreported` is the
        other half, a term of the energy balance, 0 with engine_model yade); `E_contacts` is the elastic
        energy (normal + shear) of frictional particle contacts; `E_released` the energy released by
        broken bonds so far (see the class). YADE's own normElastEnergy() etc.
        are not used: in 2023.02a they static-cast every contact to CohFrictPhys, so wall contacts
        (FrictPhys) yield garbage bending and twisting energies.
        """
        intact = 0
        e_normal = e_shear = e_bending = e_bending_stored = e_twisting = e_contacts = 0.0
        checked = self.python_checked
        model = self.engine_model
        last, now, former = self.last_energy, {}, {}
        for i in O.interactions:
            p = i.phys
            if type(p) is not CohFrictPhys:
                continue
            if p.cohesionBroken:
                if p.tangensOfFrictionAngle != self.friction:
                    p.tangensOfFrictionAngle = self.friction
                e = 0.5 * (p.normalForce.squaredNorm() / p.kn + p.shearForce.squaredNorm() / p.ks)
                e_contacts += e
                key = (i.id1, i.id2)
                if key in last:  # a bond broken since the last call, now a contact
                    former[key] = (e, p.normalForce.dot(i.geom.normal))
                continue
            # each vector read once from YADE (every read is a boost::python call)
            force_n, force_s, moment_b, moment_t = p.normalForce, p.shearForce, p.moment_bending, p.moment_twist
            en = 0.5 * force_n.squaredNorm() / p.kn
            es = 0.5 * force_s.squaredNorm() / p.ks
            eb, eb_stored = bending_energies(moment_b.squaredNorm(), p.kr, model)
            et = 0.5 * moment_t.squaredNorm() / p.ktw
            fn = force_n.dot(i.geom.normal)  # > 0 in compression
            if checked:
                if self._breaks(i, fn, force_s.norm(), moment_t.norm(), moment_b.norm()):
                    kept = self._retained_after_break(p, fn)
                    self.released += max(0.0, en + es + eb_stored + et - kept)  # exact: at the break
                    e_contacts += kept
                    last.pop((i.id1, i.id2), None)
                    break_bond(p, self.friction)
                    continue
            intact += 1
            e_normal += en
            e_shear += es
            e_bending += eb
            e_bending_stored += eb_stored
            e_twisting += et
            now[(i.id1, i.id2)] = (en + es + eb_stored + et, en, es, eb_stored, et, fn, p.kn, p.ks,
                                   p.normalAdhesion, p.shearAdhesion, p.tangensOfFrictionAngle)
        for key, bond in last.items():  # broken by YADE (or erased) since the last call
            if key not in now:
                self.released += self._released_at_break(bond, former.get(key, (0.0, 0.0))[0])
        self.last_energy = now
        if self.initial is None:
            self.initial = intact
        return {"bonds_intact": intact, "E_normal": e_normal, "E_shear": e_shear, "E_bending": e_bending,
                "E_bending_unreported": e_bending_stored - e_bending, "E_twisting": e_twisting,
                "E_contacts": e_contacts, "E_released": self.released}

    def check_breakage(self):
        """Engine hook: apply the Python-checked rule (eq17, esys) between records (the energies it returns
        are not needed)."""
        self.update()

    def install_check(self, p):
        """Add check_breakage to YADE's engine loop every p['eq17_every'] / p['esys_every'] steps when the
        criterion is checked from Python; nothing for 'yade' (C++ only)."""
        if self.python_checked:
            add_python_engine("bond_book", self, "check_breakage", int(p[PYTHON_CHECKED[self.criterion]]))
