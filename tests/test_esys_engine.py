"""ESyS-Particle 2.3.5 beside YADE: its BrittleBeam bond, its error handling, the engine comparison.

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

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

ESYS = shutil.which("esysparticle")
LAUNCH = os.path.join(ROOT, "esys_scripts", "launch.py")


def esys(script, *args, workers=1, timeout=120, cwd=None):
    """esys_scripts/launch.py --workers W script args (mpirun -np W+1 esysparticle ...); the CompletedProcess.

    The launcher kills the run's process group after `timeout` s; the test's own time-out (a minute later) is the
    backstop should the launcher itself hang."""
    if ESYS is None or shutil.which("mpirun") is None:
        pytest.fail("esysparticle/mpirun not installed: run `make test`, which installs esys-particle")
    cmd = [sys.executable, LAUNCH, "--workers", str(workers), "--timeout-minutes", str(timeout / 60), script,
           *map(str, args)]
    proc = subprocess.Popen(cmd, cwd=cwd or ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout + 60)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out)


@pytest.mark.engine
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


@pytest.mark.engine
def test_error_in_esys_scene_exits_nonzero_within_seconds():
    """A Python error in the master after the workers stepped ends the job with a non-zero code (no hang)."""
    start = time.time()
    proc = esys("tests/esys/misbehaves.py", "raise", timeout=60)
    assert proc.returncode != 0
    assert "deliberate error" in proc.stdout
    assert time.time() - start < 20, f"took {time.time() - start:.1f} s"


@pytest.mark.engine
def test_esys_compression_scene_refuses_missing_packing(tmp_path):
    """The compression scene's error before LsmMpi() also exits non-zero at once."""
    start = time.time()
    proc = esys("esys_scripts/uniaxial_compression.py", "--packing", tmp_path / "none.h5", "--params", "{}",
                "--out", tmp_path / "r.h5", timeout=60)
    assert proc.returncode != 0 and not (tmp_path / "r.h5").exists()
    assert time.time() - start < 20


@pytest.mark.engine
def test_launcher_ends_a_hung_esys_run_whole():
    """A master that never ends is killed at the launcher's time-out with exit 124, its ranks with it."""
    start = time.time()
    proc = esys("tests/esys/misbehaves.py", "hang", timeout=6)
    assert proc.returncode == 124, proc.stdout[-2000:]
    assert "now hanging" in proc.stdout and time.time() - start < 60
    left = subprocess.run(["pgrep", "-f", "tests/esys/misbehaves.py hang"], stdout=subprocess.PIPE, text=True).stdout
    assert left.strip() == "", f"ESyS ranks left running: {left}"


