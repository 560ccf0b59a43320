"""The cluster cost estimate (analysis/cost/estimate.py) plans the paper scale on GenGeo packings.

A GenGeo packing that does not exist yet is read from its spec in the plan (plan.packings.specs) and counted
from the GenGeo packings measured so far; the plan comes from Snakemake's real dry run.
"""
import math

import pytest

from analysis.cost import estimate as estimate_cost
from plan import config as plan_config, packings


def test_packings_not_made_are_read_from_the_plan():
    config = plan_config.load("config/paper.yaml")
    study_cylinder = {"shape": "cylinder", "dims": [0.05, 0.2], "radius_range": [3e-4, 3e-3], "seed": 1}
    config["packings"].update(gengeo_cylinder=study_cylinder, grown_cylinder=dict(study_cylinder, packer="grown"))
    specs = packings.specs(config)
    name = "results_x/packings/" + packings.packing_id(config, study_cylinder) + ".h5"
    assert name.endswith("gengeo_cylinder_0.05x0.2_r0.0003-0.003_s1_f1000_i1000_t1e-06_b1e-05_u0.001.h5")
    gengeo = estimate_cost.GenGeoModel()
    n, rmin, rmax, height, exists = estimate_cost.packing_of(name, gengeo, specs)
    assert (rmin, rmax, height, exists) == (3e-4, 3e-3, 0.2, False)
    grown = "results_x/packings/" + packings.packing_id(config, config["packings"]["grown_cylinder"]) + ".h5"
    grown_n = estimate_cost.packing_of(grown, gengeo, specs)[0]
    assert grown_n == estimate_cost.packing_count("cylinder", [0.05, 0.2], 3e-4, 3e-3)
    if gengeo.points:  # GenGeo fills the voids with small spheres: more than the grown packer's count
        assert n > grown_n


def test_gengeo_count_grows_with_the_radius_ratio():
    gengeo = estimate_cost.GenGeoModel()
    if len({round(p["rmax"] / p["rmin"], 3) for p in gengeo.points if p["shape"] != "slab"}) < 2:
        pytest.skip("fewer than two measured GenGeo radius ratios (results/tables/packings.csv missing)")
    counts = [gengeo.count("cylinder", [0.005, 0.005], rmax / ratio, rmax) for ratio, rmax in ((2, 5e-4), (5, 5e-4))]
    # a smaller Rmin at the same Rmax packs more particles, and the fit meets each measured packing within 2 x
    assert counts[1] > counts[0]
    for p in gengeo.points:
        estimate = gengeo.count(p["shape"], p["dims"], p["rmin"], p["rmax"])
        assert 0.5 < estimate / p["particles"] < 2.0, (p, estimate)


def test_paper_plan_estimates_gengeo_compression(capsys):
    total, upper = estimate_cost.estimate("config/paper.yaml", forceall=True)
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split() for line in out.splitlines() if line.split()}
    assert "packing_gengeo" in rows and "uniaxial_compression_run" in rows
    particles = float(rows["uniaxial_compression_run"][2])
    assert particles > 1e5 and math.isfinite(total) and upper >= total > 0
