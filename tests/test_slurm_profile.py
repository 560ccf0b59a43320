"""The smoke study through `--profile profiles/slurm` on a real single-node Slurm (cluster/slurm_up.sh).

Checks that every job went through Slurm (job ids from the plugin's job logs, each job COMPLETED in
squeue or, failing that, in the slurmctld log) and that every table is identical in content to the local run
of the same config (`smoke_results`): every cell the same string, except the columns that time the run
itself (RUN_COST_COLUMNS: wall_seconds, cpu_s, packing_seconds). The cluster is brought up here and down again, also on failure;
a cluster that was already up before the test is left running.

Skipped only where the daemons cannot run: not root, or neither the packages nor apt-get.
"""
import os
import re
import shutil
import subprocess
import time

import pytest

from conftest import ROOT, snakemake

pytestmark = [pytest.mark.engine, pytest.mark.workflow, pytest.mark.slurm]

UP = os.path.join(ROOT, "cluster", "slurm_up.sh")
DOWN = os.path.join(ROOT, "cluster", "slurm_down.sh")
STATE_DIR = "/run/slurm-single-node"
PIDS = os.path.join(STATE_DIR, "pids")


def _recorded_daemons_alive():
    """True if slurm_up.sh recorded daemons that still run (somebody brought the cluster up before us)."""
    if not os.path.exists(PIDS):
        return False
    for line in open(PIDS):
        name, pid = line.split()
        try:
            if open(f"/proc/{pid}/comm").read().strip() == name:
                return True
        except OSError:
            pass
    return False