@pytest.mark.engine
def test_killed_launcher_takes_its_esys_run_with_it():
    """A launcher killed by SIGKILL (no chance to clean up) still ends its MPI run: mpirun gets SIGTERM on its
    parent's death and ends the ranks."""
    proc = subprocess.Popen([sys.executable, LAUNCH, "--workers", "1", "--timeout-minutes", "5",
                             "tests/esys/misbehaves.py", "hang"], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    for line in proc.stdout:
        if "now hanging" in line:
            break
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline, left = time.time() + 30, "?"
    while time.time() < deadline:
        left = subprocess.run(["pgrep", "-f", "tests/esys/misbehaves.py hang"], stdout=subprocess.PIPE,
                              text=True).stdout.strip()
        if not left:
            break
        time.sleep(0.5)
    assert left == "", f"ESyS ranks left running after the launcher was killed: {left}"


def test_launches_take_distinct_cores(tmp_path):
    """Two runs at once hold different cores; a third, with none free, waits until one is released."""
    sys.path.insert(0, os.path.join(ROOT, "esys_scripts"))
    import launch
    allowed = sorted(os.sched_getaffinity(0))
    if len(allowed) < 2:
        pytest.skip("needs two cores in the affinity set")
    first, first_locks = launch.take_cores(1, str(tmp_path))
    rest, rest_locks = launch.take_cores(len(allowed) - 1, str(tmp_path))
    assert set(first).isdisjoint(rest) and sorted(first + rest) == allowed
    import threading
    got = {}
    waiter = threading.Thread(target=lambda: got.update(cores=launch.take_cores(1, str(tmp_path), 0.05)))
    waiter.start()
    waiter.join(0.5)
    assert waiter.is_alive(), "a launch took a core that another run holds"
    for lock in first_locks:
        lock.close()
    waiter.join(5)
    assert got["cores"][0] == first
    for lock in rest_locks + got["cores"][1]:
        lock.close()


@pytest.fixture(scope="module")
def smoke_engine(tmp_path_factory):
    """`snakemake engine_comparison` on the smoke packings (config/smoke.yaml: compression d2260_t07 on the smoke
    cylinder, the Brazilian disc g333, stretching model G at 1 and 50 mm/s), ESyS and YADE; (results, seconds)."""
    results = tmp_path_factory.mktemp("engine") / "results"
    start = time.time()
    snakemake("engine_comparison", "--profile", "profiles/default", "--cores", "2", "--configfile",
              "config/smoke.yaml", "--config", f"results_dir={results}", timeout=600)
    return results, time.time() - start


def _table(results):
    import pandas as pd
    return pd.read_csv(results / "tables" / "engine_comparison.csv")


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_engine_comparison(smoke_engine):
    """The compression case: an ESyS record that analysis/uniaxial.py reads unchanged, beside the YADE run of the
    same case, in one table with the study's numbers."""
    sys.path.insert(0, ROOT)
    from analysis import uniaxial
    from analysis.records import read_record

    results, elapsed = smoke_engine
    esys_record = results / "runs" / "esys" / "uniaxial_compression" / "uniaxial_cylinder" / "d2260_t07.h5"
    record = read_record(str(esys_record))
    assert record.attrs["engine"] == "esys-particle" and record.attrs["engine_version"].startswith("2.3.5")
    assert record.attrs["status"] == "ok" and record.attrs["stop_reason"].startswith("failure")
    for name in record.attrs["series_not_given"]:
        assert record.series[name].isna().all()
    assert record.series.bonds_intact.iloc[0] == record.attrs["bonds_initial"]
    result = uniaxial.analyse(str(esys_record))
    assert np.isfinite(result["macro_young_Pa"]) and result["broke"]
    table = _table(results)
    comp = table[table.set_id == "d2260_t07"]
    value = lambda quantity, column: float(comp[comp.quantity == quantity].iloc[0][column])  # noqa: E731
    young = "macro E / micro E"
    assert np.isfinite(value(young, "esys")) and np.isfinite(value(young, "yade"))
    assert value(young, "study") == pytest.approx(4.93)
    tutorial = "macro E / micro E, stress (F_bottom - F_top)/A (ESyS tutorial)"
    assert value(tutorial, "esys") == pytest.approx(2.0 * value(young, "esys"), rel=1e-6)  # sum = twice the mean
    assert comp[comp.quantity == "broke"].iloc[0].esys in (True, "True")
    # the energy shares of a broken sample, both engines, beside the study's Table 6
    shares = comp[comp.quantity.str.contains("energy share")]
    assert len(shares) == 6 and np.isfinite(shares.esys.astype(float)).all()
    assert shares[shares.quantity.str.startswith("normal")].study.astype(float).iloc[0] == pytest.approx(60.94)
    print(f"smoke engine comparison: {elapsed:.0f} s")


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_esys_brazilian(smoke_engine):
    """The ESyS disc's record reads through analysis/brazilian.py unchanged; before the first break the two
    plates carry the same load on average (quasi-static), and the disc splits: the load falls below the stop
    fraction of its peak after bonds broke, most breaks on the loading diameter."""
    sys.path.insert(0, ROOT)
    from analysis import brazilian
    from analysis.records import read_record

    results, _ = smoke_engine
    path = results / "runs" / "esys" / "brazilian" / "brazilian_g333.h5"
    record = read_record(str(path))
    assert record.attrs["engine"] == "esys-particle" and record.attrs["status"] == "ok"
    r = brazilian.analyse(str(path))
    assert r["Pmax_N"] > 0 and 0 < r["d_c_over_D"] < 0.1
    s = r["series"]
    assert s.bonds_broken.iloc[0] == 0 and (np.diff(s.bonds_broken) >= 0).all()
    elastic = s[(s.bonds_broken == 0) & (s.displacement > 0.25 * r["d_c_m"])]
    assert len(elastic) >= 5
    mean_upper, mean_lower = elastic.load.mean(), elastic.load_lower.mean()
    assert mean_lower == pytest.approx(mean_upper, rel=0.10), (mean_upper, mean_lower)
    assert record.attrs["stop_reason"].startswith("failure") and r["bonds_broken_final"] > 0
    assert r["breaks_in_band"] > brazilian.band_area_fraction(), r["breaks_in_band"]
    table = _table(results)
    disc = table[table.set_id == "brazilian"]
    assert set(disc.quantity) >= {"Pmax (N)", "d_c / D"}
    # YADE on the study's model beside ESyS, with ESyS's scatter over two GenGeo seeds (config/smoke.yaml: seed 2)
    assert set(table.yade_model) == {"esys"}
    pmax = disc[disc.quantity == "Pmax (N)"].iloc[0]
    esys_pmax = float(pmax.esys)   # the column holds the outcome rows' True/False too
    # the CSV keeps 4 significant digits: the range by 1e-3
    assert pmax.esys_seeds == 2 and pmax.esys_scatter > 0
    assert pmax.esys_seed_min * (1 - 1e-3) <= esys_pmax <= pmax.esys_seed_max * (1 + 1e-3)
    assert pmax.parity.startswith(("agree", "differ")), pmax.parity
    seed_record = read_record(str(results / "runs" / "esys" / "brazilian" / "brazilian_g333@s2.h5"))
    assert seed_record.params["seed"] == 2 and seed_record.attrs["particles"] != record.attrs["particles"]


@pytest.mark.engine
@pytest.mark.workflow
def test_smoke_esys_stretching(smoke_engine):
    """The ESyS plate's records read through analysis/stretching.py unchanged; the stress rises with strain
    (positive, linear slope) and the bonds break at the strength: no bond breaks before 90 % of the peak stress
    of the calibration pull; and ESyS's NRotBond plate gives YADE's modulus and strength (same bond law)."""
    sys.path.insert(0, ROOT)
    from analysis import stretching
    from analysis.records import read_record

    results, _ = smoke_engine
    for label in ("1", "50"):
        record = read_record(str(results / "runs" / "esys" / "stretching" / f"G_v{label}.h5"))
        assert record.attrs["engine"] == "esys-particle" and record.attrs["status"] == "ok"
        row = stretching.summary(record)
        assert row["bonds_broken"] > 0 and row["strength_Pa"] > 0
    calibration = read_record(str(results / "runs" / "esys" / "stretching" / "G_v1.h5"))
    s = calibration.series
    young, r2, _ = stretching.macro_young(s.strain, s.stress)
    assert young > 0 and r2 > 0.95
    peak = int(np.argmax(s.stress.values))
    first_break = int(np.argmax(s.bonds_intact_master.values < s.bonds_intact_master.values[0]))
    assert s.stress.values[first_break] >= 0.9 * s.stress.values[peak] or first_break >= peak
    table = _table(results)
    rows = table[table.set_id == "G at 1 mm/s"]
    for quantity in ("macro E / normalK (calibration pull)", "strength (MPa)"):
        row = rows[rows.quantity == quantity].iloc[0]
        assert float(row.esys_over_yade) == pytest.approx(1.0, abs=0.15), (quantity, row.esys, row.yade)


def test_markdown_names_each_list_of_laws_once():
    """The Markdown table keeps every row and number of the CSV, shortens the verdicts and gives each list of
    differing laws once, as a numbered note the rows point to."""
    import pandas as pd
    sys.path.insert(0, ROOT)
    from analysis.engine_comparison import COLUMNS, markdown, numeric_verdict
    laws = "laws that differ: plate stiffness"
    rows = [{"packing": "disc", "set_id": "brazilian", "quantity": q, "study": float("nan"), "esys": e, "yade": 1.0,
             "esys_over_yade": e, "verdict": numeric_verdict(float("nan"), e, 1.0, laws)}
            for q, e in (("Pmax (N)", 0.33), ("d_c / D", 0.37), ("share", 1.01))]
    text = markdown(pd.DataFrame(rows, columns=COLUMNS))
    assert text.count("plate stiffness") == 1 and "[1] laws that differ: plate stiffness" in text
    assert text.count("(ESyS/YADE = 0.33) [1]") == 1 and text.count("[1]") == 3
    assert "ESyS and YADE agree; no study value" in text and "0.37" in text
