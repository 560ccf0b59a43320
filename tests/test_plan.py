"""The study's plan (plan/) without Snakemake: which runs each config has, their parameters, and the refusals.

The workflow's rules only wire these functions to files (rules/common.smk); the Snakemake-level tests
(test_uniaxial_workflow.py, test_resume.py, ...) check the wiring. Here: counts of runs of the default, smoke and
paper configs, one parameter set against its CSV row in SI, every compression-based study built on the one
compression builder, and bad configs refused with the key named.
"""
import copy
import os

import pandas as pd
import pytest
import yaml

from plan import (brazilian, calibration, calving, engine_comparison, ladder, packings, radius_ratio, stability,
                  stretching, uniaxial_compression)
from plan.checks import ConfigError, require, validate_config
from plan.config import ROOT, load
from plan.scenes import SCENES, study_outputs

pytestmark = []  # needs neither an engine nor Snakemake

INTERFACE = ("runs", "run_params", "ladder_params", "packings", "materials", "record", "records", "outputs")


@pytest.fixture(scope="module")
def default():
    return load()


def test_registry_lists_the_scenes_once_with_one_interface():
    with open(os.path.join(ROOT, "config", "schema.yaml")) as f:
        allowed = yaml.safe_load(f)["properties"]["scenes"]["items"]["enum"]
    assert list(SCENES)[:4] == ["uniaxial_compression", "brazilian", "stretching", "calving"]  # the study's order
    assert sorted(SCENES) == sorted(allowed)  # the schema's `scenes` are the registry's
    for name, module in SCENES.items():
        assert module.NAME == name
        assert os.path.exists(os.path.join(ROOT, module.SCRIPT)), module.SCRIPT
        assert isinstance(module.RUN_KEYS, tuple) and module.RUN_KEYS
        for function in INTERFACE:
            assert callable(getattr(module, function)), (name, function)


def test_default_smoke_and_paper_plans(default):
    counts = {name: len(SCENES[name].runs(default)) for name in ("uniaxial_compression", "brazilian", "stretching",
                                                                   "calving")}
    assert counts == {"uniaxial_compression": 39, "brazilian": 4, "stretching": 7 * 4, "calving": 3 * 3}
    assert len(stability.runs(default)) == 8 * 7
    # each ladder axis alone (the base rung once), the finest of all three, the base on two other seeds
    assert len(ladder.rungs(default, "uniaxial_compression")) == 3 + 2 + 2 + 1 + 2
    assert ladder.reference_rung(default, "uniaxial_compression") == "r0.7_dt0.25_v0.5"

    smoke = load("config/smoke.yaml")
    assert uniaxial_compression.runs(smoke) == ["d2260_t07", "d2260_t13"]
    assert brazilian.runs(smoke) == ["brazilian_g200", "brazilian_g333"]
    assert stretching.runs(smoke) == ["A_v1", "A_v50", "G_v1", "G_v50"]
    assert calving.runs(smoke) == ["h1_L2"]

    paper = load("config/paper.yaml")
    assert brazilian.runs(paper)[-1] == "brazilian_g741"  # the study's whole Rmax/Rmin range
    assert uniaxial_compression.run_params(paper, "d2260_t07")["max_steps"] == 50_000_000
    rmin, rmax = paper["packings"]["uniaxial_cylinder"]["radius_range"]
    assert rmax / rmin == pytest.approx(10.0)  # the study's radii 0.3-3 mm

    # every planned output of a scene is a path under its config's results_dir
    for config in (default, smoke, paper):
        assert all(p.startswith(config["results_dir"] + "/") for p in study_outputs(config))


def test_a_compression_run_gets_its_set_in_si(default):
    row = pd.read_csv(os.path.join(ROOT, "config", "uniaxial_parameter_sets.csv")).set_index("set_id").loc["d2260_t07"]
    params = uniaxial_compression.run_params(default, "d2260_t07")
    assert params["young_Pa"] == pytest.approx(row.micro_young * 1e6)  # Table 4's MPa
    assert params["cohesion_Pa"] == pytest.approx(row.micro_cohesion * 1e6)
    assert (params["density"], params["poisson"], params["tan_angle"]) == (row.density_kg_m3, row.micro_poisson,
                                                                            row.tan_angle)
    assert params["seed"] == default["packings"]["uniaxial_cylinder"]["seed"]
    assert all(params[k] == default["uniaxial_compression"][k] for k in uniaxial_compression.RUN_KEYS)


def test_every_compression_study_builds_on_the_scene_run(default):
    base = uniaxial_compression.run_params(default, "d2260_t07")

    def differs(params):
        return {k for k in set(base) | set(params) if base.get(k) != params.get(k)}

    rung = ladder.rungs(default, "uniaxial_compression")
    fast = next(r for r, (scale, dt, rate, seed) in rung.items() if rate == 2.0)
    p = ladder.run_params(default, "uniaxial_compression", fast)
    assert p["velocity_over_c"] == 2 * base["velocity_over_c"]
    assert differs(p) == {"velocity_over_c", "velocity_per_strength", "ladder_rung", "ladder_radius_scale",
                          "ladder_rate_factor"}
    assert differs(radius_ratio.run_params(default, "uniaxial_ratio10", "d2260_t07")) == {"packing", "radius_ratio"}
    assert differs(engine_comparison.compression_params(default, "uniaxial_cylinder", "d2260_t07")) == {
        "packing", "esys_workers", "esys_viscosity", "esys_static_mu"}
    sweep = stability.run_params(default, "stiff_dt0.5")
    assert sweep["young_Pa"] == default["stability"]["base"]["young_Pa"] and sweep["network_bound"] is False
    assert {k: sweep[k] for k in ("friction", "criterion", "strain_cap")} == {
        k: base[k] for k in ("friction", "criterion", "strain_cap")}


