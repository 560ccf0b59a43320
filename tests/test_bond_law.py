"""The beam bond of the study (Eq. 17-19) on two real YADE spheres: stiffness and strength per mode."""
import pytest

from conftest import run_yade_json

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
