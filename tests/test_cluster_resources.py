"""What a job asks of a cluster: threads from the config reach Snakemake, Slurm and YADE; every job asks for Slurm's
SIGTERM before its time limit, so that a run that checkpoints saves in time (docs/cluster.md, sections 3 and 4).

Unit tests on plan.config, and one dry run of the smoke study with threads set for one rule.
"""
import copy

import pytest

from conftest import ROOT, snakemake
from plan import config as plan_config

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

BASE = {"yade": {"executable": "yade", "threads": 1},
        "resources": {"default": {"runtime": 30, "mem_mb": 1000}, "brazilian_run": {"runtime": 8, "retries": 3}}}


def test_threads_come_from_the_rule_then_the_default_then_yade_threads():
    config = copy.deepcopy(BASE)
    assert plan_config.threads(config, "brazilian_run") == 1
    config["yade"]["threads"] = 4
    assert plan_config.threads(config, "brazilian_run") == 4
    config["resources"]["default"]["threads"] = 2
    assert plan_config.threads(config, "brazilian_run") == 2
    config["resources"]["brazilian_run"]["threads"] = 3
    assert plan_config.threads(config, "brazilian_run") == 3
    assert plan_config.threads(config, "calving_run") == 2


def test_resources_leave_out_rule_directives_and_signal_before_the_time_limit():
    config = copy.deepcopy(BASE)
    config["resources"]["brazilian_run"]["threads"] = 2
    brazilian = plan_config.resources(config, "brazilian_run")
    assert "threads" not in brazilian and "retries" not in brazilian
    assert brazilian["runtime"] == 8 and brazilian["mem_mb"] == 1000
    assert brazilian["slurm_extra"] == "--signal=TERM@120"             # a quarter of 8 minutes
    config["resources"]["default"]["runtime"] = 60
    assert plan_config.resources(config, "tables")["slurm_extra"] == "--signal=TERM@300"   # 60 minutes: the cap
    config["resources"]["brazilian_run"]["slurm_extra"] = "--signal=TERM@600 --exclusive"
    assert plan_config.resources(config, "brazilian_run")["slurm_extra"] == "--signal=TERM@600 --exclusive"


@pytest.mark.workflow
def test_threads_of_a_rule_reach_its_job_and_yade(tmp_path):
    extra = tmp_path / "threads.yaml"
    extra.write_text("resources:\n  brazilian_run: {threads: 2, runtime: 8}\n")
    proc = snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", str(extra),
                     "--config", f"results_dir={tmp_path / 'results'}")
    jobs = proc.stdout.split("\nrule ")
    brazilian = [job for job in jobs if job.startswith("brazilian_run:")]
    others = [job for job in jobs if job.startswith(("uniaxial_compression_run:", "stretching_run:"))]
    assert brazilian and others, proc.stdout[-3000:]
    for job in brazilian:
        assert "\n    threads: 2\n" in job and "yade -n -j2 -x yade_scripts/brazilian.py" in job, job[:3000]
        assert "slurm_extra=--signal=TERM@120" in job
    for job in others:
        assert "\n    threads: " not in job and " -j1 -x " in job   # Snakemake prints threads above 1 only


def test_the_apptainer_profile_is_the_slurm_profile_plus_apptainer():
    """profiles/slurm-apptainer is a copy (Snakemake 9 profiles do not inherit): it may differ only by its two keys."""
    import os
    import yaml
    slurm = yaml.safe_load(open(os.path.join(ROOT, "profiles", "slurm", "config.yaml")))
    apptainer = yaml.safe_load(open(os.path.join(ROOT, "profiles", "slurm-apptainer", "config.yaml")))
    assert apptainer.pop("software-deployment-method") == "apptainer" and "apptainer-args" in apptainer
    apptainer.pop("apptainer-args")
    assert apptainer == slurm
