"""A study-size run cut by Slurm's time limit resumes from its checkpoint and ends with an uncut run's record.

The Brazilian disc g200 at the study's radii (config/checks/slurm_checkpoint.yaml: 21,469 particles, the size at
which the old .yade.gz save never finished) in 3-minute Slurm jobs through `--profile profiles/slurm`: each job gets
Slurm's SIGTERM before its time limit (`--signal`, plan/config.py), the run saves a checkpoint within a step of the
signal and exits, Snakemake resubmits it (the rule's retries) and the next job resumes. The record must say so
(attempts, one per Slurm job of the run, each cut one stopped by signal 15 with its checkpoint one step later at
most, each next one starting there), and the rows must be those of the same run made in one go without checkpoints
(same steps, times and broken bonds; every other series within 1e-6 of its largest magnitude, as
tests/test_resume.py).

About 12 minutes (GenGeo packing 40 s, the cut run about 6 minutes, the uncut one about 4): marked `study_size`,
left out of `make test`; `make slurm-checkpoint-test` runs it (docs/cluster.md has its measured time).
"""
import json
import re
import subprocess
import time

import pytest

from conftest import ROOT, YADE, snakemake
from test_resume import assert_same_record, _series
from test_slurm_profile import _job_state, slurm_cluster  # noqa: F401  (the module's cluster fixture)

pytestmark = [pytest.mark.engine, pytest.mark.workflow, pytest.mark.slurm, pytest.mark.study_size]
CONFIGS = ["config/config.yaml", "config/paper.yaml", "config/checks/slurm_checkpoint.yaml"]


def test_study_size_run_cut_by_time_limits_resumes_to_the_uncut_record(slurm_cluster, tmp_path):  # noqa: F811
    results = tmp_path / "results"
    record = results / "runs" / "brazilian" / "brazilian_g200.h5"
    started = time.time()
    proc = snakemake("--profile", "profiles/slurm", "--configfile", *CONFIGS, "--config", f"results_dir={results}",
                     "--slurm-logdir", str(tmp_path / "slurm_logs"), "--slurm-init-seconds-before-status-checks", "3",
                     str(record), timeout=3600)
    print(f"through Slurm: {time.time() - started:.0f} s")
    submitted = re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", proc.stdout)
    states = {slurm_id: _job_state(slurm_id) for _, slurm_id in submitted}
    print("Slurm jobs:", states)
    # cut ones: FAILED (exit 143 after the early SIGTERM's checkpoint) or TIMEOUT (cut at the limit itself)
    assert {"FAILED", "TIMEOUT"} & set(states.values()), (states, proc.stdout[-3000:])
    assert list(states.values())[-1] == "COMPLETED", states

    resumed, attrs = _series(str(record))
    attempts = json.loads(attrs["attempts"])
    print("attempts:", attempts)
    assert len(attempts) >= 2 and attrs["resumed_from_step"] > 0, attempts
    cut = [a for a in attempts[:-1] if "signal" in a]
    assert cut, f"no attempt saved on Slurm's signal: {attempts}"
    for a in cut:
        assert a["signal"] == 15 and a["signal_step"] <= a["checkpoint_step"] <= a["signal_step"] + 1, a
    for before, after in zip(attempts, attempts[1:]):
        assert after["from_step"] == before["checkpoint_step"], attempts
    # one attempt per Slurm job of the run: no job's work was thrown away (a finished record deleted, a rerun from 0)
    run_jobs = re.findall(r"submitted with SLURM jobid (\d+) \(log: [^)]*rule_brazilian_run", proc.stdout)
    assert len(run_jobs) == len(attempts) and attempts[0]["from_step"] == 0, (run_jobs, attempts)

    uncut = tmp_path / "uncut.h5"
    started = time.time()
    run = subprocess.run([YADE, "-n", "-j1", "-x", "yade_scripts/brazilian.py", "--packing", attrs["packing_file"],
                          "--params", attrs["params"], "--out", str(uncut), "--checkpoint-minutes", "0"],
                         cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=3600)
    assert run.returncode == 0, run.stdout[-3000:]
    print(f"uncut run: {time.time() - started:.0f} s")
    reference, reference_attrs = _series(str(uncut))
    assert attrs["stop_reason"] == reference_attrs["stop_reason"] and attrs["steps"] == reference_attrs["steps"]
    assert_same_record(resumed, reference)
