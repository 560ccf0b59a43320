"""Numerical stability: dt above the bound is refused before YADE starts; the override runs and
the watchdog stops the blow-up within 1 % of the planned steps; an undamped, unbreakable elastic sample
loaded and unloaded conserves energy within 1 %. Real YADE on a ~100-particle cylinder, seconds each."""
import copy
import json
import os

import pytest
import yaml

from plan.checks import ConfigError, eq21_bound, pwave_bound, validate_config
from plan.config import engine_model_params
from analysis.energy_balance import TERMS, balance, record_balance
from analysis.records import read_record
from conftest import ROOT, default_config, run_yade, run_yade_json, snakemake

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

SCENE = os.path.join(ROOT, "yade_scripts", "uniaxial_compression.py")
PLANNED = 3000


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    """A tiny compression cylinder (radius 6 mm, height 24 mm, radii 1-2 mm) grown by the project's packer."""
    out = tmp_path_factory.mktemp("stability") / "cylinder.h5"
    proc = run_yade(os.path.join(ROOT, "packing", "make_packing.py"), "--shape", "cylinder", "--dims", 0.006, 0.024,
                    "--radius-range", 1e-3, 2e-3, "--seed", 3, "--out", out)
    assert proc.returncode == 0 and out.exists(), proc.stdout[-3000:]
    return out


@pytest.fixture
def config():
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        return yaml.safe_load(f)


def run_params(dt_fraction, allow, **extra):
    """Compression-scene params of a stiff, undamped sweep run (as rules/stability.smk builds them)."""
    # cohesion/E 0.1: no bond breaks within the planned steps (ESyS's rule broke C/E 0.01 at 1,769 of them)
    p = {"set_id": "test", "density": 2260.0, "young_Pa": 1e12, "poisson": 0.25, "cohesion_Pa": 1e11,
         "tan_angle": 1.0, "friction": 0.4, "damping": 0.0, "dt_fraction": dt_fraction, "allow_dt_above_bound": allow,
         "network_bound": False, "velocity_over_c": 2e-4, "velocity_per_strength": 0.1, "ramp_transits": 5,
         "records_per_transit": 4, "strain_cap": 0.05, "stop_drop_fraction": 0.3, "bond_detection_factor": 1.05,
         "criterion": "yade", "eq17_every": 10, "max_steps": PLANNED, "seed": 3}
    p.update(engine_model_params(default_config()))   # the workflow's model (engine_model and ESyS's rule)
    p.update(extra)
    return json.dumps(p)


@pytest.mark.workflow
def test_config_refuses_dt_above_bound_with_dt_bound_and_key(config, tmp_path):
    scene = copy.deepcopy(config)
    # the stability sweep without its override
    config["stability"]["allow_dt_above_bound"] = False
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    message = str(info.value)
    rmin, rmax = config["packings"][config["stability"]["packing"]]["radius_range"]
    base = config["stability"]["base"]
    bound = min(eq21_bound(base["density"], base["young_Pa"], rmin, rmax), pwave_bound(base["density"], base["young_Pa"], rmin))
    k = config["stability"]["dt_factors"].index(2.0)
    assert f"config key 'stability.dt_factors[{k}]': 2.0 gives dt = {2.0 * bound:.4g} s" in message
    assert f"above the stability bound {bound:.4g} s" in message
    assert "'stability.allow_dt_above_bound: true'" in message and "(0, 1]" in message
    assert not any(f"dt_factors[{j}]" in message for j, f in enumerate(config["stability"]["dt_factors"]) if f <= 1)
    # a scene's dt_fraction above 1: the bound of its stiffest set (E = 1e12 Pa) is quoted; the override admits it
    scene["uniaxial_compression"]["dt_fraction"] = 1.2
    with pytest.raises(ConfigError) as info:
        validate_config(scene)
    rmin, rmax = config["packings"]["uniaxial_cylinder"]["radius_range"]
    bound = min(eq21_bound(2260.0, 1e12, rmin, rmax), pwave_bound(2260.0, 1e12, rmin))
    assert f"'uniaxial_compression.dt_fraction': 1.2 gives dt = {1.2 * bound:.4g} s" in str(info.value)
    assert "'uniaxial_compression.allow_dt_above_bound: true'" in str(info.value)
    scene["uniaxial_compression"]["allow_dt_above_bound"] = True
    scene["ladder"]["scenes"] = []  # the ladder requires the default dt_fraction among its rungs
    validate_config(scene)
    # Snakemake stops at the config check: no job starts, nothing is written
    bad = tmp_path / "bad.yaml"
    results = tmp_path / "results"
    bad.write_text(f"results_dir: {results}\nstability:\n  allow_dt_above_bound: false\n")
    proc = snakemake("stability", "--cores", "1", "--configfile", str(bad), check=False)
    assert proc.returncode != 0 and "stability.allow_dt_above_bound" in proc.stdout and "gives dt =" in proc.stdout
    assert not results.exists()


