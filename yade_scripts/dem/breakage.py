"""When a bond breaks, and what it becomes: the breaking rules other than YADE's own.
"""

def eq17_damage(fn_tension, fs, mt, mb, thresholds, tan_angle, fn_compression):
    """Left side of the study's combined criterion Eq. 17; the bond breaks when it is >= 1.

    Tension enters through Fr/Fr0; compression raises the shear threshold by Eq. 18
    (Fs0 + Fn tan phi) rather than entering Fr/Fr0 with a negative sign, so it is counted once.
    """
    fs0 = thresholds["Fs0"] + max(fn_compression, 0.0) * tan_angle
    return (max(fn_tension, 0.0) / thresholds["Fr0"] + fs / fs0
            + mt / thresholds["Mt0"] + mb / thresholds["Mb0"])


def break_bond(phys, friction):
    """Turn a bond into a frictional contact (what YADE does itself when its criterion trips)."""
    phys.cohesionBroken = True
    phys.normalAdhesion = 0.0
    phys.shearAdhesion = 0.0
    phys.tangensOfFrictionAngle = friction
