"""The calving scene in ESyS-Particle 2.3.5 (esys_scripts/calving.py): a tiny 3-D scene runs to a clean exit.

Real GenGeo packings made here (packing/gengeo_packing.py --shape box, in the test's folder): the smoke config's ice
block (config/smoke.yaml: the scene scaled by 1/5) shortened to a 4 m block, and a small water block placed on the tank
bottom as the settled water (its surface the top of its highest sphere; the YADE settling is not run). The real
esysparticle runs through esys_scripts/launch.py; the record must say status ok with finite receiver columns.
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

from conftest import ROOT
from test_esys_engine import esys

sys.path.insert(0, ROOT)
from plan import calving, engine_comparison  # noqa: E402
from plan.config import load  # noqa: E402

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

GENGEO = "/usr/bin/python3"


def gengeo_box(path, dims, radius_range, seed):
    subprocess.run([GENGEO, os.path.join(ROOT, "packing", "gengeo_packing.py"), "--shape", "box", "--dims",
                    *map(str, dims), "--radius-range", *map(str, radius_range), "--seed", str(seed),
                    "--insert-fails", "200", "--out", str(path)], check=True, capture_output=True, cwd=ROOT)
    return path


def tiny_scene(tmp_path):
    """Params of the smoke scenario with a short glacier and a small tank, and its ice and water files."""
    config = load(os.path.join(ROOT, "config", "config.yaml"), os.path.join(ROOT, "config", "smoke.yaml"))
    run_id = calving.runs(config, every=True)[0]
    p = calving.run_params(config, run_id)
    p.update(engine_comparison.esys_settings(config))
    g = p["geometry"]
    g.update({"left_wall_x": -3.0, "ledge_edge_x": -1.0, "right_wall_x": 1.5})
    p.update({"overhang_m": 1.0, "height_m": 0.5, "max_time_s": 0.06, "detach_timeout_s": 0.06,
              "preload": dict(p["preload"], max_time_s=0.01, min_time_s=0.0)})
    depth = 0.4
    ice = gengeo_box(tmp_path / "ice.h5", [3.6, 1.0, depth], [0.1, 0.2], 1)
    water = gengeo_box(tmp_path / "water_block.h5", [2.0, 1.0, depth], [0.12, 0.24], 2)
    with h5py.File(water) as f:
        centres, radii = f["centres"][...], f["radii"][...]
    centres += np.array([g["left_wall_x"], g["tank_bottom_y"], 0.0])  # on the tank bottom, against the left wall
    settled = tmp_path / "water_settled.h5"
    with h5py.File(settled, "w") as f:
        f["centres"], f["radii"] = centres, radii
        f.attrs.update({"surface_y": float((centres[:, 1] + radii).max()), "shape": "box", "packer": "gengeo",
                        "note": "GenGeo box placed in the tank, not settled (test)"})
    surface = float((centres[:, 1] + radii).max())
    p["receivers"] = {"radius_m": 0.3,
                      "water": [{"name": "R1", "x": -1.5, "depth": 0.3}, {"name": "R2", "x": -2.5, "depth": 0.3}],
                      "ice": [{"name": "R1", "x": -0.6, "height": 0.5}, {"name": "R2", "x": 0.8, "height": 0.5}]}
    assert surface < g["tank_bottom_y"] + 1.5
    return p, ice, settled


@pytest.mark.engine
def test_esys_calving_smoke_run_exits_cleanly(tmp_path):
    p, ice, water = tiny_scene(tmp_path)
    params = tmp_path / "run.json"
    params.write_text(json.dumps(p))
    out = tmp_path / "r.h5"
    proc = esys("esys_scripts/calving.py", "--packing", ice, "--water", water, "--params", params, "--out", out,
                timeout=120)
    assert proc.returncode == 0, proc.stdout[-4000:]
    with h5py.File(out) as f:
        attrs = dict(f.attrs)
        series = {k: f["series"][k][...] for k in f["series"]}
    assert attrs["status"] == "ok", attrs["stop_reason"]
    receivers = json.loads(attrs["receivers"])
    assert [(r["medium"], r["name"]) for r in receivers] == [("water", "R1"), ("water", "R2"), ("ice", "R1"),
                                                             ("ice", "R2")]
    assert all(r["members"] >= 1 for r in receivers)
    for r in receivers:
        for q in ("ax", "ay", "az", "x", "y", "z"):
            column = series[f"{r['medium']}_{r['name']}_{q}"]
            assert len(column) >= 3 and np.isfinite(column).all(), (r, q)
    for name in ("step", "time", "bonds_intact", "bonds_broken", "block_x", "block_y", "block_vx", "block_vy",
                 "block_ay", "touching_water", "vmax"):
        assert name in series and np.isfinite(series[name]).all(), name
    assert series["time"][0] == 0.0 and np.all(np.diff(series["time"]) > 0)
    assert attrs["particles_ice"] > 0 and attrs["particles_water"] > 0 and attrs["bonds_initial"] > 0
    # the overhang, released, starts to fall: its mass centre moves down (gravity acts, the support is gone)
    assert series["block_y"][-1] < series["block_y"][0]
    for key in ("t_crack", "t_detach", "t_impact", "main_body_kept_fraction", "largest_fragment_share", "dt",
                "wall_seconds"):
        assert key in attrs, key


def test_engine_comparison_calving_cases_are_checked():
    """A calving case that is no scenario of the calving section is refused with the key named (plan/checks.py)."""
    from plan.checks import engine_problems
    config = load(os.path.join(ROOT, "config", "config.yaml"))
    assert not [m for m in engine_problems(config) if "calving" in m]
    config["engine_comparison"]["calving"] = ["h5_L10", "h7_L3"]
    problems = engine_problems(config)
    assert any(m.startswith("config key 'engine_comparison.calving[1]'") and "'h7_L3'" in m for m in problems), problems
