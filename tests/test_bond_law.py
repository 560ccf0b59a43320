"""The beam bond of the study (Eq. 17-19) on two real YADE spheres: stiffness and strength per mode."""
import math

import pytest

from conftest import run_yade_json

pytestmark = [pytest.mark.engine]

SCRIPT = "tests/yade/two_sphere_bond.py"


@pytest.mark.parametrize("mode", ["axial", "shear", "bending", "twisting"])
def test_stiffness_matches_eq19(mode):
    r = run_yade_json(SCRIPT, mode, "yade")
    assert r["bonds"] == 1
    assert r["measured_stiffness"] == pytest.approx(r["predicted_stiffness"], rel=0.01)


@pytest.mark.parametrize("mode,criterion", [("axial", "yade"), ("shear", "yade"), ("axial", "eq17"),
                                            ("shear", "eq17"), ("bending", "eq17"), ("twisting", "eq17")])
def test_bond_breaks_at_predicted_load(mode, criterion):
    r = run_yade_json(SCRIPT, mode, criterion, "break")
    assert r["broken"], r
    # the largest load carried is the strength, to within one load increment and 1 %
    assert r["carried"] <= r["predicted_strength"] + r["step_increment"]
    assert r["carried"] == pytest.approx(r["predicted_strength"], rel=0.01)


def test_yade_criterion_ignores_twisting_moment():
    """YADE 2023.02a breaks bonds by force only: a pure twist passes its Eq. 17 strength unbroken."""
    r = run_yade_json(SCRIPT, "twisting", "yade", "break")
    assert not r["broken"]
    assert r["carried"] > 2 * r["predicted_strength"]


# ESyS-Particle 2.3.5's BrittleBeam rule (criterion esys, dem.breakage): tan(phi) = 0.5 in the script, so
# Fn0 = C A / 0.5 = 2 C A; thresholds from the centre distance d0 at bonding.
@pytest.mark.parametrize("mode", ["axial", "shear", "bending", "twisting", "shear_tension", "bending_tension"])
def test_esys_bond_breaks_at_predicted_load(mode):
    """Pure modes at Fn0, Fs0, Mb0, Mt0; shear_tension at |Fs| = C A (1 - Fn/Fn0) with Fn = Fn0/2;
    bending_tension where Fn/Fn0 + |Mb|/Mb0 = 1 with half from each term (Fn = Fn0/2).

    1 %: the predicted load follows from the imposed rates through the beam stiffnesses, each within
    1 % of Eq. 19 (test_stiffness_matches_eq19); in bending_tension both stiffnesses set where the sum
    reaches 1 (measured here: -0.03 %). The check runs every step, so lateness is one load increment."""
    r = run_yade_json(SCRIPT, mode, "esys", "break")
    assert r["broken"], r
    assert r["carried"] <= r["predicted_strength"] + r["step_increment"]
    assert r["carried"] == pytest.approx(r["predicted_strength"], rel=0.01)
    if mode == "axial":
        assert r["predicted_strength"] == pytest.approx(r["C_A"] / 0.5, rel=1e-12)
    if mode == "bending_tension":  # ESyS's normal term at the last intact state, from the measured loads
        assert r["esys_normal"] == pytest.approx(1.0, abs=0.002)


def test_esys_shear_strength_grows_with_compression():
    """|Fs| > C A (1 - Fn/Fn0) with Fn = -Fn0 (compression): breaks at |Fs| = 2 C A.

    1.5 %: the shear displacement y lengthens the centre distance by y^2/(2 d0), which takes about 0.6 %
    off the imposed compression at the break (y = 1.3e-5 m, d0 = 2.6e-3 m); the rule itself is checked
    on the measured loads: shear = 1 - normal at the last intact state."""
    r = run_yade_json(SCRIPT, "shear_compression", "esys", "break")
    assert r["broken"], r
    assert r["carried"] == pytest.approx(r["predicted_strength"], rel=0.015)
    assert r["esys_shear"] == pytest.approx(1.0 - r["esys_normal"], abs=0.002)


def test_esys_thresholds_use_the_bonding_distance():
    """Sphere 2 starts 2 % beyond contact: ESyS's beam radius d0/2 gives a 4 % larger area than (R1+R2)/2."""
    r = run_yade_json(SCRIPT, "axial", "esys", "break", "gap=0.02")
    assert r["broken"], r
    assert r["C_A"] == pytest.approx(1e6 * math.pi * (0.5 * 1.02 * 2.6e-3) ** 2, rel=1e-9)
    assert r["carried"] == pytest.approx(r["predicted_strength"], rel=0.01)


def test_esys_tan_zero_never_breaks_in_tension():
    """tan(phi) = 0: ESyS's Fn0 = C A / 0 = inf; pulled to 5 C A the bond holds."""
    r = run_yade_json(SCRIPT, "axial", "esys", "break", "tan_angle=0", "break_steps=4000", "reach=5")
    assert not r["broken"], r
    assert r["carried"] > 4.9 * r["C_A"]
    assert r["esys_normal"] == 0.0
