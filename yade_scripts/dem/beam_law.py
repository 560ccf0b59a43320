"""The study's cylindrical beam between two bonded spheres (BrittleBeamPrms, Section 3.3.2, Eq. 17-19).
"""
import math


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
