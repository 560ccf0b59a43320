"""Bad config fails before any simulation, with a message naming the key and the allowed range."""
import copy
import os

import pytest
import yaml
from snakemake.utils import update_config

from plan.checks import ConfigError, validate_config
from conftest import ROOT, snakemake

pytestmark = []  # the tests that run an engine or Snakemake carry their markers



@pytest.fixture
def config():
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        return yaml.safe_load(f)


def error_of(config):
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    return str(info.value)


def test_default_and_smoke_configs_are_valid(config):
    validate_config(config)
    with open(os.path.join(ROOT, "config", "smoke.yaml")) as f:
        smoke = yaml.safe_load(f)
    merged = copy.deepcopy(config)
    update_config(merged, smoke)  # the recursive merge Snakemake applies to --configfile
    validate_config(merged)


def test_poisson_outside_range_names_key_and_range(config, tmp_path):
    table = tmp_path / "sets.csv"
    table.write_text("set_id,density_kg_m3,micro_young,micro_poisson,micro_cohesion,tan_angle\n"
                     "bad,2260,1e5,0.6,100,1.0\n")
    config["uniaxial_compression"]["parameter_sets"] = str(table)
    message = error_of(config)
    assert "uniaxial_compression.parameter_sets" in message and "micro_poisson" in message
    assert "0.6" in message and "(-1, 0.5]" in message


def test_negative_radius_range(config):
    config["packings"]["uniaxial_cylinder"]["radius_range"] = [-1e-3, 3e-3]
    message = error_of(config)
    assert "packings.uniaxial_cylinder.radius_range" in message and "outside the allowed range (0, inf)" in message


def test_inverted_radius_range(config):
    config["packings"]["uniaxial_cylinder"]["radius_range"] = [3e-3, 1e-3]
    message = error_of(config)
    assert "packings.uniaxial_cylinder.radius_range" in message and "0 < rmin <= rmax" in message


def test_unknown_scene(config):
    config["scenes"] = ["uniaxial_compression", "triaxial"]
    message = error_of(config)
    assert "scenes.1" in message and "'triaxial'" in message and "one of" in message


def test_a_mistyped_key_gets_the_nearest_allowed_one(config):
    config["brazilian"]["velocty_over_c"] = config["brazilian"].pop("velocity_over_c")
    message = error_of(config)
    assert "'velocty_over_c': did you mean 'velocity_over_c'?" in message
    config = yaml.safe_load(open(os.path.join(ROOT, "config", "config.yaml")))
    config["brazilian"]["zzz"] = 1                    # nothing close: no guess
    assert "did you mean" not in error_of(config)


def test_an_exponent_yaml_reads_as_text_gets_a_hint(config):
    config["brazilian"].update(yaml.safe_load("young: 1.0e6"))   # PyYAML (YAML 1.1): the string '1.0e6'
    message = error_of(config)
    assert "brazilian.young" in message and "write the exponent with a sign" in message and "1.0e+6" in message
    config["brazilian"]["young"] = "soft"            # text that is no number: the plain message
    assert "exponent" not in error_of(config)


def test_missing_key(config):
    del config["uniaxial_compression"]["dt_fraction"]
    message = error_of(config)
    assert "uniaxial_compression.dt_fraction" in message and "missing" in message


def test_dt_fraction_range(config):
    config["uniaxial_compression"]["dt_fraction"] = 1.5
    message = error_of(config)
    assert "uniaxial_compression.dt_fraction" in message and "(0, 1]" in message


@pytest.mark.workflow
def test_snakemake_refuses_bad_config_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("results_dir: %s\nuniaxial_compression:\n  dt_fraction: -0.5\n" % (tmp_path / "res"))
    proc = snakemake("--cores", "1", "--configfile", str(bad), check=False)
    assert proc.returncode != 0
    assert "uniaxial_compression.dt_fraction" in proc.stdout and "(0, 1]" in proc.stdout
    assert not (tmp_path / "res").exists()  # nothing ran, nothing was written


def test_a_claims_tier_that_is_the_run_itself_is_refused(config):
    config["claims"]["tiers"] = {"decide": config["results_dir"] + "/tables"}
    message = error_of(config)
    assert "claims.tiers.decide" in message and "own tables folder" in message


def test_a_claims_tier_name_outside_the_pattern_is_refused(config):
    config["claims"]["tiers"] = {"Study Scale": "results_paper/tables"}
    assert "claims.tiers" in error_of(config)
