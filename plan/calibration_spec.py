"""What a calibration (config `calibration.<name>`) means: targets, micro parameters, defaults. Plain Python.

Shared by the config check (plan/checks.py), the plan (plan/calibration.py), the record side
(analysis/calibration.py, the workflow's venv) and the GrainLearning side (analysis/calibration_gl.py, .venv-gl):
nothing here imports more than the standard library (plan/__init__.py imports nothing either).

Targets (SI) and the scene whose record gives each (the definitions are the scenes' own):
- macro_young_Pa, macro_poisson, peak_stress_Pa: uniaxial compression (analysis/uniaxial.py: gauge-zone fit between
  10 % and 50 % of the peak; nu = E / slope against the diametral strain; the largest recorded axial stress).
- tensile_strength_Pa: Brazilian disc, sigma_t = 2 Pmax / (pi D t) (analysis/brazilian.py, Eq. 26).
Micro parameters (SI): young_Pa (bond E), poisson (bond nu), cohesion_Pa (C), tan_angle (tan phi); density (kg/m3)
is never calibrated (macro values of a quasi-static test do not depend on it) and must be fixed.
"""

TARGET_SCENES = {
    "macro_young_Pa": "uniaxial_compression",
    "macro_poisson": "uniaxial_compression",
    "peak_stress_Pa": "uniaxial_compression",
    "tensile_strength_Pa": "brazilian",
}
# the column of the scene's analysis (analysis/uniaxial.py, analysis/brazilian.py) that gives each target
TARGET_COLUMNS = {"macro_young_Pa": "macro_young_Pa", "macro_poisson": "macro_poisson",
                  "peak_stress_Pa": "peak_stress_Pa", "tensile_strength_Pa": "sigma_t_Pa"}
PARAMETERS = ["young_Pa", "poisson", "cohesion_Pa", "tan_angle"]
MATERIAL = ["density"] + PARAMETERS  # what a run of either scene needs
SCENES = ["uniaxial_compression", "brazilian"]
DEFAULTS = {"ess_target": 0.3, "posterior_change_tol": None, "gmm_components": 2, "seed": 0}


def target_list():
    """'macro_young_Pa (uniaxial_compression), ...': the allowed targets, for error messages."""
    return ", ".join(f"{t} ({s})" for t, s in TARGET_SCENES.items())


def resolved(spec):
    """The calibration's config with every default filled in (a new dict)."""
    out = dict(DEFAULTS)
    out.update(spec)
    out["fixed"] = dict(spec.get("fixed") or {})
    return out


def calibrated(spec):
    """Names of the calibrated micro parameters, in the order of PARAMETERS."""
    return [p for p in PARAMETERS if p in spec["parameters"]]


def scenes_of(spec):
    """Scenes the calibration's targets need, in the order of SCENES."""
    needed = {TARGET_SCENES[t] for t in spec["targets"] if t in TARGET_SCENES}
    return [s for s in SCENES if s in needed]
