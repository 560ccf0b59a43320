"""What every scene shares: the beam bond law, time step, records, stop criteria and provenance.

Imported by the scene scripts (`uniaxial_compression.py`, ...), which run inside YADE 2023.02a on
Debian's system Python: only the standard library, numpy and h5py (Debian packages) are used here.

Units are SI throughout. The bond law is the study's BrittleBeamPrms (Section 3.3.2, Eq. 17-19)
imposed on YADE's cohesive-frictional law (CohFrictPhys + Law2_ScGeom6D_CohFrictPhys_CohesionMoment).
"""
import json
import math
import os
import signal
import socket
import sys
import time

import h5py
import numpy as np
from yade import *  # noqa: F401,F403  (O, Sphere, CohFrictMat, engines... live in yade's namespace)
from yade import utils
from yade.minieigenHP import Vector3
import yade.config

# plain Python, shared with analysis/ (dem.py is imported from yade_scripts/, which is on sys.path)
from bounds import eq21_bound, nrot_bond_stiffness, pwave_bound  # noqa: E402,F401
from energy_imbalance import relative_imbalance  # noqa: E402

# ---------------------------------------------------------------------------------------------
# Command line: every scene script is `yade -n -jN -x <scene>.py --params P.json --out R.h5 ...`


def parse_args(argv=None, extra=()):
    """Parse the scene's command line. `extra` lists additional required file options."""
    import argparse

    parser = argparse.ArgumentParser()
    parser.add_argument("--params", required=True, help="JSON file or JSON string of run parameters")
    parser.add_argument("--out", required=True, help="HDF5 record to write (atomically)")
    # Wall-clock minutes between checkpoints (0: none). The workflow sets it from config key
    # yade.checkpoint_minutes through DEM_CHECKPOINT_MINUTES, outside the run's params: it changes
    # nothing in the result, so changing it must not make Snakemake rerun finished runs.
    parser.add_argument("--checkpoint-minutes", type=float,
                        default=float(os.environ.get("DEM_CHECKPOINT_MINUTES") or 0.0))
    for name in extra:
        parser.add_argument("--" + name, required=True)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    text = args.params
    params = json.loads(open(text).read() if os.path.exists(text) else text)
    return args, params


def log(msg):
    """One progress line on stdout (the rule redirects it into the run's log file)."""
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


# ---------------------------------------------------------------------------------------------
# Packings (written by packing/make_packing.py)


def load_packing(path):
    """Return (centres (N,3), radii (N,), attrs dict) of a packing file."""
    with h5py.File(path, "r") as f:
        centres = f["centres"][()]
        radii = f["radii"][()]
        attrs = {k: _attr(v) for k, v in f.attrs.items()}
    return centres, radii, attrs


def _attr(v):
    if isinstance(v, bytes):
        v = v.decode()
    if isinstance(v, str) and v[:1] in "[{":
        try:
            return json.loads(v)
        except ValueError:
            return v
    if isinstance(v, np.generic):
        return v.item()
    return v


# ---------------------------------------------------------------------------------------------
# The beam bond law (study Eq. 17-19)


def beam_properties(E, nu, r1, r2):
    """Stiffnesses of the study's cylindrical beam between spheres r1, r2 (Eq. 19).

    Rb = (r1 + r2)/2, L = r1 + r2, A = pi Rb^2, I = pi Rb^4/4, J = pi Rb^4/2, G = E/(2(1+nu)).
    Returns a dict with kn = EA/L, ks = GA/L, kr (bending) = EI/L, ktw (twisting) = GJ/L and A, I, J, Rb.
    """
    rb = 0.5 * (r1 + r2)
    length = r1 + r2
    area = math.pi * rb ** 2
    inertia = math.pi * rb ** 4 / 4.0
    polar = math.pi * rb ** 4 / 2.0
    shear_modulus = E / (2.0 * (1.0 + nu))
    return {
        "kn": E * area / length,
        "ks": shear_modulus * area / length,
        "kr": E * inertia / length,
        "ktw": shear_modulus * polar / length,
        "A": area,
        "I": inertia,
        "J": polar,
        "Rb": rb,
    }


def beam_strengths(cohesion, beam):
    """Break thresholds of one beam from the Mohr-Coulomb cohesion C (Pa).

    Pure tension Fr0 = C A; pure shear at zero normal stress Fs0 = C A (Eq. 18: tau = C + sigma_N tan phi,
    so the compressive normal force adds Fn tan phi on top); pure twisting Mt0 = C J / Rb (shear stress
    C at the beam's rim); pure bending Mb0 = C I / Rb (normal stress C at the rim).
    """
    return {
        "Fr0": cohesion * beam["A"],
        "Fs0": cohesion * beam["A"],
        "Mt0": cohesion * beam["J"] / beam["Rb"],
        "Mb0": cohesion * beam["I"] / beam["Rb"],
    }


