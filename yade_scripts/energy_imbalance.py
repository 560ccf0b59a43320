"""The relative energy imbalance of a run: plain numpy, no YADE.

One definition for the YADE scripts (dem.energies.energy_balance stores it with each record) and for
analysis/energy_balance.py (recomputes it from any record file).
"""
import numpy as np


def relative_imbalance(work, stored):
    """(W - stored) / scale at every row, scale = the run's largest |W| or |stored|.

    Returns (attributes, imbalance series): attributes are the imbalance at the last row
    (`energy_imbalance`), the largest |imbalance| (`energy_imbalance_max`) and the scale in J.
    Negative: more energy stored, dissipated and released than the work supplied (energy from nothing).
    """
    work, stored = np.asarray(work, dtype=float), np.asarray(stored, dtype=float)
    if len(work) == 0:
        return {"energy_imbalance": float("nan"), "energy_imbalance_max": float("nan"), "energy_scale": 0.0}, work
    scale = float(max(np.max(np.abs(work)), np.max(np.abs(stored))))
    if not np.isfinite(scale) or scale <= 0:
        nan = np.full(len(work), np.nan)
        return {"energy_imbalance": float("nan"), "energy_imbalance_max": float("nan"), "energy_scale": scale}, nan
    imbalance = (work - stored) / scale
    return {"energy_imbalance": float(imbalance[-1]), "energy_imbalance_max": float(np.max(np.abs(imbalance))),
            "energy_scale": scale}, imbalance
