"""Leave-out savings (analysis/cost/leave_out_savings.py): the steps-to-loading-end estimate and, on the real
YADE, that the switches it uses (compression gravity, stretching rotations) act on a tiny scene."""
import glob
import json
import math
import os

import pytest

from analysis.cost import leave_out_savings as los
from analysis.records import read_record
from conftest import ROOT, default_config, run_yade

pytestmark = []  # the tests that run an engine or Snakemake carry their markers


def test_ramped_time():
    # ramp over T to speed v: travel v t^2/(2T) inside the ramp, v (t - T/2) after it
    assert los.ramped_time(0.5 * 2.0 * 1.0, 2.0, 1.0) == pytest.approx(1.0)
    assert los.ramped_time(2.0 * 3.0 - 1.0, 2.0, 1.0) == pytest.approx(3.0)
    assert los.ramped_time(0.25 * 2.0 / 2.0, 2.0, 1.0) == pytest.approx(0.5)


RAMP_EVERY = 10  # yade_scripts/uniaxial_compression.py: add_python_engine("ramp", ramp, "apply", 10)


def smoke_cylinder(smoke_results):
    """The smoke study's compression cylinder (config/smoke.yaml: GenGeo, radius 10 mm, height 40 mm, seed 7)."""
    paths = glob.glob(str(smoke_results / "packings" / "gengeo_cylinder_0.01x0.04_r0.001-0.002_s7_*.h5"))
    assert len(paths) == 1, paths
    return paths[0]


def _capped_compression_records(smoke_results, tmp_path):
    """Finished default runs that reached the strain cap; without any, one made here on the smoke cylinder."""
    paths = sorted(glob.glob(os.path.join(ROOT, "results", "runs", "uniaxial_compression", "*.h5")))
    capped = [p for p in paths if read_record(p).attrs.get("stop_reason", "").startswith("strain cap")]
    if capped:
        return capped
    params = dict(los.compression_params(default_config(), 200000), cohesion_Pa=1e13, strain_cap=2e-3)
    out = tmp_path / "capped.h5"  # unbreakable bonds: the run ends at the strain cap
    proc = run_yade(os.path.join(ROOT, "yade_scripts", "uniaxial_compression.py"), "--packing",
                    smoke_cylinder(smoke_results), "--params", json.dumps(params), "--out", out)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert read_record(str(out)).attrs["stop_reason"].startswith("strain cap")
    return [str(out)]


@pytest.mark.engine
@pytest.mark.workflow
def test_steps_to_the_strain_cap_match_the_runs_that_reached_it(smoke_results, tmp_path):
    records = _capped_compression_records(smoke_results, tmp_path)
    study = los.study_settings(os.path.join(ROOT, "reference"))
    for path, row in zip(records, los.compression_steps(records, study)):
        chunk = read_record(path).attrs["record_every"]
        # the run stops at the first record past the cap: at most one record interval later, plus the lag of the
        # platens behind the analytic ramp (the scene's ramp engine sets their speed every RAMP_EVERY steps)
        assert 0 <= row["steps"] - row["steps_to_study_end"] <= chunk + 1 + RAMP_EVERY


def test_committed_tables_give_steps_for_every_scene(tmp_path):
    los.main(["--tables", str(tmp_path), "--skip-measure", "--runs", str(tmp_path / "no_runs")])
    import pandas as pd
    steps = pd.read_csv(tmp_path / "leave_out_steps.csv")
    assert {"brazilian", "stretching", "calving"} <= set(steps.scene)
    saving = pd.read_csv(tmp_path / "leave_out_savings.csv")
    rows = saving[saving.item.str.startswith("steps after the stop criterion")]
    assert set(rows.scene) >= {"brazilian", "stretching", "calving"}
    for _, r in rows.iterrows():
        # 4 significant digits in the CSV: steps_to_end to 5e-4, the percentage to 100 x 5e-4 x steps/steps_to_end
        assert r.steps_saving_pct == pytest.approx(100 * (1 - r.steps / r.steps_to_end), rel=1e-3,
                                                   abs=max(0.01, 0.05 * r.steps / r.steps_to_end))


@pytest.mark.engine
@pytest.mark.workflow
def test_gravity_switch_acts_on_the_compression_scene(tmp_path, smoke_results):
    """The `gravity` param (default 0: left out) pulls the sample down; without it nothing moves before loading."""
    packing = smoke_cylinder(smoke_results)
    config = default_config()
    base = los.compression_params(config, 300)
    base.update(velocity_over_c=1e-12, velocity_per_strength=1e-12, records_per_transit=1e-6)  # no loading
    ek = {}
    for g in (0.0, 9.81e6):  # a huge g so that 300 steps show it
        out = tmp_path / f"g{g:g}.h5"
        proc = run_yade(os.path.join(ROOT, "yade_scripts", "uniaxial_compression.py"), "--packing", packing,
                        "--params", json.dumps(dict(base, gravity=g)), "--out", out)
        assert proc.returncode == 0, proc.stdout[-2000:]
        series = read_record(str(out)).series
        ek[g] = float(series.Ek_linear.iloc[-1])
    assert ek[0.0] < 1e-3 * ek[9.81e6]
    assert math.isfinite(ek[9.81e6])