def eq17_damage(fn_tension, fs, mt, mb, thresholds, tan_angle, fn_compression):
    """Left side of the study's combined criterion Eq. 17; the bond breaks when it is >= 1.

    Tension enters through Fr/Fr0; compression raises the shear threshold by Eq. 18
    (Fs0 + Fn tan phi) rather than entering Fr/Fr0 with a negative sign, so it is counted once.
    """
    fs0 = thresholds["Fs0"] + max(fn_compression, 0.0) * tan_angle
    return (max(fn_tension, 0.0) / thresholds["Fr0"] + fs / fs0
            + mt / thresholds["Mt0"] + mb / thresholds["Mb0"])


def cohesive_material(young, nu, density, friction, label="bonded"):
    """CohFrictMat for bonded particles.

    YADE's `poisson` is the ks/kn ratio, not a Poisson's ratio; with the beam of Eq. 19
    ks/kn = G/E = 1/(2(1+nu)). That ratio governs only contacts formed after breakage (their
    kn = 2 E R1 R2/(R1+R2), YADE's formula); bonds get the beam values imposed in `bond_packing`.
    Cohesion on the material is a placeholder large enough that nothing breaks during bonding.
    """
    return CohFrictMat(
        young=young,
        poisson=1.0 / (2.0 * (1.0 + nu)),
        density=density,
        frictionAngle=math.atan(friction),
        normalCohesion=1e300,
        shearCohesion=1e300,
        isCohesive=True,
        fragile=True,
        momentRotationLaw=True,
        etaRoll=-1,
        etaTwist=-1,
        label=label,
    )


def wall_material(young, label="walls"):
    """Frictionless elastic walls (the study's NRotElasticWallPrms: normal repulsion only)."""
    return FrictMat(young=young, poisson=1.0, frictionAngle=0.0, density=1000.0, label=label)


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


