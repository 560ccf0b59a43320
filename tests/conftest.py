"""Shared fixtures: the real YADE and a once-per-session run of the smoke workflow.

Physics tests run the real YADE (Debian's `yade`) on tiny scenes; nothing of the engine is mocked.

Markers (pytest.ini): a test that runs an engine (YADE, ESyS-Particle, the GenGeo packer) is marked `engine`, one that
runs Snakemake `workflow`, one that needs the real Slurm `slurm`; `make test-fast` runs the tests with none of them.
A test without the marker that starts such a program fails, saying which marker it lacks (the check below), so the
fast selection cannot silently come to need YADE or Snakemake again.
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

# marker -> what on a command line says the marker is needed: a program's name, or a script or module among its words
NEEDS = {
    "engine": {"programs": ("yade", "esysparticle", "mpirun"), "words": ("gengeo_packing.py", "esys_scripts/launch.py")},
    "workflow": {"programs": ("snakemake",), "words": ("snakemake",)},
    "slurm": {"programs": ("sbatch", "squeue", "slurmctld", "slurmd", "munged"), "words": ("slurm_up.sh",)},
}
RUNNING = []  # the test item being set up, run or torn down (one at a time)


def missing_marker(argv, markers):
    """The marker a command line needs that `markers` lacks, or None."""
    words = [str(a) for a in ([argv] if isinstance(argv, (str, bytes, os.PathLike)) else argv)]
    words = words[0].split() if len(words) == 1 else words
    program = os.path.basename(words[0]) if words else ""
    for marker, need in NEEDS.items():
        if marker in markers:
            continue
        if program.startswith(need["programs"]) or any(w.endswith(need["words"]) for w in words[1:]):
            return marker
    return None


class MarkedPopen(subprocess.Popen):
    """subprocess.Popen that refuses, in a test without the marker, a program the marker stands for."""

    def __init__(self, args, *rest, **kw):
        if RUNNING:
            item = RUNNING[-1]
            marker = missing_marker(args, {m.name for m in item.iter_markers()})
            if marker:
                pytest.fail(f"{item.nodeid} starts {args if isinstance(args, str) else ' '.join(map(str, args))[:200]} "
                            f"but is not marked `{marker}` (pytest.ini): add it to the test or its module's pytestmark",
                            pytrace=False)
        super().__init__(args, *rest, **kw)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """The item's fixtures and body start programs through MarkedPopen (module and session fixtures too: they are set
    up within the first test that asks for them)."""
    RUNNING.append(item)
    real, subprocess.Popen = subprocess.Popen, MarkedPopen
    try:
        yield
    finally:
        subprocess.Popen = real
        RUNNING.pop()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """A test on the smoke study's results is marked both engine and workflow: it fails before the smoke run otherwise."""
    if "smoke_results" in getattr(item, "fixturenames", ()):
        lacking = [m for m in ("engine", "workflow") if item.get_closest_marker(m) is None]
        if lacking:
            pytest.fail(f"{item.nodeid} uses smoke_results (Snakemake running YADE) but is not marked "
                        f"{' and '.join(lacking)} (pytest.ini)", pytrace=False)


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
