"""The time step: the bounds checked before YADE starts and the bonded network's own bound.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)

# plain Python, shared with analysis/ (yade_scripts/ is on sys.path)
from bounds import eq21_bound, pwave_bound, tightest_bound  # noqa: E402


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


def network_time_step(wall_k_per_radius=0.0):
    """Critical time step of the bonded network as built (call after `bond_packing`).

    Central differences are stable for dt < 2/omega_max. omega_max^2 is bounded (Gershgorin) by
    max_i sum_j k_ij (1/m_i + 1/sqrt(m_i m_j)) for translations (k = kn, the stiffest mode) and by the
    same sum with k = max(kr, ktw) + ks r_i^2 and the moments of inertia for rotations. This bound
    sees the beam stiffnesses actually imposed, which Eq. 21 and the P-wave estimate do not: the beam
    kn = E pi Rb / 2 is about 1.6 x YADE's own contact stiffness, and a particle has many bonds.
    `wall_k_per_radius` c: a wall contact k = c r (ESyS's pi normalK; the Brazilian plates' is 20 x a bond's kn)
    is added to every particle's row, as if any particle could touch a wall (a bound, not an estimate).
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
    if wall_k_per_radius > 0.0:
        for k in mass:
            rows_t[k] = rows_t.get(k, 0.0) + wall_k_per_radius * O.bodies[k].shape.radius / mass[k]
    lam = max(list(rows_t.values()) + list(rows_r.values()), default=0.0)
    return 2.0 / math.sqrt(lam) if lam > 0 else float("inf")


def apply_network_bound(timestep, allow_above_bound=False, wall_k_per_radius=0.0):
    """Lower dt to `dt_fraction` x the network bound (walls included, see network_time_step) where that is the
    tightest; record it."""
    timestep["dt_bound_network"] = network_time_step(wall_k_per_radius)
    timestep["dt_wall_k_per_radius"] = wall_k_per_radius
    tightest, timestep["dt_limited_by"] = tightest_bound(timestep)
    timestep["dt"] = timestep["dt_fraction"] * tightest
    timestep["dt_rule"] = ("dt = dt_fraction * min(Eq. 21 bound, YADE P-wave estimate, Gershgorin bound of "
                           "the bonded network); the first two are checked before YADE starts")
    O.dt = timestep["dt"]
    return timestep


def describe_time_step(t):
    return (f"dt={t['dt']:.3e}s = {t['dt_fraction']} x {t.get('dt_limited_by', 'min')} bound "
            f"(Eq.21 {t['dt_bound_eq21']:.3e}, P-wave {t['dt_bound_pwave']:.3e}, "
            f"network {t.get('dt_bound_network', float('nan')):.3e})")