def bond_packing(E, nu, cohesion, tan_angle, criterion):
    """Bond every pair within the detection range and impose the beam law exactly on each bond.

    Must be called once the engines from `cohesive_engines` are in O.engines. Runs one step at a
    vanishing time step so that YADE creates the cohesive interactions without moving anything,
    then per bond: beam stiffnesses (Eq. 19), strengths (Eq. 18 in forces), and the equilibrium
    penetration `unp` set to the present overlap so bonds across small gaps start stress-free.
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
        else:
            # Eq. 17 is checked from Python (Eq17Breaker); C++ must not break the bond first.
            p.normalAdhesion, p.shearAdhesion = 1e300, 1e300
        p.shearForce = Vector3(0, 0, 0)
        p.moment_bending = Vector3(0, 0, 0)
        p.moment_twist = Vector3(0, 0, 0)
        count += 1
    return count


def break_bond(phys, friction):
    """Turn a bond into a frictional contact (what YADE does itself when its criterion trips)."""
    phys.cohesionBroken = True
    phys.normalAdhesion = 0.0
    phys.shearAdhesion = 0.0
    phys.tangensOfFrictionAngle = friction


class BondBook:
    """Counts intact bonds, sums their elastic energies and the energy released by broken ones.

    YADE has one friction coefficient per contact and uses it both in the bond's shear strength
    (tan phi of Eq. 18) and, after a shear break, as the contact's friction; this resets broken
    contacts to the study's dynamic friction each time it is called. With criterion 'eq17' it also
    applies the study's combined criterion (Eq. 17) and breaks the bonds that reach it.

    Energy released by broken bonds (YADE does not track it): the elastic energy a bond held when it
    broke minus what the same pair still holds as a frictional contact. Bonds broken here (eq17) are
    counted exactly, at the break. Bonds YADE breaks between two calls (criterion 'yade') are found
    at the next call and estimated from their state at the last call where they were intact (see
    _released_at_break), minus the pair's contact energy now and minus the share YADE books itself
    as shearDissip. Between calls this is close to a lower bound (bonds gain energy up to their
    break). Measured on the fastest sweep case (v/c 2e-3, 2,200 of 4,932 bonds broken): final
    imbalance +3.0 % with update() every 42 steps (the records), +0.69 % every 2 steps; with the
    energy at the last call alone -2.0 % every 2 steps (YADE's share counted twice), and with every
    break at its threshold -14 % every 42 steps. Call `update()` often where it matters.
    """

    NEAR_THRESHOLD = 0.9  # see _released_at_break

    def __init__(self, E, nu, cohesion, tan_angle, friction, criterion):
        self.E, self.nu, self.cohesion = E, nu, cohesion
        self.tan_angle, self.friction, self.criterion = tan_angle, friction, criterion
        self.initial = None
        self.thresholds = {}
        # (id1, id2) -> (energy, En, Es, Eb, Et, Fn, kn, ks, Fr0, Fs0, tan phi) of each bond intact at the last call
        self.last_energy = {}
        self.released = 0.0    # energy released by broken bonds so far (J)

    def _thresholds(self, i):
        key = (i.id1, i.id2)
        t = self.thresholds.get(key)
        if t is None:
            beam = beam_properties(self.E, self.nu, O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius)
            t = self.thresholds[key] = beam_strengths(self.cohesion, beam)
        return t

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
        if self.criterion == "yade" and fr0 < 1e299:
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

        Bond energies are 0.5 F^2/k per mode over intact bonds; `E_contacts` is the elastic
        energy (normal + shear) of frictional particle contacts; `E_released` the energy released by
        broken bonds so far (see the class). YADE's own normElastEnergy() etc.
        are not used: in 2023.02a they static-cast every contact to CohFrictPhys, so wall contacts
        (FrictPhys) yield garbage bending and twisting energies.
        """
        intact = 0
        e_normal = e_shear = e_bending = e_twisting = e_contacts = 0.0
        eq17 = self.criterion == "eq17"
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
            en = 0.5 * p.normalForce.squaredNorm() / p.kn
            es = 0.5 * p.shearForce.squaredNorm() / p.ks
            eb = 0.5 * p.moment_bending.squaredNorm() / p.kr
            et = 0.5 * p.moment_twist.squaredNorm() / p.ktw
            if eq17:
                fn = p.normalForce.dot(i.geom.normal)  # > 0 in compression
                damage = eq17_damage(-fn, p.shearForce.norm(), p.moment_twist.norm(), p.moment_bending.norm(),
                                     self._thresholds(i), self.tan_angle, fn)
                if damage >= 1.0:
                    kept = self._retained_after_break(p, fn)
                    self.released += max(0.0, en + es + eb + et - kept)  # exact: at the break
                    e_contacts += kept
                    last.pop((i.id1, i.id2), None)
                    break_bond(p, self.friction)
                    continue
            intact += 1
            e_normal += en
            e_shear += es
            e_bending += eb
            e_twisting += et
            now[(i.id1, i.id2)] = (en + es + eb + et, en, es, eb, et, p.normalForce.dot(i.geom.normal), p.kn, p.ks,
                                   p.normalAdhesion, p.shearAdhesion, p.tangensOfFrictionAngle)
        for key, bond in last.items():  # broken by YADE (or erased) since the last call
            if key not in now:
                self.released += self._released_at_break(bond, former.get(key, (0.0, 0.0))[0])
        self.last_energy = now
        if self.initial is None:
            self.initial = intact
        return {"bonds_intact": intact, "E_normal": e_normal, "E_shear": e_shear, "E_bending": e_bending,
                "E_twisting": e_twisting, "E_contacts": e_contacts, "E_released": self.released}

    def check_eq17(self):
        """Engine hook: apply Eq. 17 between records (the energies it returns are not needed)."""
        self.update()


# ---------------------------------------------------------------------------------------------
# Time step


def choose_time_step(density, E, rmin, rmax, fraction, allow_above_bound=False):
    """dt = fraction x min(Eq. 21, P-wave estimate). Returns the dict recorded with the run."""
    bound_eq21 = eq21_bound(density, E, rmin, rmax)
    bound_pwave = pwave_bound(density, E, rmin)
    bound = min(bound_eq21, bound_pwave)
    if fraction > 1.0 and not allow_above_bound:
        raise SystemExit(f"dt_fraction = {fraction} puts dt above the stability bound {bound:.3e} s "
                         f"(Eq. 21: {bound_eq21:.3e} s, P-wave: {bound_pwave:.3e} s); "
                         "set dt_fraction in (0, 1] or allow_dt_above_bound: true for a stability study")
    return {
        "dt": fraction * bound,
        "dt_fraction": fraction,
        "dt_bound_eq21": bound_eq21,
        "dt_bound_pwave": bound_pwave,
        "dt_rule": "dt = dt_fraction * min(Eq. 21 bound, YADE P-wave estimate) for the stiffest material "
                   "and the smallest particle",
    }


def network_time_step():
    """Critical time step of the bonded network as built (call after `bond_packing`).

    Central differences are stable for dt < 2/omega_max. omega_max^2 is bounded (Gershgorin) by
    max_i sum_j k_ij (1/m_i + 1/sqrt(m_i m_j)) for translations (k = kn, the stiffest mode) and by the
    same sum with k = max(kr, ktw) + ks r_i^2 and the moments of inertia for rotations. This bound
    sees the beam stiffnesses actually imposed, which Eq. 21 and the P-wave estimate do not: the beam
    kn = E pi Rb / 2 is about 1.6 x YADE's own contact stiffness, and a particle has many bonds.
    """
    rows_t, rows_r = {}, {}
    mass = {}
    inertia = {}
    for b in O.bodies:
        if b.dynamic:
            mass[b.id] = b.state.mass
            inertia[b.id] = b.state.inertia[0]
    for i in O.interactions:
        p = i.phys
        if type(p) is not CohFrictPhys or p.cohesionBroken:
            continue
        a, b = i.id1, i.id2
        if a not in mass or b not in mass:
            continue
        ra, rb = O.bodies[a].shape.radius, O.bodies[b].shape.radius
        for me, other, r in ((a, b, ra), (b, a, rb)):
            rows_t[me] = rows_t.get(me, 0.0) + p.kn * (1.0 / mass[me] + 1.0 / math.sqrt(mass[me] * mass[other]))
            k_rot = max(p.kr, p.ktw) + p.ks * r * r
            rows_r[me] = rows_r.get(me, 0.0) + k_rot * (1.0 / inertia[me]
                                                         + 1.0 / math.sqrt(inertia[me] * inertia[other]))
    lam = max(list(rows_t.values()) + list(rows_r.values()), default=0.0)
    return 2.0 / math.sqrt(lam) if lam > 0 else float("inf")


def apply_network_bound(timestep, allow_above_bound=False):
    """Lower dt to `dt_fraction` x the network bound where that is the tightest; record it."""
    bound = network_time_step()
    timestep["dt_bound_network"] = bound
    tightest = min(timestep["dt_bound_eq21"], timestep["dt_bound_pwave"], bound)
    timestep["dt"] = timestep["dt_fraction"] * tightest
    timestep["dt_limited_by"] = ("network" if tightest == bound else
                                 "eq21" if tightest == timestep["dt_bound_eq21"] else "pwave")
    timestep["dt_rule"] = ("dt = dt_fraction * min(Eq. 21 bound, YADE P-wave estimate, Gershgorin bound of "
                           "the bonded network); the first two are checked before YADE starts")
    O.dt = timestep["dt"]
    return timestep


def describe_time_step(t):
    return (f"dt={t['dt']:.3e}s = {t['dt_fraction']} x {t.get('dt_limited_by', 'min')} bound "
            f"(Eq.21 {t['dt_bound_eq21']:.3e}, P-wave {t['dt_bound_pwave']:.3e}, "
            f"network {t.get('dt_bound_network', float('nan')):.3e})")


# ---------------------------------------------------------------------------------------------
# Records


class Record:
    """Time series of a run, kept in memory and written once, atomically, as HDF5."""

    def __init__(self, columns):
        self.columns = list(columns)
        self.rows = []

    def add(self, **values):
        self.rows.append([float(values[c]) for c in self.columns])

    def last(self, column):
        return self.rows[-1][self.columns.index(column)] if self.rows else float("nan")

    def column(self, column):
        j = self.columns.index(column)
        return np.array([r[j] for r in self.rows])

    def write(self, path, attrs, extra_datasets=None):
        """Write to `path + '.tmp'` then rename: a killed run never leaves a finished-looking file."""
        tmp = path + ".tmp"
        data = np.array(self.rows, dtype=float).reshape(-1, len(self.columns))
        with h5py.File(tmp, "w") as f:
            series = f.create_group("series")
            for j, c in enumerate(self.columns):
                series.create_dataset(c, data=data[:, j])
            for name, value in (extra_datasets or {}).items():
                f.create_dataset(name, data=np.asarray(value))
            for k, v in attrs.items():
                f.attrs[k] = v if isinstance(v, (int, float, str, np.number)) else json.dumps(v)
        os.replace(tmp, path)


def provenance(params, timestep, extra=None):
    """Attributes stored with every record."""
    attrs = {
        "params": params,
        "seed": params.get("seed", -1),
        "yade_version": yade.config.version,
        "threads": O.numThreads,
        "host": socket.gethostname(),
        "python": sys.version.split()[0],
        "script": os.path.basename(sys.argv[0]),
        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    attrs.update(timestep)
    attrs.update(extra or {})
    return attrs


def kinetic_energies():
    """Translational and rotational kinetic energy of the particles (J), from YADE's energy tracker."""
    return {"Ek_linear": O.energy["kinTrans"], "Ek_rotational": O.energy["kinRot"]}


# ---------------------------------------------------------------------------------------------
# Energy balance: external work = kinetic + elastic (bonds, contacts, walls) + dissipated + released.
# YADE tracks the kinetic energy, local damping (nonviscDamp) and frictional sliding (shearDissip);
# the work of moving walls, the elastic energy of wall contacts and the energy released by broken
# bonds are computed here (WallWork, wall_contact_energy, BondBook).

ENERGY_TERMS = ("Ek_linear", "Ek_rotational", "E_normal", "E_shear", "E_bending", "E_twisting", "E_contacts",
                "E_walls", "E_damping", "E_friction", "E_released", "E_gravity")
# E_gravity is YADE's gravWork: minus the work gravity has done (0 without gravity).


def gravity_energy():
    """YADE's gravWork (J): minus the work of gravity so far, so that it sums with the other terms."""
    try:
        return O.energy["gravWork"]
    except Exception:
        return 0.0


class WallWork:
    """Work done on the sample by kinematic walls: W -= f_wall . dx_wall, trapezoidal between calls.

    `O.forces.f(wall)` is the force of the particles on the wall, so the wall's work on them is
    -f . dx. Call `update()` often (every record; the watchdog's quick checks call it too): the
    trapezoid's error falls with the interval.
    """

    def __init__(self, walls):
        self.walls = list(walls)
        self.W = 0.0
        self.f = {w: Vector3(O.forces.f(w)) for w in self.walls}
        self.x = {w: Vector3(O.bodies[w].state.pos) for w in self.walls}
        self.step = O.iter

    def update(self):
        if O.iter != self.step:
            for w in self.walls:
                f, x = Vector3(O.forces.f(w)), Vector3(O.bodies[w].state.pos)
                self.W -= 0.5 * (f + self.f[w]).dot(x - self.x[w])
                self.f[w], self.x[w] = f, x
            self.step = O.iter
        return self.W


def wall_contact_energy(walls):
    """Elastic energy (J) of the particle-wall contacts (FrictPhys): 0.5 (Fn^2/kn + Fs^2/ks)."""
    energy = 0.0
    for w in walls:
        for i in O.interactions.withBody(w):
            if i.isReal:
                p = i.phys
                energy += 0.5 * p.normalForce.squaredNorm() / p.kn
                if p.ks > 0:
                    energy += 0.5 * p.shearForce.squaredNorm() / p.ks
    return energy


def energy_balance(record, terms=ENERGY_TERMS, work="W_external"):
    """Relative energy imbalance of a record: (W - sum of terms) / scale at each row.

    scale = the run's largest |W| or sum of terms. Returns the attributes stored with the record:
    the imbalance at the last row, the largest |imbalance| over the run and the scale (J).
    analysis/energy_balance.py computes the same from a record file.
    """
    if not record.rows:
        return relative_imbalance([], [])[0]
    return relative_imbalance(record.column(work), sum(record.column(t) for t in terms))[0]


# ---------------------------------------------------------------------------------------------
# Stop criteria and the run loop


class Watchdog:
    """Stops a run that has gone numerically unstable.

    Above the stability bound YADE does not produce NaN with breakable bonds: bonds act as fuses and
    fail before any load reaches them while particles fly off. Checked at every record (`check`):
    NaN in the record; kinetic energy above `energy_factor` x the external work done so far (plus a
    floor so the first records do not trip it); particle speed above `speed_factor` x loading speed.

    Records can be too sparse to stop a blow-up within 1 % of the planned steps (a compression record
    comes every ~140 steps; a blow-up above the bound breaks bonds within tens of steps). With `every`
    > 0 and `work` (a callable returning the external work so far, e.g. WallWork.update), `run_until`
    also calls `quick()` every `every` steps: NaN or kinetic energy above the same limit, from YADE's
    energy tracker (microseconds per call). A stable run can never trip it: its kinetic energy is at
    most the work done on it. `detected_step` is the step at which a check tripped (None: never).

    With breakable bonds of low cohesion a blow-up may stay small in kinetic energy: the bonds break
    as fuses and the energy goes into broken bonds and contacts. With `terms` (record columns, e.g.
    ENERGY_TERMS) the record check also compares everything stored, dissipated and released with the
    work: more than `energy_factor` x |W| + floor is energy from nothing.
    """

    def __init__(self, loading_speed, energy_factor=10.0, speed_factor=1000.0, energy_floor=0.0, work=None,
                 every=0, terms=None):
        self.loading_speed = loading_speed
        self.energy_factor = energy_factor
        self.speed_factor = speed_factor
        self.energy_floor = energy_floor
        self.work = work
        self.every = int(every) if work is not None else 0
        self.terms = tuple(terms or ())
        self.detected_step = None

    def _energy(self, kinetic, work):
        if not (math.isfinite(kinetic) and math.isfinite(work)):
            return "unstable: NaN in the kinetic energy or the external work"
        if kinetic > self.energy_factor * abs(work) + self.energy_floor:
            return (f"unstable: kinetic energy {kinetic:.3e} J above {self.energy_factor} x "
                    f"the external work {work:.3e} J")  # work: all energy supplied (walls, gravity)
        return None

    def _tripped(self, reason):
        if reason and self.detected_step is None:
            self.detected_step = O.iter
        return reason

    def quick(self):
        """Cheap check between records; returns a reason or None."""
        try:
            kinetic = O.energy["kinTrans"] + O.energy["kinRot"]
        except Exception:  # the tracker has no kinetic entry before the first step
            return None
        # energy supplied: the walls' work and, where gravity acts, its work (-gravWork)
        return self._tripped(self._energy(kinetic, abs(self.work()) + max(0.0, -gravity_energy())))

    def check(self, state):
        """`state` is a record row with Ek_linear, Ek_rotational and W_external; returns a reason or None."""
        if any(isinstance(v, float) and not math.isfinite(v) for v in state.values()):
            return self._tripped("unstable: NaN in the record")
        supplied = abs(state["W_external"]) + max(0.0, -state.get("E_gravity", 0.0))
        reason = self._energy(state["Ek_linear"] + state["Ek_rotational"], supplied)
        if reason:
            return self._tripped(reason)
        if self.terms:
            total = sum(max(0.0, state[t]) for t in self.terms if t in state and t != "E_gravity")
            if total > self.energy_factor * supplied + self.energy_floor:
                return self._tripped(f"unstable: energy from nothing: kinetic + elastic + dissipated + released "
                                     f"{total:.3e} J above {self.energy_factor} x the external work "
                                     f"{state['W_external']:.3e} J")
        vmax = max((b.state.vel.norm() for b in O.bodies if b.dynamic), default=0.0)
        if vmax > self.speed_factor * self.loading_speed:
            return self._tripped(f"unstable: particle speed {vmax:.3e} m/s above {self.speed_factor} x "
                                 f"the loading speed {self.loading_speed:.3e} m/s")
        return None

    def provenance(self, planned_steps, start_step=0):
        """Record attributes: planned steps, check interval, steps to detection (-1: not unstable)."""
        return {"steps_planned": int(planned_steps), "watchdog_every": self.every, "start_step": int(start_step),
                "steps_to_detection": -1 if self.detected_step is None else int(self.detected_step - start_step)}


class PeakDrop:
    """Failure: after the peak, the monitored value has fallen below `fraction` of the peak."""

    def __init__(self, fraction, min_peak=0.0):
        self.fraction = fraction
        self.min_peak = min_peak
        self.peak = 0.0

    def check(self, value):
        self.peak = max(self.peak, value)
        if self.peak > self.min_peak and value < self.fraction * self.peak:
            return f"failure: value fell to {value / self.peak:.2f} of its peak (< {self.fraction})"
        return None


_signals = {"defer": False, "pending": None}  # set by run_until when a Checkpoint is enabled


def install_signal_handlers():
    """SIGTERM/SIGINT (Slurm preemption, Ctrl-C) end YADE without writing a record.

    While `run_until` runs with an enabled Checkpoint, the first signal only asks for a last
    checkpoint at the end of the current chunk (then the run exits the same way); a second one exits at once.
    """
    def handler(signum, _frame):
        if _signals["defer"] and _signals["pending"] is None:
            _signals["pending"] = signum
            log(f"signal {signum}: saving a checkpoint at the end of this chunk, then stopping")
            return
        log(f"signal {signum}: stopping without writing a record")
        os._exit(128 + signum)
    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def advance(_dem_steps):
    """Run `_dem_steps` time steps: O.step() in a loop, not O.run(n, True), which waits about 40 ms per
    call (measured), more than the steps themselves in small scenes.

    Every O.step() of a scene goes through here, and the local names start with `_dem_`: while a
    PyRunner is active, YADE 2023.02a copies the local variables of the Python frame that calls
    O.step() into __main__, i.e. into the scene script's globals (a local `n` of the run loop once
    overwrote the stretching script's particle count; tests/test_run_loop.py shows it).
    """
    for _dem_step in range(_dem_steps):
        O.step()


def run_until(record_every, sample, stops, max_steps, progress_every=10, checkpoint=None, watch=None):
    """Advance in chunks of `record_every` steps, calling `sample()` after each chunk.

    `sample()` records one row and returns a dict for the stop checks; `stops` is a list of callables
    taking that dict and returning a reason string or None. Returns (stop_reason, steps).
    `checkpoint` (a Checkpoint, already restored): saved at the end of a chunk, after the stop checks,
    whenever its interval has passed or a signal asked for it (see install_signal_handlers).
    `watch` (a Watchdog with `every` > 0): its `quick()` runs every `every` steps inside a chunk; when it
    trips, the chunk ends there, one last row is recorded and its reason is returned.
    """
    n = 0
    reason = None
    every = watch.every if watch is not None else 0
    if checkpoint is not None and checkpoint.enabled:
        _signals["defer"] = True
    while reason is None:
        todo = min(record_every, max(1, max_steps - O.iter))  # never past max_steps
        while todo > 0 and reason is None:
            chunk = min(todo, every - O.iter % every) if every else todo
            advance(chunk)
            todo -= chunk
            if every and O.iter % every == 0:
                reason = watch.quick()
        state = sample()
        n += 1
        for stop in ([] if reason else stops):
            reason = stop(state)
            if reason:
                break
        if reason is None and O.iter >= max_steps:
            reason = f"step cap {max_steps}"
        if reason is None and checkpoint is not None:
            checkpoint.at_chunk_end()
        if n % progress_every == 0 or reason:
            log("step {} t={:.3e}s {}".format(
                O.iter, O.time, " ".join(f"{k}={v:.4g}" for k, v in state.items() if isinstance(v, float))))
    return reason, O.iter


class Checkpoint:
    """Saves a run every `every_minutes` of wall time; a restarted run continues from the last save.

    One file beside the record, `<out>.checkpoint`: a pickle of the YADE scene (O.save, binary), the
    scene script's Python-side state (`objects`) and a fingerprint of everything that defines the run
    (params, the input files' contents, the scene script and this module, YADE's version). It is
    written to `<out>.checkpoint.tmp` and renamed, so a kill while saving keeps the previous one
    whole. `restore()` ignores a checkpoint with another fingerprint (a changed run starts afresh).
    The record is still written only once, at the end (Record.write, atomic); `discard()` removes the
    checkpoint after that, so neither a failed nor a resumed job ever touches a finished output.

    objects: name -> object to carry over: a dict (restored in place) or an object with a __dict__
    (its attributes are restored); their contents must pickle (numbers, lists, dicts, minieigen vectors).
    every_minutes <= 0 switches it off: nothing is saved or restored. `started`: the run's start
    (time.time(), default now), so that wall_seconds() counts the set-up of every attempt too.
    """

    def __init__(self, out, every_minutes, params, inputs=(), objects=None, started=None):
        self.path = out + ".checkpoint"
        self.every = 60.0 * max(0.0, float(every_minutes or 0.0))
        self.objects = dict(objects or {})
        self.fingerprint = self._fingerprint(params, inputs)
        self.started = time.time() if started is None else started
        self.last_save = time.time()
        self.resumed_from_step = 0
        self.wall_seconds_before = 0.0  # wall time of the attempts before this one
        self.saves = 0

    @staticmethod
    def _fingerprint(params, inputs):
        import hashlib
        digest = hashlib.sha256(json.dumps(params, sort_keys=True).encode())
        for path in list(inputs) + [os.path.abspath(sys.argv[0]), os.path.abspath(__file__)]:
            with open(path, "rb") as f:
                digest.update(hashlib.sha256(f.read()).digest())
        digest.update(str(yade.config.version).encode())
        return digest.hexdigest()

    @property
    def enabled(self):
        return self.every > 0

    def restore(self):
        """Load this run's last checkpoint if there is one; return the step it resumes at (0: none)."""
        import pickle
        if not self.enabled or not os.path.exists(self.path):
            return 0
        try:
            with open(self.path, "rb") as f:
                saved = pickle.load(f)
        except Exception as e:  # a truncated file cannot come from save(); be safe anyway
            log(f"checkpoint {self.path} unreadable ({e}): starting from step 0")
            return 0
        if saved.get("fingerprint") != self.fingerprint:
            log(f"checkpoint {self.path} is from another run (params, inputs or code differ): starting from step 0")
            return 0
        scene = self.path + ".load.yade.gz"
        with open(scene, "wb") as f:
            f.write(saved["scene"])
        O.load(scene)
        os.remove(scene)
        for name, state in saved["objects"].items():
            obj = self.objects[name]
            if isinstance(obj, dict):
                obj.clear()
                obj.update(state)
            else:
                obj.__dict__.update(state)
        self.resumed_from_step = O.iter
        self.wall_seconds_before = saved["wall_seconds"]
        log(f"resumed from the checkpoint of step {O.iter} (t={O.time:.3e}s, {saved['wall_seconds']:.0f} s of "
            "wall time before)")
        return O.iter

    def save(self):
        import pickle
        scene = self.path + ".save.yade.gz"
        O.save(scene)
        with open(scene, "rb") as f:
            blob = {"fingerprint": self.fingerprint, "step": O.iter, "time": O.time, "scene": f.read(),
                    "wall_seconds": self.wall_seconds(),
                    "objects": {name: dict(obj) if isinstance(obj, dict) else dict(obj.__dict__)
                                for name, obj in self.objects.items()}}
        os.remove(scene)
        tmp = self.path + ".tmp"
        with open(tmp, "wb") as f:
            pickle.dump(blob, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)
        self.last_save = time.time()
        self.saves += 1
        log(f"checkpoint at step {O.iter}: {self.path}")

    def at_chunk_end(self):
        """Called by run_until between chunks: save if due; after a deferred signal, save and exit."""
        if not self.enabled:
            return
        signum = _signals["pending"]
        if signum is not None or time.time() - self.last_save >= self.every:
            self.save()
        if signum is not None:
            log(f"signal {signum}: stopped at step {O.iter} after the checkpoint, without writing a record")
            os._exit(128 + signum)

    def wall_seconds(self):
        """Wall time of this run over all its attempts so far."""
        return self.wall_seconds_before + time.time() - self.started

    def discard(self):
        """Remove the checkpoint (call after the record is written)."""
        for path in (self.path, self.path + ".tmp", self.path + ".save.yade.gz", self.path + ".load.yade.gz"):
            if os.path.exists(path):
                os.remove(path)

    def provenance(self):
        return {"checkpoint_minutes": self.every / 60.0, "checkpoints_saved": self.saves,
                "resumed_from_step": self.resumed_from_step, "wall_seconds_before_resume": self.wall_seconds_before}


def add_python_engine(name, obj, method, every):
    """Run `obj.method()` every `every` steps from YADE's engine loop (PyRunner sees __main__ only)."""
    import __main__
    setattr(__main__, name, obj)
    O.engines = O.engines + [PyRunner(iterPeriod=every, command=f"{name}.{method}()", label=name + "_runner")]


class VelocityRamp:
    """Wall velocities ramped linearly from 0 to full over `ramp_time`, then held (as the study did)."""

    def __init__(self, walls_and_velocities, ramp_time):
        self.walls = walls_and_velocities
        self.ramp_time = ramp_time

    def apply(self):
        factor = min(1.0, O.time / self.ramp_time) if self.ramp_time > 0 else 1.0
        for wall, velocity in self.walls:
            O.bodies[wall].state.vel = Vector3(*velocity) * factor
        if factor >= 1.0:  # full speed reached: the engine is no longer needed
            for e in O.engines:
                if getattr(e, "label", "") == "ramp_runner":
                    e.dead = True


# ---------------------------------------------------------------------------------------------
# Non-rotational bonds: the study's NRotBondPrms (Section 3.3.2), used by the stretching scene.
# ESyS-Particle's rules (Model/BondedInteraction.cpp, Model/FrictionInteraction.cpp) imposed on
# CohFrictPhys with the moment law switched off (CohFrictMat momentRotationLaw=False).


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


def nrot_bond_packing(normal_k, break_distance, rotations=False):
    """Bond every pair within the detection range as an NRotBondPrms spring; return the bonded pairs.

    Call once the engines are in O.engines (one step at a vanishing dt creates the bonds, as in
    `bond_packing`). Per bond: kn = normalK (R1+R2)/4, no shear spring (ks = 0), no moments (kr = ktw
    = 0; with `rotations` the beam values of Eq. 19 with E = normalK, for the benchmark only), stress-
    free at the initial distance d0 (unp = R1+R2-d0), and ESyS's break rule: broken when
    d - (R1+R2) > breakDistance (R1+R2), i.e. YADE's tension threshold
    normalAdhesion = kn (d - d0) at that d = kn (breakDistance (R1+R2) + R1+R2-d0).
    """
    create_bonds()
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
