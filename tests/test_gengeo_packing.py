"""GenGeo packings through the real script (Debian's python3-gengeo on /usr/bin/python3), tiny and fast.

The HDF5 contract (centres, radii in m; bonds as 0-based rows), every bond within the bond tolerance,
the attributes, seed determinism, the packings table and the config refusals of the GenGeo keys.
"""
import json
import os
import subprocess

import h5py
import numpy as np
import pytest

from plan.checks import ConfigError, validate_config
from analysis.packings_table import packings_table
from conftest import ROOT, default_config

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

SCRIPT = os.path.join(ROOT, "packing", "gengeo_packing.py")
GENGEO_PYTHON = default_config()["gengeo"]["python"]
# A 3 x 3 x 1 mm box of 0.15-0.3 mm spheres and a disc of radius 1.5 mm, 1 mm thick: about 100 particles each.
BOX = ["--shape", "box", "--dims", "0.003", "0.003", "0.001", "--radius-range", "1.5e-4", "3e-4"]
CYLINDER = ["--shape", "cylinder", "--dims", "0.0015", "0.001", "--radius-range", "1.5e-4", "3e-4"]
BOND_TOLERANCE, LENGTH_UNIT = 1e-5, 1e-3  # model units (mm), m per model unit


def pack(tmp_path, name, geometry, seed=1, insert_fails=300, env=None):
    out = tmp_path / f"{name}.h5"
    subprocess.run([GENGEO_PYTHON, SCRIPT, *geometry, "--seed", str(seed), "--insert-fails", str(insert_fails),
                    "--max-iter", "1000", "--tolerance", "1e-6", "--bond-tolerance", str(BOND_TOLERANCE),
                    "--length-unit", str(LENGTH_UNIT), "--out", str(out)],
                   check=True, capture_output=True, text=True, timeout=120, env=env)
    with h5py.File(out, "r") as f:
        return out, f["centres"][()], f["radii"][()], f["bonds"][()], dict(f.attrs)


