"""The cluster cost estimate (analysis/cost/): a model for every scene, resources that follow from it, and a
prediction checked against a real smoke run.

The plan comes from Snakemake's real dry run; nothing here runs YADE except the smoke study of conftest.py.
"""
import json
import math
import os
import re
import subprocess
import sys

import pytest

from analysis.cost import pricing
from analysis.cost.check import measured
from analysis.cost.model import GenGeoModel, packing_count, packing_of
from analysis.cost.scenes import CostModel, scene_of
from plan import config as plan_config, packings
from conftest import snakemake
from tests.test_tables_without_yade import _path_without_yade

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_packings_not_made_are_read_from_the_plan():
    config = plan_config.load("config/paper.yaml")
    study_cylinder = {"shape": "cylinder", "dims": [0.05, 0.2], "radius_range": [3e-4, 3e-3], "seed": 1}
    config["packings"].update(gengeo_cylinder=study_cylinder, grown_cylinder=dict(study_cylinder, packer="grown"))
    specs = packings.specs(config)
    name = "results_x/packings/" + packings.packing_id(config, study_cylinder) + ".h5"
    assert name.endswith("gengeo_cylinder_0.05x0.2_r0.0003-0.003_s1_f1000_i1000_t1e-06_b1e-05_u0.001.h5")
    gengeo = GenGeoModel()
    n, rmin, rmax, dims, exists = packing_of(name, gengeo, specs)
    assert (rmin, rmax, dims, exists) == (3e-4, 3e-3, [0.05, 0.2], False)
    grown = "results_x/packings/" + packings.packing_id(config, config["packings"]["grown_cylinder"]) + ".h5"
    grown_n = packing_of(grown, gengeo, specs)[0]
    assert grown_n == packing_count("cylinder", [0.05, 0.2], 3e-4, 3e-3)
    assert n > grown_n  # GenGeo fills the voids with small spheres: more than the grown packer's count


def test_gengeo_count_grows_with_the_radius_ratio():
    gengeo = GenGeoModel()  # from the committed results/tables/packings.csv: the same on every machine
    counts = [gengeo.count("cylinder", [0.005, 0.005], rmax / ratio, rmax) for ratio, rmax in ((2, 5e-4), (5, 5e-4))]
    # a smaller Rmin at the same Rmax packs more particles, and the fit meets each measured packing within 2 x
    assert counts[1] > counts[0]
    for p in gengeo.points:
        estimate_n = gengeo.count(p["shape"], p["dims"], p["rmin"], p["rmax"])
        assert 0.5 < estimate_n / p["particles"] < 2.0, (p, estimate_n)


