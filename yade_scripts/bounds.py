"""Stability bounds and the NRot bond spring: plain Python, no YADE.

One definition for the YADE scripts (through the dem package), the config pre-flight (plan/checks.py)
and the audit of the study's own time steps (analysis/study_settings_audit.py).
"""
import math


def eq21_bound(density, E, rmin, rmax):
    """The study's stability bound, Eq. 21: dt <= sqrt((4/3 pi rho Rmin^3) / (E Rmax))."""
    return math.sqrt((4.0 / 3.0 * math.pi * density * rmin ** 3) / (E * rmax))


def pwave_bound(density, E, rmin):
    """YADE's PWaveTimeStep for one material: Rmin sqrt(rho / E)."""
    return rmin * math.sqrt(density / E)


def tightest_bound(timestep):
    """The smallest of a run's dt_bound_network, dt_bound_eq21 and dt_bound_pwave, and its name ('network',
    'eq21', 'pwave'; on a tie the first of these)."""
    name, value = min((("network", timestep["dt_bound_network"]), ("eq21", timestep["dt_bound_eq21"]),
                       ("pwave", timestep["dt_bound_pwave"])), key=lambda bound: bound[1])
    return value, name


def nrot_bond_stiffness(normal_k, r1, r2):
    """Spring constant of an NRotBondPrms bond with scaling=True, as ESyS-Particle computes it.

    ESyS: effR = (R1+R2)/2, effL = R1+R2, effA = effR^2 (no pi), k = normalK effA/effL, so
    k = normalK (R1+R2)/4: normalK is a modulus (force per length^2; Pa in SI).
    """
    return normal_k * (r1 + r2) / 4.0
