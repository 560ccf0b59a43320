"""Shared fixtures: the real YADE and a once-per-session run of the smoke workflow.

Physics tests run the real YADE (Debian's `yade`) on tiny scenes; nothing of the engine is mocked.
"""
import json
import os
import shutil
import subprocess
import sys

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SNAKEMAKE = os.path.join(os.path.dirname(sys.executable), "snakemake")
YADE = shutil.which("yade")


def default_config(**section_changes):
    """config/config.yaml as a dict, each `section={key: value, ...}` merged into that section."""
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        config = yaml.safe_load(f)
    for section, changes in section_changes.items():
        config[section].update(changes)
    return config


def run_yade(script, *args, cwd=None, timeout=600):
    """Run `yade -n -j1 -x script args...`; returns the CompletedProcess (stdout+stderr in .stdout)."""
    if YADE is None:
        pytest.fail("yade is not installed: run `make test`, which installs it")
    return subprocess.run([YADE, "-n", "-j1", "-x", script, *map(str, args)], cwd=cwd or ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)


def run_yade_json(script, *args, **kw):
    """Run a YADE test script that prints one line `RESULT <json>`; return the parsed JSON."""
    proc = run_yade(script, *args, **kw)
    for line in proc.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[len("RESULT "):])
    raise AssertionError(f"no RESULT line from {script} (exit {proc.returncode}):\n{proc.stdout[-3000:]}")


def snakemake(*args, cwd=ROOT, timeout=1800, check=True):
    """Run the workflow's Snakemake (the venv's) with the given arguments."""
    proc = subprocess.run([SNAKEMAKE, *args], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{proc.stdout[-5000:]}")
    return proc


@pytest.fixture(scope="session")
def smoke_results(tmp_path_factory):
    """Run the smoke study (config/smoke.yaml, every implemented scene) once; return its results dir."""
    results = tmp_path_factory.mktemp("smoke") / "results"
    snakemake("--profile", "profiles/default", "--cores", "2", "--configfile", "config/smoke.yaml",
              "--config", f"results_dir={results}")
    return results
