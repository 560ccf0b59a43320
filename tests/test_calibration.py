"""Calibration: micro parameters from macro targets, GrainLearning driving the workflow.

Bad calibration input is refused before any run, with the key named (config check and `snakemake calibrate`).
At the smoke scale (config/smoke.yaml's cylinder, the real YADE through Snakemake, nothing mocked): calibrating
micro E alone against the macro E the workflow itself computes for the study's set d2260_t07 recovers micro E
within 10 % in at most 3 iterations of at most 8 runs; a calibration stopped after iteration 0 resumes without
rerunning any finished run, and a finished one reruns nothing.
"""
import copy
import json
import os

import pandas as pd
import pytest
import yaml

from plan.checks import ConfigError, validate_config
from conftest import ROOT, snakemake

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

TRUE_YOUNG = 1.0e11  # d2260_t07: micro E 100,000 MPa (config/uniaxial_parameter_sets.csv)
SMOKE = {"truth": {"set": "d2260_t07"}, "targets": {"macro_young_Pa": {"relative_uncertainty": 0.02}},
         "parameters": {"young_Pa": {"min": 5.0e10, "max": 2.0e11}}, "samples": 8, "max_iterations": 3}


@pytest.fixture
def config():
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        return yaml.safe_load(f)


def error_of(config, calibration):
    config["calibration"] = {"bad": calibration}
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    return str(info.value)


def test_example_calibrations_are_valid(config):
    for name in ("calibration_identify.yaml", "calibration_sandstone.yaml"):
        merged = copy.deepcopy(config)
        with open(os.path.join(ROOT, "config", name)) as f:
            merged["calibration"] = yaml.safe_load(f)["calibration"]
        validate_config(merged)
    config["calibration"] = {"smoke": SMOKE}
    validate_config(config)


def test_prior_outside_schema_range_is_refused(config):
    bad = copy.deepcopy(SMOKE)
    bad["parameters"]["poisson"] = {"min": 0.1, "max": 0.7}
    message = error_of(config, bad)
    assert "calibration.bad.parameters.poisson.max" in message and "0.7" in message and "(-1, 0.5]" in message


def test_inverted_prior_is_refused(config):
    bad = copy.deepcopy(SMOKE)
    bad["parameters"]["young_Pa"] = {"min": 2.0e11, "max": 5.0e10}
    message = error_of(config, bad)
    assert "calibration.bad.parameters.young_Pa" in message and "min < max" in message


def test_target_no_scene_produces_is_refused(config):
    bad = copy.deepcopy(SMOKE)
    bad["targets"]["fracture_toughness_Pa"] = {"relative_uncertainty": 0.1}
    message = error_of(config, bad)
    assert "calibration.bad.targets.fracture_toughness_Pa" in message and "no scene produces" in message
    assert "tensile_strength_Pa (brazilian)" in message


def test_zero_samples_is_refused(config):
    bad = dict(SMOKE, samples=0)
    message = error_of(config, bad)
    assert "calibration.bad.samples" in message and "0 is outside the allowed range [2, 10000]" in message


def test_too_few_samples_for_the_ess_target_is_refused(config):
    message = error_of(config, dict(SMOKE, samples=4))  # 4 x 0.3: the weight of an iteration on about one sample
    assert "calibration.bad.samples" in message and "allowed are samples >= 7" in message


def test_missing_value_and_fixed_are_refused(config):
    bad = {"targets": {"macro_young_Pa": {"uncertainty": 1.0e9}}, "parameters": {"young_Pa": {"min": 1e10, "max": 1e11}},
           "samples": 4, "max_iterations": 1}
    message = error_of(config, bad)
    assert "calibration.bad.targets.macro_young_Pa.value' is missing" in message
    assert "calibration.bad.fixed" in message and "'density'" in message


@pytest.mark.workflow
def test_snakemake_refuses_before_any_run(tmp_path):
    bad = tmp_path / "bad.yaml"
    results = tmp_path / "results"
    bad.write_text(yaml.safe_dump({"results_dir": str(results), "calibration": {"bad": dict(SMOKE, samples=0)}}))
    proc = snakemake("calibrate", "--cores", "1", "--configfile", "config/smoke.yaml", str(bad), check=False)
    assert proc.returncode != 0
    assert "calibration.bad.samples" in proc.stdout
    assert not results.exists()  # nothing ran, not even a packing
    # no calibration at all: `snakemake calibrate` says how to give one
    empty = tmp_path / "empty.yaml"
    empty.write_text(yaml.safe_dump({"results_dir": str(results)}))
    proc = snakemake("calibrate", "--cores", "1", "--configfile", "config/smoke.yaml", str(empty), check=False)
    assert proc.returncode != 0 and "config key 'calibration' names no calibration" in proc.stdout


