"""Materials of bonded particles and of walls.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)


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