def _estimate_lines(args, env=None):
    proc = subprocess.run([sys.executable, "-m", "analysis.cost.estimate", *args], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return proc.stdout


@pytest.mark.workflow
@pytest.mark.parametrize("config, targets", [
    (["config/paper.yaml"], []),                                       # the four scenes, stability, tables
    (["config/smoke.yaml"], ["all", "ladder", "radius_ratio", "engine_comparison"]),  # scenes reused, ESyS twins
])
def test_every_planned_rule_has_a_cost_model_without_yade(config, targets, tmp_path):
    no_yade = tmp_path / "no_yade.yaml"
    no_yade.write_text(f"yade:\n  executable: /nonexistent/yade\nresults_dir: {tmp_path / 'results'}\n")
    env = dict(os.environ, PATH=_path_without_yade(tmp_path))
    out = _estimate_lines([*targets, "--forceall", "--config", *config, str(no_yade)], env=env)
    assert "NO COST MODEL" not in out and "(b)" not in out, out
    rules = {m.group(1) for m in re.finditer(r"^(\w+) +\d+ ", out, re.MULTILINE)} - {"total"}
    simulating = {"packing_gengeo", "uniaxial_compression_run", "brazilian_run", "stretching_run", "calving_settle",
                  "calving_run"}
    assert simulating <= rules, rules
    if targets:
        assert {"ladder_uniaxial_compression", "radius_ratio_run", "esys_uniaxial_compression_run",
                "esys_brazilian_run", "esys_stretching_run"} <= rules, rules


def _cost_model(tmp_path, extra_yaml="", name="case.yaml"):
    cfg = tmp_path / name
    cfg.write_text(f"results_dir: {tmp_path / 'results'}\n{extra_yaml}")
    return CostModel(["config/smoke.yaml", str(cfg)], use_files=False), ["config/smoke.yaml", str(cfg)]


def _jobs(model, configfiles, rule):
    jobs = pricing.planned_jobs(configfiles, forceall=True)
    return [(j, model.job(j)) for j in jobs if j["rule"] == rule]


@pytest.mark.workflow
def test_steps_follow_the_scenes_physics(tmp_path):
    """Brazilian: finer radii, smaller dt, more steps; stretching: dt capped by the strain per step; calving: a
    fall from higher up takes more steps at the same dt."""
    model, configfiles = _cost_model(tmp_path)
    braz = {j["wildcards"]: e for j, e in _jobs(model, configfiles, "brazilian_run")}
    g200, g333 = braz["run_id=brazilian_g200"], braz["run_id=brazilian_g333"]
    assert g333["dt"] < g200["dt"] and g333["steps"] > g200["steps"]
    assert g200["steps_upper"] >= g200["steps"] and g200["cpu_s_upper"] >= g200["cpu_s"] > 0
    stretch = {j["wildcards"]: e for j, e in _jobs(model, configfiles, "stretching_run")}
    fast, slow = stretch["model=A, vlabel=50"], stretch["model=A, vlabel=1"]
    assert fast["dt"] < slow["dt"]  # at most max_strain_per_step x ly of clamp travel per step
    model_high, configfiles_high = _cost_model(tmp_path, "calving: {heights_m: [3]}\n", "high.yaml")
    (_, low), = _jobs(model, configfiles, "calving_run")
    (_, high), = _jobs(model_high, configfiles_high, "calving_run")
    assert high["steps"] > low["steps"] and high["dt"] == low["dt"]


def test_suggested_resources_checkpoint_long_runs_only():
    long_ckpt = [({}, {"cpu_s": 200 * 3600.0, "mem_mb": 4000.0, "checkpointed": True})]
    r = pricing.suggested_resources(long_ckpt, checkpoint_minutes=30)
    assert r["runtime"] == pricing.MAX_JOB_MINUTES and r["mem_mb"] == 5000
    assert r["retries"] == math.ceil(1.5 * 200 * 60 / (pricing.MAX_JOB_MINUTES - 30))
    long_plain = [({}, {"cpu_s": 200 * 3600.0, "mem_mb": 4000.0, "checkpointed": False})]
    assert "retries" not in pricing.suggested_resources(long_plain, checkpoint_minutes=30)
    short = [({}, {"cpu_s": 60.0, "mem_mb": 100.0, "checkpointed": True})]
    assert pricing.suggested_resources(short, 30) == {"runtime": 10, "mem_mb": 500, "threads": 1}


@pytest.mark.workflow
def test_a_runtime_below_the_longest_job_is_warned_for_every_scene(tmp_path):
    cfg = tmp_path / "short.yaml"
    rules = ["stretching_run", "brazilian_run", "calving_run", "uniaxial_compression_run", "calving_settle"]
    cfg.write_text("resources:\n" + "".join(f"  {r}: {{runtime: 1, mem_mb: 100}}\n" for r in rules)
                   + f"results_dir: {tmp_path / 'results'}\n")
    out = _estimate_lines(["--forceall", "--config", "config/paper.yaml", str(cfg)])
    warned = {line.split()[1].rstrip(":") for line in out.splitlines() if line.startswith("WARNING:")}
    assert set(rules) <= warned, out
    assert "cannot resume after a timeout" in out  # stretching and calving have no checkpoints


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_prediction_against_the_smoke_run(tmp_path):
    """The estimate of the smoke study (before any run: packings counted, not read) against its real jobs'
    CPU seconds (a smoke run of its own, 2 jobs at a time). Stated factor: each simulating job within 3 x,
    their total within 1.6 x (analysis/cost/estimate_check.yaml checks the 30 % target one job at a time).
    Two jobs at a time share the machine, and a job of a few seconds is mostly YADE's start-up: the same 2,430-step
    Brazilian job took 2.98 s in one `make test` and 4.82 s in the next. Noise only adds time, so a job outside the
    factor is timed again alone (as the check does), at most twice, and its shortest time counts. The cost model's
    throughput (analysis/cost/data/throughput.csv) was measured on YADE's own model, so the smoke run here is
    engine_model yade; ESyS's model costs more per step and takes fewer steps to failure
    (analysis/cost/bench_moment_rule.py; docs/history.md, "The study's model in YADE")."""
    results = tmp_path / "results"
    cfg = tmp_path / "case.yaml"
    cfg.write_text(f"results_dir: {results}\nengine_model: yade\n")
    configfiles = ["config/smoke.yaml", str(cfg)]
    snakemake("--profile", "profiles/default", "--cores", "2", "--configfile", *configfiles)
    model = CostModel(configfiles, use_files=False)
    pairs = []
    for job in pricing.planned_jobs(configfiles, forceall=True):
        if scene_of(job) in (None, "packing_gengeo", "packing_grown"):
            continue  # packings take a second or two here: noise
        predicted, real = model.job(job)["cpu_s"], measured(job)["cpu_s"]
        for _ in range(2):  # at most two more timings, alone
            if 1 / 3 < predicted / real < 3:
                break
            snakemake("--profile", "profiles/default", "--cores", "1", "--force", job["output"].split(", ")[0],
                      "--configfile", *configfiles)
            real = min(real, measured(job)["cpu_s"])
        pairs.append((job["rule"], job["wildcards"], predicted, real))
    assert len(pairs) >= 8, pairs
    report = json.dumps(pairs, indent=0)
    for rule, wildcards, predicted, real in pairs:
        assert 1 / 3 < predicted / real < 3, report
    total_predicted, total_real = sum(p[2] for p in pairs), sum(p[3] for p in pairs)
    assert 1 / 1.6 < total_predicted / total_real < 1.6, report


@pytest.mark.engine
@pytest.mark.workflow
def test_a_rules_retries_come_from_the_config(tmp_path):
    """resources.<rule>.retries is the rule's own `retries:` (a failed run is resubmitted that many times), not a
    Slurm resource; without it the profile's retries apply."""
    paper = plan_config.load("config/paper.yaml")
    assert plan_config.retries(paper, "uniaxial_compression_run") >= 1  # the estimate's suggestion (test_paper_estimate)
    assert "retries" not in plan_config.resources(paper, "uniaxial_compression_run")
    assert plan_config.retries(paper, "stretching_run") is None
    cfg = tmp_path / "failing.yaml"  # every YADE run fails at once: /bin/false
    cfg.write_text(f"results_dir: {tmp_path / 'results'}\nyade: {{executable: /bin/false}}\n"
                   "resources: {uniaxial_compression_run: {retries: 1}}\n")
    proc = subprocess.run([os.path.join(os.path.dirname(sys.executable), "snakemake"), "--cores", "1", "--nocolor",
                           f"{tmp_path}/results/runs/uniaxial_compression/d2260_t07.h5",
                           "--configfile", "config/smoke.yaml", str(cfg)],
                          cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    assert proc.returncode != 0
    assert proc.stdout.count("Trying to restart job") == 1, proc.stdout[-3000:]