@pytest.mark.engine
def test_scene_refuses_then_override_is_stopped_within_one_percent(packing, tmp_path):
    # YADE itself refuses (the second line of defence) before the first step, and writes no record
    out = tmp_path / "refused.h5"
    proc = run_yade(SCENE, "--packing", packing, "--params", run_params(2.0, False), "--out", out)
    assert proc.returncode != 0 and not out.exists()
    assert "dt_fraction = 2.0 puts dt above the stability bound" in proc.stdout
    assert "allow_dt_above_bound" in proc.stdout
    # the override runs; the blow-up (no NaN: bonds break as fuses) is stopped within 1 % of the planned steps
    out = tmp_path / "override.h5"
    proc = run_yade(SCENE, "--packing", packing, "--params", run_params(2.0, True), "--out", out)
    assert proc.returncode == 0, proc.stdout[-3000:]
    record = read_record(str(out))
    a = record.attrs
    assert a["status"] == "unstable" and a["stop_reason"].startswith("unstable:")
    assert a["dt"] == pytest.approx(2.0 * min(a["dt_bound_eq21"], a["dt_bound_pwave"]), rel=1e-12)
    assert a["steps_planned"] == PLANNED
    assert 0 <= a["steps_to_detection"] <= 0.01 * PLANNED
    assert a["steps"] - a["start_step"] <= 0.01 * PLANNED  # stopped, not just detected
    assert a["energy_imbalance"] < -0.5  # energy from nothing: the balance shows it too
    # control: the same run at half the bound is not stopped and its energy balance closes
    out = tmp_path / "control.h5"
    proc = run_yade(SCENE, "--packing", packing, "--params", run_params(0.5, False), "--out", out)
    assert proc.returncode == 0, proc.stdout[-3000:]
    control = read_record(str(out))
    assert control.attrs["status"] == "ok" and control.attrs["steps_to_detection"] == -1
    assert control.attrs["steps"] == PLANNED  # ran to the step cap (O.iter counts the bonding step)
    assert control.series.W_external.iloc[-1] > 0
    assert abs(control.attrs["energy_imbalance_max"]) < 0.01
    assert record_balance(control)["energy_imbalance_max"] == pytest.approx(control.attrs["energy_imbalance_max"])


@pytest.mark.engine
def test_elastic_load_unload_conserves_energy(packing, tmp_path):
    out = tmp_path / "elastic.h5"
    result = run_yade_json(os.path.join(ROOT, "tests", "yade", "elastic_load_unload.py"), "--packing", packing,
                           "--out", out, "--strain", 1e-3, "--transits", 20)
    # the sample was really loaded and unloaded, elastically
    assert result["bonds_final"] == result["bonds_initial"] > 100
    assert result["gap_peak"] == pytest.approx(result["gap_start"] * (1 - 1e-3), rel=1e-5)
    assert result["gap_end"] == pytest.approx(result["gap_start"], rel=1e-9)
    assert result["W_max"] > 0 and abs(result["W_end"]) < 0.2 * result["W_max"]
    assert result["E_walls_max"] > 0 and result["E_bonds_max"] > 0.3 * result["W_max"]
    # energy: work of the platens = kinetic + bond + contact + platen-contact energy (+ dissipation, 0 here)
    assert abs(result["energy_imbalance_max"]) < 0.01, result
    record = read_record(str(out))
    again = balance(record.series, TERMS["uniaxial_compression"])
    assert again["energy_imbalance_max"] == pytest.approx(result["energy_imbalance_max"], rel=1e-9)
    # without the platen contacts the balance would not close: the test sees every term it needs
    without = balance(record.series, [t for t in TERMS["uniaxial_compression"] if t != "E_walls"])
    assert without["energy_imbalance_max"] > 0.01
    print(f"energy imbalance of the load-unload cycle: {result['energy_imbalance_max']:.2e} of W_max "
          f"{result['W_max']:.3e} J (final {result['energy_imbalance']:.2e})")