@pytest.fixture(scope="module")
def slurm_cluster():
    if os.geteuid() != 0:
        pytest.skip("needs root to install slurm-wlm/munge and start munged, slurmctld and slurmd")
    have_packages = all(shutil.which(p) for p in ("slurmctld", "slurmd", "munged", "sbatch"))
    if not have_packages and shutil.which("apt-get") is None:
        pytest.skip("slurm-wlm and munge are not installed and there is no apt-get to install them")
    already_up = _recorded_daemons_alive()
    started = time.time()
    up = subprocess.run(["bash", UP], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    try:
        assert up.returncode == 0, f"cluster/slurm_up.sh failed:\n{up.stdout}"
        print(f"slurm_up.sh: {time.time() - started:.1f} s\n{up.stdout}")
        yield
    finally:
        if not already_up:
            down = subprocess.run(["bash", DOWN], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                  timeout=120)
            print(down.stdout)
            assert not _recorded_daemons_alive(), f"slurm_down.sh left daemons running:\n{down.stdout}"


def _job_state(job_id):
    """Final state of a Slurm job: squeue (kept MinJobAge after the end), else the slurmctld log."""
    proc = subprocess.run(["squeue", "--states=all", "--noheader", "-j", job_id, "-o", "%T"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=30)
    state = proc.stdout.strip()
    if proc.returncode == 0 and state:
        return state
    log = open(os.path.join(STATE_DIR, "slurmctld.log")).read()
    if re.search(rf"_job_complete: JobId={job_id} WEXITSTATUS 0\b", log):
        return "COMPLETED"
    return f"unknown (squeue: {proc.stdout.strip()!r})"


# Columns that time the run rather than give its result (wall clock, CPU time of a job): left out of the
# comparison. Everything else must be the same string in both runs.
RUN_COST_COLUMNS = {"wall_seconds", "cpu_s", "cpu_seconds", "packing_seconds"}


def _table(path):
    """A table file as (header, rows) of strings, without RUN_COST_COLUMNS; other files as bytes."""
    text = path.read_text() if path.suffix in (".csv", ".md") else None
    if text is None:
        return path.read_bytes()
    if path.suffix == ".csv":
        import csv
        rows = list(csv.reader(text.splitlines()))
    else:  # Markdown pipe table (pandas.to_markdown): header, alignment row, data rows
        rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in text.splitlines() if line.strip()]
        rows = [rows[0]] + rows[2:] if len(rows) > 1 else rows
    if not rows:
        return rows
    keep = [j for j, name in enumerate(rows[0]) if name not in RUN_COST_COLUMNS]
    return [[row[j] for j in keep if j < len(row)] for row in rows]


def _files(directory):
    return sorted(os.path.relpath(os.path.join(d, f), directory)
                  for d, _, names in os.walk(directory) for f in names)


def test_smoke_study_through_slurm(slurm_cluster, smoke_results, tmp_path):
    results = tmp_path / "results"
    logdir = tmp_path / "slurm_logs"
    started = time.time()
    # The first status check comes 3 s after submission here (profile: 20 s), so the test stays short;
    # 3 x 3 s stays below MinJobAge, so the plugin keeps squeue as the status command.
    proc = snakemake("--profile", "profiles/slurm", "--configfile", "config/smoke.yaml",
                     "--config", f"results_dir={results}", "--slurm-logdir", str(logdir),
                     "--slurm-init-seconds-before-status-checks", "3", timeout=1500)
    elapsed = time.time() - started
    print(f"smoke study through Slurm: {elapsed:.0f} s")

    # every job Snakemake ran went to Slurm: one job log per submitted job, named <jobid>.log
    submitted = dict(re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", proc.stdout))
    finished = re.findall(r"Finished jobid: (\d+) \(Rule: (\w+)\)", proc.stdout)
    local = set(re.findall(r"^localrule \w+:\n(?:    .*\n)*?    jobid: (\d+)", proc.stdout, re.M))  # localrules, `all`
    remote = [(job, rule) for job, rule in finished if job not in local]
    assert remote, proc.stdout[-3000:]
    assert {job for job, _ in remote} == set(submitted), (
        f"jobs that ran without Slurm: {sorted(set(j for j, _ in remote) - set(submitted))}")
    logs = {os.path.basename(p)[:-len(".log")]: p for p in _files(logdir) if p.endswith(".log")}
    assert set(logs) == set(submitted.values()), (logs, submitted)
    for job_id, path in logs.items():
        text = open(os.path.join(logdir, path)).read()
        assert "--executor slurm-jobstep" in text and "Finished jobid" in text, (path, text[-2000:])
        assert _job_state(job_id) == "COMPLETED", (job_id, _job_state(job_id), text[-2000:])
    assert any("uniaxial_compression_run" in p for p in logs.values())

    # the tables: the same files as the local run, each identical in content
    local_tables, slurm_tables = smoke_results / "tables", results / "tables"
    names = _files(local_tables)
    assert names, f"the local smoke run produced no tables under {local_tables}"
    assert _files(slurm_tables) == names
    for name in names:
        assert _table(slurm_tables / name) == _table(local_tables / name), name
    assert _files(results / "figures") == _files(smoke_results / "figures")


def test_esys_run_through_slurm(slurm_cluster, tmp_path):
    """An ESyS-Particle job (the smoke plate, model G) submitted through the Slurm profile: mpirun inside a Slurm
    job step, started by esys_scripts/launch.py, completes and writes its record on one core of its own."""
    import h5py
    results = tmp_path / "results"
    record = results / "runs" / "esys" / "stretching" / "G_v1.h5"
    proc = snakemake("--profile", "profiles/slurm", "--configfile", "config/smoke.yaml",
                     "--config", f"results_dir={results}", "--slurm-logdir", str(tmp_path / "slurm_logs"),
                     "--slurm-init-seconds-before-status-checks", "3", str(record), timeout=900)
    submitted = dict(re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", proc.stdout))
    assert len(submitted) == 2, proc.stdout[-3000:]  # the packing and the ESyS run
    for job_id in submitted.values():
        assert _job_state(job_id) == "COMPLETED", (job_id, _job_state(job_id))
    with h5py.File(record) as f:
        attrs = dict(f.attrs)
    assert attrs["engine"] == "esys-particle" and attrs["status"] == "ok", attrs.get("stop_reason")
    assert len(attrs["cores"].split(",")) == 1, attrs["cores"]
    assert "launch: cores [" in open(results / "logs" / "esys" / "stretching" / "G_v1.log").read()
