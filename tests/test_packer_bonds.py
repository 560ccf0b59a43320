"""Bonds come from the packer's own bond list, pair by pair, not from a detection range (real YADE)."""
import h5py
import numpy as np
import pytest

from conftest import run_yade_json

pytestmark = [pytest.mark.engine]

SCRIPT = "tests/yade/packer_bonds.py"


def write_packing(path, centres, radii, bonds):
    with h5py.File(path, "w") as f:
        f["centres"] = np.asarray(centres, dtype=float)
        f["radii"] = np.asarray(radii, dtype=float)
        f["bonds"] = np.asarray(bonds, dtype=np.int32)
        f.attrs["shape"] = "box"


def test_only_listed_pairs_are_bonded_and_gaps_start_stress_free(tmp_path):
    # Four spheres in a row: 0-1 and 1-2 touch, 2-3 has a gap of 1 % of the radius. The list bonds 0-1
    # and the gapped 2-3 but not the touching 1-2, which a detection factor of 1.05 would bond.
    r = 1e-3
    x = [0.0, 2 * r, 4 * r, 6.02 * r]
    path = tmp_path / "row.h5"
    write_packing(path, [(xi, 0, 0) for xi in x], [r] * 4, [(0, 1), (2, 3)])
    result = run_yade_json(SCRIPT, path, 1.05)
    assert result["bonds"] == result["listed"] == 2
    assert result["missing"] == result["extra"] == 0
    assert result["extra_after_steps"] == result["missing_after_steps"] == 0
    assert result["max_force_over_strength"] < 1e-6


def test_yade_bond_count_equals_gengeo_bond_list(tmp_path):
    # A real GenGeo packing (the study's packer): YADE holds exactly GenGeo's bonds, pair by pair, although a
    # detection factor of 1.05 would bond many more pairs of this dense pack.
    from test_gengeo_packing import BOX, pack

    path, _, radii, bonds, _ = pack(tmp_path, "box", BOX)
    result = run_yade_json(SCRIPT, path, 1.05)
    assert result["listed"] == len(bonds) > len(radii)
    assert result["bonds"] == len(bonds)
    assert result["missing"] == result["extra"] == result["extra_after_steps"] == result["missing_after_steps"] == 0
    assert result["max_force_over_strength"] < 1e-3