def run_jobs(stdout, rule):
    """Output records of the jobs of `rule` that a Snakemake run or dry run lists."""
    records, current = [], None
    for line in stdout.splitlines():
        line = line.strip()
        if line.startswith(("rule ", "checkpoint ")):
            current = line.split()[1].rstrip(":")
        elif line.startswith("output:") and current == rule:
            records.append(line.split(":", 1)[1].strip())
    return records


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_calibration_recovers_micro_young_and_resumes(tmp_path):
    config = tmp_path / "calibration.yaml"
    results = tmp_path / "results"
    config.write_text(yaml.safe_dump({"results_dir": str(results), "calibration": {"smoke_e": SMOKE}}))
    args = ("--profile", "profiles/default", "--cores", "2", "--configfile", "config/smoke.yaml", str(config))
    base = results / "calibration" / "smoke_e"
    # 1. stop after iteration 0's GrainLearning update (as if interrupted there)
    snakemake(f"{base}/iter0/state.json", *args)
    iter0 = sorted((base / "iter0" / "runs" / "uniaxial_compression").glob("*.h5"))
    assert 1 <= len(iter0) <= 8
    mtimes = {p: p.stat().st_mtime for p in iter0}
    # 2. resuming plans no run of iteration 0 (dry run)
    proc = snakemake("calibrate", "-n", *args)
    planned = run_jobs(proc.stdout, "calibration_uniaxial_compression_run")
    assert not any("/iter0/" in p for p in planned), planned
    # 3. the whole calibration: iteration 0's runs are not rerun
    snakemake("calibrate", *args)
    assert {p: p.stat().st_mtime for p in iter0} == mtimes
    iterations = pd.read_csv(base / "iterations.csv")
    posterior = pd.read_csv(base / "posterior.csv").set_index("parameter")
    table = pd.read_csv(results / "tables" / "calibration_smoke_e.csv").set_index("quantity")
    n_iter = iterations.iteration.nunique()
    per_iteration = iterations.groupby("iteration").size()
    assert n_iter <= 3 and (per_iteration <= 8).all()
    mean = posterior.loc["young_Pa", "mean"]
    assert abs(mean - TRUE_YOUNG) / TRUE_YOUNG < 0.10, posterior
    assert posterior.loc["young_Pa", "q05"] <= mean <= posterior.loc["young_Pa", "q95"]
    assert posterior.grainlearning_version.iloc[0] == "2.0.5"
    # every sample is in iterations.csv with its parameters, macro value, weight and iteration
    assert {"sample", "iteration", "young_Pa", "macro_young_Pa", "weight", "status"} <= set(iterations.columns)
    assert iterations.groupby("iteration").weight.sum().round(6).eq(1.0).all()
    # the verification run at the posterior mean stands beside the target
    row = table.loc["macro_young_Pa"]
    verified = pd.read_csv(base / "verify" / "outputs.csv").iloc[0]
    target = pd.read_csv(base / "targets.csv").set_index("target").loc["macro_young_Pa", "value"]
    assert verified.status == "ok" and row.target == pytest.approx(target, rel=1e-3)  # the table prints 4 digits
    assert row.calibrated == pytest.approx(verified.macro_young_Pa, rel=1e-3)
    assert row.relative_error == pytest.approx((verified.macro_young_Pa - target) / target, rel=1e-3)
    assert abs(row.relative_error) < 0.10
    assert table.loc["young_Pa", "target"] == pytest.approx(TRUE_YOUNG)
    assert (results / "figures" / "calibration_smoke_e.png").stat().st_size > 0
    for k in sorted(iterations.iteration.unique()):
        state = json.load(open(base / f"iter{k}" / "state.json"))
        assert state["grainlearning_version"] == "2.0.5" and state["samples"] == 8
    # 4. a finished calibration reruns nothing
    proc = snakemake("calibrate", "-n", *args)
    assert "Nothing to be done" in proc.stdout, proc.stdout[-3000:]