def test_stretching_run_ids_name_model_and_velocity(default):
    for run in stretching.runs(default):
        model, velocity = stretching.model_and_velocity(default, run)
        assert stretching.run_id(model, velocity) == run
        assert stretching.run_params(default, run)["velocity"] == velocity
    assert stretching.model_and_velocity(default, "G_v5") == ("G", 5e-3)


def test_packing_files_are_named_by_their_spec(default):
    spec = default["packings"]["uniaxial_cylinder"]
    assert packings.packing_file(default, "uniaxial_cylinder") == (
        "results/packings/gengeo_cylinder_0.025x0.1_r0.0016-0.0048_s1_f1000_i1000_t1e-06_b1e-05_u0.001.h5")
    grown = dict(spec, packer="grown")
    assert packings.packing_id(default, grown) == "cylinder_0.025x0.1_r0.0016-0.0048_s1"
    # the ladder's rungs add scaled packings of the same packer and settings
    ids = packings.specs(default)
    assert len(ids) > len(default["packings"])
    assert all(s["packer"] == "gengeo" for s in ids.values())
    committed = pd.read_csv(os.path.join(ROOT, "results", "tables", "packings.csv")).name.tolist()
    assert packings.tabled(default) == committed


def test_calibration_steps_get_only_their_keys():
    config = load("config/calibration_identify.yaml")
    name = next(iter(config["calibration"]))
    assert calibration.step_spec(config, name, ("samples",)).keys() == {"name", "parameters", "samples"}
    truth = calibration.spec(config, name)["truth_material"]
    assert truth == uniaxial_compression.set_material(config, config["calibration"][name]["truth"]["set"])
    params = calibration.uniaxial_params(config, name, "truth", "truth")
    assert params["set_id"] == f"{name}_truth_truth" and params["young_Pa"] == truth["young_Pa"]


def test_calibration_iterations_end_at_the_first_stop_or_the_limit(tmp_path):
    config = load("config/calibration_identify.yaml")
    name = next(iter(config["calibration"]))
    limit = calibration.calibrations(config)[name]["max_iterations"]
    assert limit >= 3

    def states(stop_at):
        for k in range(limit):
            (tmp_path / f"{stop_at}_{k}.json").write_text(f'{{"stop": {str(k == stop_at).lower()}}}')
        return lambda k: str(tmp_path / f"{stop_at}_{k}.json")
    assert calibration.iterations_until_stop(config, name, states(1)) == [0, 1]
    assert calibration.iterations_until_stop(config, name, states(limit + 5)) == list(range(limit))


def test_ladder_table_is_read_only_when_on_disk(tmp_path):
    config = load("config/smoke.yaml", overrides={"results_dir": str(tmp_path)})
    path = ladder.outputs(config)[0]
    assert ladder.table_on_disk(config) == "" and ladder.table_digest(config) == ""
    os.makedirs(os.path.dirname(path))
    with open(path, "w") as f:
        f.write("scene,rung\nuniaxial_compression,base\n")
    assert ladder.table_on_disk(config) == path
    before = ladder.table_digest(config)
    with open(path, "a") as f:
        f.write("uniaxial_compression,fine\n")
    assert len(before) == 12 and ladder.table_digest(config) != before  # a rerun ladder reruns the tables


def _refused(config, key, check=validate_config):
    with pytest.raises(ConfigError) as e:
        check(config)
    assert f"'{key}" in str(e.value), str(e.value)


def test_bad_configs_are_refused_with_the_key(default):
    config = copy.deepcopy(default)
    config["uniaxial_compression"]["sets"] = ["d2260_t07", "no_such_set"]
    _refused(config, "uniaxial_compression.sets")

    config = copy.deepcopy(default)
    config["calving"]["overhangs_m"] = [9.0, 30.0]
    _refused(config, "packings.calving_ice.dims")

    config = copy.deepcopy(default)
    config["ladder"]["uniaxial_compression"]["run"] = "no_such_set"
    validate_config(config, ladder=False)  # deferred: only a ladder job checks it
    _refused(config, "ladder.uniaxial_compression.run", lambda c: require("ladder", c))

    config = copy.deepcopy(default)
    config["radius_ratio"]["sets"] = ["no_such_set"]
    _refused(config, "radius_ratio.sets", lambda c: require("radius_ratio", c))

    config = copy.deepcopy(default)
    config["engine_comparison"]["brazilian"] = ["uniaxial_cylinder"]
    _refused(config, "engine_comparison.brazilian[0]", lambda c: require("engine_comparison", c))
    require("engine_comparison", default)

    with pytest.raises(ConfigError, match="stretching.run_models"):
        stretching.run_params(load("config/smoke.yaml"), "D_v1")
