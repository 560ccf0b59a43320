"""Checkpoint and resume (dem.checkpoint.Checkpoint) on a real compression run, against an uninterrupted run.

The uninterrupted run is the smoke study's own record of the longest compression set (`smoke_results`,
checkpointing off). The same run, with the same params and packing and a checkpoint every 0.3 s of
wall time, is (1) killed with SIGKILL after a few checkpoints, (2) resumed and stopped with SIGTERM
(which saves one last checkpoint within a step of the signal, mostly inside a chunk, and exits 143 without a
record), (3) resumed to the end.

Tolerance: the same rows at the same steps and times, the same intact-bond count in every row, and
every other series within 1e-6 of its largest magnitude (resuming changes only the order of floating-
point sums; measured here: 0 to 8e-10).
"""
import glob
import json
import os
import re
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import ROOT, YADE

pytestmark = [pytest.mark.engine, pytest.mark.workflow]

SCRIPT = "yade_scripts/uniaxial_compression.py"
EVERY_MINUTES = 0.005  # a checkpoint every 0.3 s of wall time
TOLERANCE = 1e-6


def _series(path):
    with h5py.File(path, "r") as f:
        return {k: f["series"][k][()] for k in f["series"]}, dict(f.attrs)


def _start(packing, params, out):
    if YADE is None:
        pytest.fail("yade is not installed: run `make test`, which installs it")
    return subprocess.Popen([YADE, "-n", "-j1", "-x", SCRIPT, "--packing", packing, "--params", params,
                             "--out", out, "--checkpoint-minutes", str(EVERY_MINUTES)],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def _run_until_checkpoint(proc, min_step, sig, transcript):
    """Read the run's log until a checkpoint at step >= min_step, then send `sig`; return that step."""
    for line in proc.stdout:
        transcript.append(line)
        m = re.search(r"checkpoint at step (\d+)", line)
        if m and int(m.group(1)) >= min_step:
            os.kill(proc.pid, sig)
            return int(m.group(1))
    raise AssertionError("the run ended before a checkpoint at step >= %d:\n%s" % (min_step, "".join(transcript[-30:])))


def test_killed_run_resumes_to_the_uninterrupted_record(smoke_results, tmp_path):
    records = sorted(glob.glob(str(smoke_results / "runs" / "uniaxial_compression" / "*.h5")))
    assert records, f"no compression records under {smoke_results}"
    reference_path = max(records, key=lambda p: _series(p)[1]["steps"])
    reference, attrs = _series(reference_path)
    assert attrs["status"] == "ok"
    steps = int(attrs["steps"])
    params, packing = attrs["params"], attrs["packing_file"]
    if not isinstance(params, str):
        params = json.dumps(params)
    out = str(tmp_path / "resumed.h5")
    checkpoint = out + ".checkpoint"
    log = []
    started = time.time()

    # 1. SIGKILL a quarter of the way: no record, the checkpoint stays
    proc = _start(packing, params, out)
    killed_at = _run_until_checkpoint(proc, steps // 4, signal.SIGKILL, log)
    assert proc.wait(timeout=60) == -signal.SIGKILL
    assert not os.path.exists(out), "a killed run wrote its record"
    assert os.path.exists(checkpoint)

    # 2. resume, then SIGTERM half way: one last checkpoint, exit 128 + 15, still no record
    proc = _start(packing, params, out)
    second = _run_until_checkpoint(proc, steps // 2, signal.SIGTERM, log)
    rest, _ = proc.communicate(timeout=120)
    log.append(rest)
    assert proc.returncode == 128 + signal.SIGTERM, "".join(log[-20:])
    assert f"resumed from the checkpoint of step {killed_at} " in "".join(log)
    signalled = int(re.search(r"signal 15 at step (\d+): saving a checkpoint after this step", rest).group(1))
    last = int(re.findall(r"checkpoint at step (\d+)", rest)[-1])
    # the save starts at once, not at the end of the chunk (a chunk of a study-size run outlasts Slurm's KillWait)
    assert signalled <= last <= signalled + 1, (signalled, last)
    assert not os.path.exists(out), "a run stopped by SIGTERM wrote its record"

    # 3. resume to the end: the record, and the checkpoint gone
    proc = subprocess.run([YADE, "-n", "-j1", "-x", SCRIPT, "--packing", packing, "--params", params, "--out", out,
                           "--checkpoint-minutes", str(EVERY_MINUTES)], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert f"resumed from the checkpoint of step {last} " in proc.stdout
    assert not os.path.exists(checkpoint) and not glob.glob(checkpoint + "*")
    print(f"resume test: killed at step {killed_at}, SIGTERM at {last}, {steps} steps; "
          f"{time.time() - started:.0f} s")

    resumed, resumed_attrs = _series(out)
    assert resumed_attrs["resumed_from_step"] == last and resumed_attrs["steps"] == steps
    assert resumed_attrs["stop_reason"] == attrs["stop_reason"]
    # the record tells how it was made: three attempts, the second stopped by SIGTERM where its checkpoint was saved
    attempts = json.loads(resumed_attrs["attempts"])
    assert [a["from_step"] for a in attempts] == [0, killed_at, last], attempts
    assert "signal" not in attempts[0] and attempts[0]["checkpoint_step"] == killed_at
    assert attempts[1]["signal"] == signal.SIGTERM and attempts[1]["signal_step"] == signalled
    assert attempts[1]["checkpoint_step"] == last and attempts[2]["to_step"] == steps
    assert_same_record(resumed, reference)


def assert_same_record(resumed, reference):
    """The same rows at the same steps and times, the same intact bonds, every other series within TOLERANCE of its
    largest magnitude."""
    assert sorted(resumed) == sorted(reference)
    for counted in ("step", "time", "bonds_intact", "bonds_broken"):
        if counted in reference:
            np.testing.assert_array_equal(resumed[counted], reference[counted], err_msg=counted)
    worst = {}
    for name, ref in reference.items():
        scale = np.max(np.abs(ref))
        worst[name] = float(np.max(np.abs(resumed[name] - ref)) / scale) if scale > 0 else 0.0
    print("largest difference / largest magnitude per series:", {k: f"{v:.1e}" for k, v in worst.items()})
    assert max(worst.values()) <= TOLERANCE, worst


def test_checkpoint_of_another_run_is_ignored(smoke_results, tmp_path):
    """A checkpoint whose params differ is not resumed from: the run starts at step 0 and ends normally."""
    records = sorted(glob.glob(str(smoke_results / "runs" / "uniaxial_compression" / "*.h5")))
    reference_path = min(records, key=lambda p: _series(p)[1]["steps"])
    reference, attrs = _series(reference_path)
    params = attrs["params"] if isinstance(attrs["params"], str) else json.dumps(attrs["params"])
    other = json.loads(params)
    other["max_steps"] = int(other["max_steps"]) + 1  # another run, same physics up to the end
    out = str(tmp_path / "fresh.h5")
    proc = _start(attrs["packing_file"], json.dumps(other), out)
    log = []
    _run_until_checkpoint(proc, 1, signal.SIGKILL, log)
    proc.wait(timeout=60)
    assert os.path.exists(out + ".checkpoint")
    done = subprocess.run([YADE, "-n", "-j1", "-x", SCRIPT, "--packing", attrs["packing_file"], "--params", params,
                           "--out", out, "--checkpoint-minutes", str(EVERY_MINUTES)], cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:]
    assert "is from another run" in done.stdout and "resumed from" not in done.stdout
    fresh, fresh_attrs = _series(out)
    assert fresh_attrs["resumed_from_step"] == 0
    np.testing.assert_array_equal(fresh["bonds_intact"], reference["bonds_intact"])
    np.testing.assert_allclose(fresh["stress_axial"], reference["stress_axial"], rtol=0, atol=0)


def test_a_checkpoint_that_cannot_be_written_does_not_stop_the_run(smoke_results, tmp_path):
    """A checkpoint write that fails (here: its files lead to /dev/full, as on a full disk or over a quota) is logged
    and the run goes on to its record, the same as the uninterrupted one. Before, O.save to <out>.checkpoint.save
    .yade.gz spun for ever in boost.iostreams' gzip close() on a failed write (100 % CPU, no exit on SIGTERM): the
    symlinks below make that old path fail too, so the old code times out here."""
    records = sorted(glob.glob(str(smoke_results / "runs" / "uniaxial_compression" / "*.h5")))
    reference_path = min(records, key=lambda p: _series(p)[1]["steps"])
    reference, attrs = _series(reference_path)
    params = attrs["params"] if isinstance(attrs["params"], str) else json.dumps(attrs["params"])
    out = str(tmp_path / "full_disk.h5")
    for name in (".checkpoint.tmp", ".checkpoint.save.yade.gz"):
        os.symlink("/dev/full", out + name)
    done = subprocess.run([YADE, "-n", "-j1", "-x", SCRIPT, "--packing", attrs["packing_file"], "--params", params,
                           "--out", out, "--checkpoint-minutes", str(EVERY_MINUTES)], cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:]
    assert re.search(r"checkpoint at step \d+ not written \(.*No space left on device", done.stdout), done.stdout[-3000:]
    ran, _ = _series(out)
    np.testing.assert_array_equal(ran["bonds_intact"], reference["bonds_intact"])
    np.testing.assert_allclose(ran["stress_axial"], reference["stress_axial"], rtol=0, atol=0)
