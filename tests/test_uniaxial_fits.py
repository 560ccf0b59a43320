"""Macro E and nu, breaking range and energy shares on synthetic records with known answers."""
import h5py
import json
import numpy as np
import pytest

from analysis import uniaxial

pytestmark = []  # needs neither an engine nor Snakemake


def synthetic_curve(E=50e9, nu=0.2, peak_strain=0.004, n=200, noise=0.0, seed=0):
    """Linear to 80 % of the peak, softening to the peak, then a brittle drop."""
    rng = np.random.default_rng(seed)
    strain = np.linspace(0, 1.3 * peak_strain, n)
    stress = E * strain
    knee = 0.8 * peak_strain
    soft = strain > knee
    stress[soft] = E * knee + 0.5 * E * (strain[soft] - knee)
    after = strain > peak_strain
    peak_stress = E * knee + 0.5 * E * (peak_strain - knee)
    stress[after] = peak_stress * np.exp(-(strain[after] - peak_strain) / (0.02 * peak_strain))
    stress = stress + noise * peak_stress * rng.standard_normal(n)
    diametral = nu * strain  # lateral strain follows the axial one elastically
    return strain, diametral, stress


@pytest.mark.parametrize("E,nu", [(5e9, 0.13), (50e9, 0.2), (4.9e12, 0.06)])
def test_fit_recovers_known_young_and_poisson(E, nu):
    strain, diametral, stress = synthetic_curve(E, nu)
    e, fitted_nu, r2, n = uniaxial.macro_elastic(strain, diametral, stress)
    assert e == pytest.approx(E, rel=1e-6)
    assert fitted_nu == pytest.approx(nu, rel=1e-6)
    assert r2 > 0.9999 and n >= 10


def test_fit_with_noise_stays_close():
    strain, diametral, stress = synthetic_curve(20e9, 0.25, noise=0.01, seed=3)
    e, nu, _, _ = uniaxial.macro_elastic(strain, diametral, stress)
    assert e == pytest.approx(20e9, rel=0.05)
    assert nu == pytest.approx(0.25, rel=0.05)


def test_fit_window_is_pre_peak_10_to_50_percent():
    strain, _, stress = synthetic_curve()
    window = uniaxial.fit_window(stress)
    peak = stress.max()
    assert np.all(stress[window] >= 0.1 * peak) and np.all(stress[window] <= 0.5 * peak)
    assert window.max() < np.argmax(stress)


def test_energy_shares_over_breaking_range(tmp_path):
    """A record whose energies are known constants in the breaking range gives those shares."""
    strain, diametral, stress = synthetic_curve()
    n = len(strain)
    index = uniaxial.breaking_range(stress)
    series = {"step": np.arange(n), "time": np.arange(n) * 1e-6, "strain_axial": strain,
              "strain_axial_gauge": strain, "strain_diametral": diametral, "stress_axial": stress,
              "bonds_intact": np.linspace(1000, 100, n)}
    before = np.arange(n) < index[0]
    for name, value in {"E_normal": 6.0, "E_shear": 3.0, "E_bending": 0.6, "E_twisting": 0.4,
                        "Ek_linear": 8.0, "Ek_rotational": 2.0}.items():
        series[name] = np.where(before, 100.0, value)  # values before the range must not count
    path = tmp_path / "r.h5"
    with h5py.File(path, "w") as f:
        g = f.create_group("series")
        for k, v in series.items():
            g.create_dataset(k, data=v)
        f.attrs["params"] = json.dumps({"set_id": "x", "young_Pa": 1e11})
        f.attrs["status"] = "ok"
        f.attrs["stop_reason"] = "failure: test"
    result = uniaxial.analyse(str(path))
    assert result["broke"]
    assert result["share_E_normal"] == pytest.approx(60.0)
    assert result["share_E_shear"] == pytest.approx(30.0)
    assert result["share_E_bending"] == pytest.approx(6.0)
    assert result["share_E_twisting"] == pytest.approx(4.0)
    assert result["share_Ek_linear"] == pytest.approx(80.0)
    assert result["share_Ek_rotational"] == pytest.approx(20.0)
