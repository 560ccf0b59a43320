"""ESyS-Particle 2.3.5 beside YADE (issue 12): its BrittleBeam bond, its error handling, the engine comparison.

The real esysparticle (Debian's esys-particle) runs every ESyS scene here, under a timeout: a hung MPI job
fails the test instead of blocking the suite.
"""
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ROOT, snakemake

sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
from dem.beam_law import beam_properties  # noqa: E402  (plain Python: Eq. 19)
from dem.breakage import esys_thresholds  # noqa: E402  (plain Python: ESyS's thresholds)

ESYS = shutil.which("esysparticle")


def esys(script, *args, workers=1, timeout=120, cwd=None):
    """mpirun ... -np workers+1 esysparticle script args; the CompletedProcess (stdout+stderr).

    On timeout the whole process group is killed: killing mpirun alone leaves its ESyS workers running."""
    if ESYS is None or shutil.which("mpirun") is None:
        pytest.fail("esysparticle/mpirun not installed: run `make test`, which installs esys-particle")
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(workers + 1), ESYS, script, *map(str, args)]
    proc = subprocess.Popen(cmd, cwd=cwd or ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out)


def test_brittle_beam_bond_in_pure_tension(tmp_path):
    """Eq. 19's kn = E A/L within 1 %, and the break at Fn0 = C A/tan(phi) (tan 0.5: twice C A)."""
    E, C, tan, r1, r2 = 1.0e5, 100.0, 0.5, 1.0, 0.5
    beam = beam_properties(E, 0.25, r1, r2)
    fn0 = esys_thresholds(C, tan, r1 + r2)["Fn0"]
    assert fn0 == pytest.approx(2.0 * C * beam["A"])  # tan(phi) = 0.5 makes Fn0 distinct from C A
    dx = fn0 / beam["kn"] / 1000.0  # the break comes after ~1,000 steps of 0.1 % of Fn0
    proc = esys("tests/esys/bond_pull.py", tmp_path, E, C, tan, r1, r2, dx, 1200, timeout=60)
    assert proc.returncode == 0, proc.stdout[-3000:]
    force = np.linalg.norm(np.loadtxt(tmp_path / "force.dat", ndmin=2), axis=1)
    count = np.loadtxt(tmp_path / "count.dat", ndmin=1)
    intact = np.nonzero(count > 0.5)[0]
    assert 0 < len(intact) < len(count), "the bond never broke, or broke at once"
    assert np.all(count[intact[-1] + 1:] == 0), "a broken bond came back"
    # stiffness: slope of force against imposed displacement (row index x dx) while intact and clearly loaded
    loaded = intact[(force[intact] > 0.05 * fn0) & (force[intact] < 0.9 * fn0)]
    slope = np.polyfit(loaded * dx, force[loaded], 1)[0]
    assert slope == pytest.approx(beam["kn"], rel=0.01)
    # break: the largest force the bond carried is Fn0, within one displacement increment (0.1 %)
    assert force[intact].max() == pytest.approx(fn0, rel=0.01)
    assert force[intact].max() <= fn0 + 1.5 * beam["kn"] * dx


def test_error_in_esys_scene_exits_nonzero_within_seconds():
    """A Python error in the master after the workers stepped ends the job with a non-zero code (no hang)."""
    start = time.time()
    proc = esys("tests/esys/raises.py", timeout=60)
    assert proc.returncode != 0
    assert "deliberate error" in proc.stdout
    assert time.time() - start < 20, f"took {time.time() - start:.1f} s"


def test_esys_compression_scene_refuses_missing_packing(tmp_path):
    """The compression scene's error before LsmMpi() also exits non-zero at once."""
    start = time.time()
    proc = esys("esys_scripts/uniaxial_compression.py", "--packing", tmp_path / "none.h5", "--params", "{}",
                "--out", tmp_path / "r.h5", timeout=60)
    assert proc.returncode != 0 and not (tmp_path / "r.h5").exists()
    assert time.time() - start < 20


def test_smoke_engine_comparison(tmp_path):
    """`snakemake engine_comparison` on the smoke cylinder: an ESyS record that analysis/uniaxial.py reads
    unchanged, beside the YADE run of the same case, in one table with the study's numbers."""
    sys.path.insert(0, ROOT)
    from analysis import uniaxial
    from analysis.records import read_record
    import pandas as pd

    results = tmp_path / "results"
    start = time.time()
    snakemake("engine_comparison", "--profile", "profiles/default", "--cores", "2", "--configfile",
              "config/smoke.yaml", "--config", f"results_dir={results}", timeout=300)
    elapsed = time.time() - start
    esys_record = results / "runs" / "esys" / "uniaxial_compression" / "uniaxial_cylinder" / "d2260_t07.h5"
    record = read_record(str(esys_record))
    assert record.attrs["engine"] == "esys-particle" and record.attrs["engine_version"].startswith("2.3.5")
    assert record.attrs["status"] == "ok" and record.attrs["stop_reason"].startswith("failure")
    for name in record.attrs["series_not_given"]:
        assert record.series[name].isna().all()
    assert record.series.bonds_intact.iloc[0] == record.attrs["bonds_initial"]
    result = uniaxial.analyse(str(esys_record))
    assert np.isfinite(result["macro_young_Pa"]) and result["broke"]
    table = pd.read_csv(results / "tables" / "engine_comparison.csv")
    value = lambda quantity, column: float(table[table.quantity == quantity].iloc[0][column])  # noqa: E731
    young = "macro E / micro E"
    assert np.isfinite(value(young, "esys")) and np.isfinite(value(young, "yade"))
    assert value(young, "study") == pytest.approx(4.93)
    tutorial = "macro E / micro E, stress (F_bottom - F_top)/A (ESyS tutorial)"
    assert value(tutorial, "esys") == pytest.approx(2.0 * value(young, "esys"), rel=1e-6)  # sum = twice the mean
    assert table[table.quantity == "broke"].iloc[0].esys in (True, "True")
    assert elapsed < 120, f"smoke engine comparison took {elapsed:.0f} s"
