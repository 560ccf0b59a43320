"""When a bond breaks, and what it becomes: the breaking rules other than YADE's own.

Eq. 17 (`eq17_damage`) is the study's combined criterion as the paper writes it. The `esys_*` functions
are the rule ESyS-Particle 2.3.5 actually applies to a BrittleBeamPrms bond (the code the study ran),
read from its source (github danielfrascarelli/esys-particle, AC_INIT 2.3.5 in configure.ac):

Python/esys/lsm/InteractionParamsPy.cpp:600-610 and 652-666: BrittleBeamPrms(name, youngsModulus,
  poissonsRatio, cohesion, tanAngle, tag[, meanR_scaling, truncated, beta1, beta2]) is a CRotBondedIGP;
  the short forms pass meanR_scaling=true, truncated=beta1=beta2=1.0 (line 609:
  `CRotBondedIGP(name,youngsModulus,poissonsRatio,cohesion,tanAngle,aTag,true,1.0,1.0,1.0)`).
Model/ARotBondedInteraction.cpp:104-109: `kr = M_PI*youngsModulus; ks = M_PI*shearModulus;
  kb = M_PI*youngsModulus; kt = M_PI*shearModulus` with shearModulus = E/(2(1+nu)).
Model/RotBondedInteraction.cpp:90-93: `max_nForce = M_PI*cohesion/tanAngle; max_shForce = M_PI*cohesion;
  max_bMoment = M_PI*cohesion/tanAngle; max_tMoment = M_PI*cohesion;`
Model/RotBondedInteraction.cpp:135-156 (per bond): `effR=0.5*m_dist` (meanR_scaling; else
  `fmin(p1->getRad(), p2->getRad())`), `effL = m_dist; effA = effR*effR; momentJ = 0.5*effR^4;
  momentI = 0.5*momentJ;` then `m_kr = param.kr*effA/effL` ... `m_kt = param.kt*momentJ/effL` and
  `m_max_nForce = param.max_nForce*effA; m_max_shForce = param.max_shForce*effA;
  m_max_bMoment = param.max_bMoment*momentI/effR; m_max_tMoment = param.max_tMoment*momentJ/effR;`
  m_dist there is the centre distance when the bond is made (ARotBondedInteraction.cpp:148-149:
  `m_D = p2->getPos()-p1->getPos(); m_dist=sqrt(m_D*m_D);`), not R1+R2.
  So with d0 that distance, Rb = d0/2, A = pi Rb^2, I = pi Rb^4/4, J = pi Rb^4/2:
  Fn0 = C A/tan(phi), Fs0 = C A, Mb0 = (C/tan(phi)) I/Rb, Mt0 = C J/Rb.
Model/RotBondedInteraction.cpp:208-211 (CRotBondedInteraction::broken(), checked every step,
  pis/pi_storage_eb.hpp:31, from Parallel/LatticeMaster.cpp:2656 updateInteractions()):
  `shearStress = m_shForce/m_max_shForce + m_beta2*m_tMoment/m_max_tMoment;
   normalStress = m_nForce/m_max_nForce + m_beta1*m_bMoment/m_max_bMoment;
   if ((normalStress > m_truncated) || (shearStress > (1.0 - normalStress))) { // broken`
Model/ARotBondedInteraction.cpp:431-438: `m_shForce = (Fst + Fsr).norm(); m_tMoment = Mtr.norm();
  m_bMoment = Mbr.norm();` and `m_nForce = ((m_dist < r0) ? -1.0 : 1.0) * Fr.norm();` with
  r0 = R1+R2: Fn is signed, tension positive; |Fs|, |Mt|, |Mb| are vector norms (header line 107:
  `m_nForce;  //  >0, pulling; <0 , compressing`).
tanAngle = 0 has no special case: M_PI*cohesion/0 is +inf in IEEE arithmetic, so Fn/Fn0 = Mb/Mb0 = 0
  and only shear (|Fs|/Fs0 + beta2 |Mt|/Mt0 > 1) can break the bond: no tensile, no bending failure.
truncated >= 1 changes nothing: normal > 1 already gives shear >= 0 > 1 - normal.
"""
import math