@pytest.fixture(scope="module")
def packings(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("gengeo")
    return {name: pack(tmp, name, geometry) for name, geometry in (("box", BOX), ("cylinder", CYLINDER))}


@pytest.mark.engine
@pytest.mark.parametrize("name", ["box", "cylinder"])
def test_contract_and_bonds_within_tolerance(packings, name):
    path, centres, radii, bonds, attrs = packings[name]
    n = len(radii)
    assert centres.shape == (n, 3) and centres.dtype == np.float64 and radii.dtype == np.float64
    assert bonds.ndim == 2 and bonds.shape[1] == 2 and bonds.dtype == np.int32 and len(bonds) > n
    assert bonds.min() >= 0 and bonds.max() < n and np.all(bonds[:, 0] != bonds[:, 1])
    gap = np.linalg.norm(centres[bonds[:, 0]] - centres[bonds[:, 1]], axis=1) - radii[bonds].sum(axis=1)
    assert np.all(np.abs(gap) <= BOND_TOLERANCE * LENGTH_UNIT), (gap.min(), gap.max())
    assert radii.min() >= 1.5e-4 * (1 - 1e-6) and radii.max() <= 3e-4 * (1 + 1e-6)  # metres, not mm
    assert attrs["packer"] == "gengeo" and attrs["particles"] == n and attrs["bonds"] == len(bonds)
    assert attrs["bonds_per_particle"] == pytest.approx(len(bonds) / n)
    assert attrs["insert_fails"] == 300 and attrs["length_unit_m"] == LENGTH_UNIT
    assert attrs["bond_tolerance_m"] == pytest.approx(BOND_TOLERANCE * LENGTH_UNIT)
    assert attrs["gengeo_version"].startswith("1.4")
    assert attrs["radius_q10"] <= attrs["radius_q50"] <= attrs["radius_q90"]
    assert 0.3 < attrs["solid_fraction"] < 0.65 and n > 50
    assert json.loads(attrs["dims"]) == [float(d) for d in (BOX if name == "box" else CYLINDER)[3:-3]]
    assert os.path.exists(str(path)[:-3] + ".geo")  # GenGeo's own file beside the .h5


@pytest.mark.engine
def test_inside_the_container(packings):
    _, centres, radii, _, _ = packings["cylinder"]
    slack = 1e-9  # GenGeo's tolerance, 1e-6 mm
    assert np.all(np.hypot(centres[:, 0], centres[:, 1]) + radii <= 0.0015 + slack)
    assert np.all(centres[:, 2] - radii >= -slack) and np.all(centres[:, 2] + radii <= 0.001 + slack)


@pytest.mark.engine
def test_same_seed_same_packing_other_seed_another(tmp_path, packings):
    _, centres, radii, bonds, _ = packings["box"]
    _, again, again_radii, again_bonds, _ = pack(tmp_path, "again", BOX, seed=1)
    assert np.array_equal(centres, again) and np.array_equal(radii, again_radii) and np.array_equal(bonds, again_bonds)
    _, other, _, _, _ = pack(tmp_path, "other", BOX, seed=2)
    assert len(other) != len(centres) or not np.allclose(other, centres)


@pytest.mark.engine
def test_packing_does_not_depend_on_heap_garbage(tmp_path):
    """GenGeo 1.4 reads its seeding-method flag from uninitialised heap memory; the packer must pin it.

    glibc's MALLOC_PERTURB_ fills every malloc'd block with a nonzero byte (PYTHONMALLOC=malloc routes the
    generator object through malloc), which without the pin turns on GenGeo's old seeding: another packing.
    """
    disc = ["--shape", "cylinder", "--dims", "0.005", "0.005", "--radius-range", "2.5e-4", "5e-4"]
    plain = pack(tmp_path, "plain", disc, insert_fails=200)
    garbage = pack(tmp_path, "garbage", disc, insert_fails=200,
                   env=dict(os.environ, PYTHONMALLOC="malloc", MALLOC_PERTURB_="85"))
    assert plain[3].shape == garbage[3].shape and np.array_equal(plain[1], garbage[1])
    assert plain[4]["old_seeding"] == garbage[4]["old_seeding"] == False  # noqa: E712 (numpy bool)


@pytest.mark.engine
def test_slab_is_one_layer_in_the_mid_plane(tmp_path):
    _, centres, radii, bonds, attrs = pack(tmp_path, "slab", ["--shape", "slab", "--dims", "0.004", "0.002", "0.001",
                                                             "--radius-range", "1.5e-4", "3e-4"])
    assert np.all(centres[:, 2] == 0.0005) and len(bonds) > 0 and attrs["shape"] == "slab"
    gap = np.linalg.norm(centres[bonds[:, 0]] - centres[bonds[:, 1]], axis=1) - radii[bonds].sum(axis=1)
    assert np.all(np.abs(gap) <= BOND_TOLERANCE * LENGTH_UNIT)


@pytest.mark.engine
def test_packings_table_from_two_packings(packings, tmp_path):
    paths = [str(packings[name][0]) for name in ("box", "cylinder")]
    frame = packings_table(paths, [["stretching_plate", "stretching"], ["uniaxial_cylinder", "uniaxial_compression"]])
    assert list(frame["name"]) == ["stretching_plate", "uniaxial_cylinder"]
    assert list(frame["particles"]) == [len(packings[n][2]) for n in ("box", "cylinder")]
    assert list(frame["bonds"]) == [len(packings[n][3]) for n in ("box", "cylinder")]
    assert frame["study_particles"][0] == "3,576" and "study's size" in frame["notes"][1]
    assert np.all(frame["r_min_m"] <= frame["r_q50_m"]) and np.all(frame["r_q50_m"] <= frame["r_max_m"])
    subprocess.run([os.path.join(ROOT, ".venv", "bin", "python"), "-m", "analysis.packings_table", "--packings",
                    *paths, "--names", json.dumps([["a", "stretching"], ["b", ""]]), "--csv", str(tmp_path / "p.csv"),
                    "--md", str(tmp_path / "p.md"), "--provenance", '{"engine_model": "none", "tier": "smoke"}'],
                   cwd=ROOT, check=True, capture_output=True, timeout=60)
    assert "gengeo" in (tmp_path / "p.md").read_text()


# ------------------------------------------------------------------------------------------------
# Config refusals before any job (plan/checks.py): each names the key and the allowed range.


def error_of(config):
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    return str(info.value)


@pytest.mark.parametrize("key, value, allowed", [
    ("insert_fails", 0, "[1, inf)"), ("max_iter", 0, "[1, inf)"), ("tolerance", 0.0, "(0, inf)"),
    ("bond_tolerance", -1e-5, "(0, inf)"), ("length_unit", 0.0, "(0, inf)")])
def test_gengeo_settings_out_of_range(key, value, allowed):
    config = default_config()
    config["packings"]["stretching_plate"].setdefault("gengeo", {})[key] = value
    message = error_of(config)
    assert f"packings.stretching_plate.gengeo.{key}" in message and allowed in message
    config = default_config()
    config["gengeo"]["defaults"][key] = value
    assert f"gengeo.defaults.{key}" in error_of(config)


def test_unknown_packer():
    config = default_config()
    config["packings"]["stretching_plate"]["packer"] = "random"
    message = error_of(config)
    assert "packings.stretching_plate.packer" in message and "'gengeo', 'grown'" in message


def test_inverted_radius_range():
    config = default_config()
    config["packings"]["stretching_plate"]["radius_range"] = [3e-4, 1e-4]
    assert "packings.stretching_plate.radius_range" in error_of(config)


@pytest.mark.parametrize("name, radius_range, smallest", [
    ("stretching_plate", [6e-4, 7e-4], "lz = 0.001 m"),         # box 10 x 10 x 1 mm
    ("brazilian_g200", [2.6e-3, 3e-3], "height = 0.005 m"),      # disc radius 5 mm, thickness 5 mm
    ("calving_ice", [1.1, 1.2], "lz = 2 m"),                    # 3-D block 46 x 10 x 2 m
    ("calving_ice_planar", [5.5, 6.0], "ly = 10 m")])           # slab: its depth lz = 2 m does not bound it
def test_volume_without_room_for_one_particle(name, radius_range, smallest):
    config = default_config()
    config["packings"][name]["radius_range"] = radius_range
    message = error_of(config)
    assert f"packings.{name}.radius_range" in message and smallest in message and "2 rmin <=" in message


def test_cylinder_radius_bounds_rmin():
    config = default_config()
    config["packings"]["uniaxial_cylinder"]["dims"] = [0.002, 0.1]
    config["packings"]["uniaxial_cylinder"]["radius_range"] = [2.5e-3, 3e-3]
    message = error_of(config)
    assert "packings.uniaxial_cylinder.radius_range" in message and "2 x radius = 0.004 m" in message


@pytest.mark.workflow
def test_ladder_rescales_gengeo_packings():
    """rules/common.smk ladder_packing_spec: radii scaled, packer and GenGeo settings kept, in the packing's name."""
    from conftest import snakemake

    proc = snakemake("-n", "ladder", "--configfile", "config/smoke.yaml", "--config", "results_dir=/tmp/no_such_results")
    assert "packing_id=gengeo_cylinder_0.01x0.04_r0.00125-0.0025_s7_f1000_i1000_t1e-06_b1e-05_u0.001" in proc.stdout
    assert "packing_id=gengeo_cylinder_0.01x0.04_r0.0009-0.0018_s7_f1000" in proc.stdout