def eq17_damage(fn_tension, fs, mt, mb, thresholds, tan_angle, fn_compression):
    """Left side of the study's combined criterion Eq. 17; the bond breaks when it is >= 1.

    Tension enters through Fr/Fr0; compression raises the shear threshold by Eq. 18
    (Fs0 + Fn tan phi) rather than entering Fr/Fr0 with a negative sign, so it is counted once.
    """
    fs0 = thresholds["Fs0"] + max(fn_compression, 0.0) * tan_angle
    return (max(fn_tension, 0.0) / thresholds["Fr0"] + fs / fs0
            + mt / thresholds["Mt0"] + mb / thresholds["Mb0"])


def esys_thresholds(cohesion, tan_angle, d0):
    """ESyS's break thresholds of one BrittleBeamPrms bond (meanR_scaling, its default): Rb = d0/2 with
    d0 the centre distance when the bond was made; Fn0 and Mb0 are +inf for tan(phi) = 0 (see module)."""
    rb = 0.5 * d0
    area = math.pi * rb ** 2
    inertia = math.pi * rb ** 4 / 4.0
    polar = math.pi * rb ** 4 / 2.0
    over_tan = 1.0 / tan_angle if tan_angle > 0.0 else math.inf
    return {"Fn0": cohesion * area * over_tan, "Fs0": cohesion * area,
            "Mb0": cohesion * over_tan * inertia / rb, "Mt0": cohesion * polar / rb, "Rb": rb}


def esys_stresses(fn_tension, fs, mt, mb, thresholds, beta1=1.0, beta2=1.0):
    """ESyS's (normalStress, shearStress): Fn/Fn0 + beta1 |Mb|/Mb0 with Fn signed (tension > 0), and
    |Fs|/Fs0 + beta2 |Mt|/Mt0."""
    normal = fn_tension / thresholds["Fn0"] + beta1 * mb / thresholds["Mb0"]
    shear = fs / thresholds["Fs0"] + beta2 * mt / thresholds["Mt0"]
    return normal, shear


def esys_broken(normal, shear, truncated=1.0):
    """ESyS's test (RotBondedInteraction.cpp:211), strict inequalities as there."""
    return normal > truncated or shear > 1.0 - normal


def esys_adhesions(thresholds, truncated=1.0):
    """(normalAdhesion, shearAdhesion) that make YADE's own per-step C++ test the force-only part of ESyS's rule.

    Without moments ESyS breaks in tension at Fn > min(truncated, 1) Fn0 (YADE: -Fn > normalAdhesion) and in
    shear at |Fs| > Fs0 (1 - Fn/Fn0) = C A + (compressive force) tan(phi) (YADE: |Fs| > shearAdhesion +
    Fn tan(phi), the bond's tan(phi)). Fn0 = inf (tan(phi) = 0) becomes 1e300: never in tension.
    """
    fn0 = thresholds["Fn0"]
    normal = min(truncated, 1.0) * fn0 if math.isfinite(fn0) else 1e300
    return normal, thresholds["Fs0"]


ESYS_DEFAULTS = {"esys_beta1": 1.0, "esys_beta2": 1.0, "esys_truncated": 1.0}  # BrittleBeamPrms' own


def esys_params(p):
    """beta1, beta2, truncated of ESyS's rule from a run's params with criterion esys (ESyS's defaults where a scene
    has no such key, and with any other criterion, where nothing uses them)."""
    if p["criterion"] != "esys":
        return dict(ESYS_DEFAULTS)
    return {k: float(p.get(k, v)) for k, v in ESYS_DEFAULTS.items()}


def bond_distance(r1, r2, unp):
    """Centre distance d0 when a bond was made: bond_packing sets unp to that penetration r1 + r2 - d0,
    and YADE never changes unp of a fragile bond."""
    return r1 + r2 - unp


def break_bond(phys, friction):
    """Turn a bond into a frictional contact (what YADE does itself when its criterion trips)."""
    phys.cohesionBroken = True
    phys.normalAdhesion = 0.0
    phys.shearAdhesion = 0.0
    phys.tangensOfFrictionAngle = friction
